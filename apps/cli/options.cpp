#include "apps/cli/options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "apps/cli/terminal.hpp"
#include "results/version.hpp"
#include "sim/config_error.hpp"

namespace adea::cli {

namespace {

const OptionSpec* find_option(const CommandSpec& spec, const std::string& name) {
  for (const auto& o : spec.options) {
    if (o.name == name) {
      return &o;
    }
  }
  return nullptr;
}

} // namespace

std::optional<std::string> ParsedOptions::get(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end() && !it->second.empty()) {
    return it->second.back();
  }
  if (spec_ != nullptr) {
    if (const auto* o = find_option(*spec_, name); o != nullptr && !o->default_value.empty()) {
      return o->default_value;
    }
  }
  return std::nullopt;
}

std::vector<std::string> ParsedOptions::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::optional<long long> ParsedOptions::get_int(const std::string& name, long long min,
                                                long long max) const {
  const auto text = get(name);
  if (!text) {
    return std::nullopt;
  }
  long long v = 0;
  const auto* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (ec != std::errc() || ptr != end || v < min || v > max) {
    throw UsageError("--" + name + ": expected a whole number in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + *text + "'");
  }
  return v;
}

std::optional<unsigned long long> ParsedOptions::get_u64(const std::string& name) const {
  const auto text = get(name);
  if (!text) {
    return std::nullopt;
  }
  unsigned long long v = 0;
  const auto* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (ec != std::errc() || ptr != end) {
    throw UsageError("--" + name + ": expected a whole number in [0, 2^64), got '" + *text + "'");
  }
  return v;
}

std::optional<double> ParsedOptions::get_double(const std::string& name, double min,
                                                double max) const {
  const auto text = get(name);
  if (!text) {
    return std::nullopt;
  }
  const auto v = parse_number(*text);
  if (!v || !std::isfinite(*v) || *v < min || *v > max) {
    throw UsageError("--" + name + ": expected a number in [" + sim::format_number(min) + ", " +
                     sim::format_number(max) + "], got '" + *text + "'");
  }
  return v;
}

std::optional<double> parse_number(const std::string& text) {
  double v = 0.0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ptr != end || text.empty()) {
    return std::nullopt;
  }
  if (ec == std::errc::result_out_of_range) {
    return std::strtod(text.c_str(), nullptr); // +-HUGE_VAL, or what underflows towards 0
  }
  return ec == std::errc() ? std::optional<double>(v) : std::nullopt;
}

std::string plural(unsigned long long count, const std::string& noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> items;
  std::size_t from = 0;
  for (std::size_t comma; (comma = text.find(',', from)) != std::string::npos; from = comma + 1) {
    items.push_back(text.substr(from, comma - from));
  }
  items.push_back(text.substr(from));
  return items;
}

std::string ParsedOptions::quoted_arguments() const {
  std::string out;
  for (const auto& a : arguments_) {
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                                         "_-+=.,/:@%") == std::string::npos;
    std::string quoted = "'";
    for (const char c : a) {
      quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    out += (out.empty() ? "" : " ") + (plain ? a : quoted + "'");
  }
  return out;
}

ParsedOptions parse_options(const CommandSpec& spec, const std::vector<std::string>& args) {
  ParsedOptions out;
  out.spec_ = &spec;
  out.arguments_ = args;
  bool options_ended = false; // after "--" every argument is a positional, "--x" included
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (!options_ended && arg == "--") {
      options_ended = true;
      continue;
    }
    if (!options_ended && (arg == "--help" || arg == "-h")) {
      out.help_ = true;
      continue;
    }
    if (!options_ended && arg == "--version") {
      out.version_ = true;
      continue;
    }
    if (options_ended || arg.rfind("--", 0) != 0) {
      if (out.positionals_.size() < spec.positionals.size() ||
          (!spec.positionals.empty() && spec.positionals.back().repeatable)) {
        out.positionals_.push_back(arg);
        continue;
      }
      throw UsageError("unexpected argument '" + arg + "'");
    }
    std::string name = arg.substr(2);
    std::optional<std::string> value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const OptionSpec* o = find_option(spec, name);
    if (o == nullptr) {
      throw UsageError("unknown option '--" + name + "' for '" + spec.name + "'");
    }
    if (o->value_name.empty()) {
      if (value) {
        throw UsageError("--" + name + " takes no value");
      }
      value = "true";
    } else if (!value) {
      if (i + 1 >= args.size()) {
        throw UsageError("--" + name + " needs a value (" + o->value_name + ")");
      }
      value = args[++i];
    }
    auto& slot = out.values_[name];
    if (!slot.empty() && !o->repeatable) {
      throw UsageError("--" + name + " given more than once");
    }
    slot.push_back(*value);
  }
  if (!out.help_ && !out.version_ && out.positionals_.size() < spec.positionals.size()) {
    throw UsageError(spec.positionals[out.positionals_.size()].name + " is required");
  }
  return out;
}

std::vector<OptionSpec> config_options(const std::string& example, const std::string& note) {
  return {
      {"config", "FILE",
       "text-format adea.proto.Config: `adea config` prints every field with its default, unit "
       "and range; a relative path in it is read from its folder" +
           (note.empty() ? std::string() : "; " + note),
       ""},
      {"set", "PATH=VALUE",
       "override one config field, e.g. " + example +
           "; the robots' model (sim.*) follows the world's arena and body (world.*) where "
           "sim.* does not set them",
       "", true},
  };
}

OptionSpec seed_option(const std::string& what) {
  return {"seed", "S", "run seed: " + what, "1"};
}

std::vector<OptionSpec> join(std::initializer_list<std::vector<OptionSpec>> rows) {
  std::vector<OptionSpec> out;
  for (const auto& r : rows) {
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

std::string format_help(const CommandSpec& spec, const std::string& program, int columns) {
  if (columns <= 0) {
    columns = help_columns();
  }
  std::ostringstream out;
  std::string usage = "usage: " + (program.empty() ? "" : program + " ") + spec.name;
  for (const auto& p : spec.positionals) {
    usage += " " + p.name + (p.repeatable ? "..." : "");
  }
  out << usage << " [options]\n\n" << wrap(spec.summary, columns, 0, 0) << "\n\n";
  // A row: "  HEAD  help", the help wrapped with a hanging indent at its column; below its head
  // when the heads would leave the help too narrow a column.
  const auto rows = [&](const std::vector<std::pair<std::string, std::string>>& items) {
    std::size_t width = 0;
    for (const auto& [head, help] : items) {
      width = std::max(width, head.size());
    }
    int column = static_cast<int>(width) + 4;
    const bool below = columns - column < 30;
    if (below) {
      column = 8;
    }
    for (const auto& [head, help] : items) {
      out << "  " << head;
      if (below) {
        out << "\n" << std::string(static_cast<std::size_t>(column), ' ');
      } else {
        out << std::string(width - head.size() + 2, ' ');
      }
      out << wrap(help, columns, column, column) << "\n";
    }
  };
  if (!spec.positionals.empty()) {
    out << "arguments:\n";
    std::vector<std::pair<std::string, std::string>> items;
    for (const auto& p : spec.positionals) {
      items.emplace_back(p.name + (p.repeatable ? "..." : ""), p.help);
    }
    rows(items);
    out << "\n";
  }
  out << "options:\n";
  std::vector<std::pair<std::string, std::string>> items;
  for (const auto& o : spec.options) {
    std::string help = o.help;
    if (!o.default_value.empty()) {
      help += " (default: " + o.default_value + ")";
    }
    if (o.repeatable) {
      help += " (repeatable)";
    }
    items.emplace_back("--" + o.name + (o.value_name.empty() ? "" : " " + o.value_name), help);
  }
  items.emplace_back("--help", "show this help");
  items.emplace_back("--version", "print the program's version and the commit it was built from");
  rows(items);
  return out.str();
}

std::string version_line(const CommandSpec& spec, const std::string& program) {
  return (program.empty() ? spec.name : program) + " " + program_version();
}

int run_command(const CommandSpec& spec, const std::string& program,
                const std::vector<std::string>& args,
                const std::function<int(const ParsedOptions&)>& run) {
  const std::string who = program.empty() ? spec.name : program + " " + spec.name;
  try {
    const auto options = parse_options(spec, args);
    if (options.help_requested()) {
      std::fputs(format_help(spec, program).c_str(), stdout);
      return kExitOk;
    }
    if (options.version_requested()) {
      std::printf("%s\n", version_line(spec, program).c_str());
      return kExitOk;
    }
    return run(options);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\nsee '%s --help'\n", who.c_str(), e.what(), who.c_str());
    return kExitBadInput;
  } catch (const sim::ConfigError& e) {
    std::fprintf(stderr, "%s: bad configuration: %s\n", who.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", who.c_str(), e.what());
    return kExitFailed;
  }
}

} // namespace adea::cli
