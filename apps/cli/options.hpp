#pragma once
// Command-line options, declared once per command: the same table parses the arguments and
// prints --help, so the help always tells the truth.
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace adea::cli {

// The exit statuses every command shares (README, "Exit statuses").
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;   // a failure while running: I/O, a database, a lost peer
inline constexpr int kExitBadInput = 2; // the command line, a file or a folder given is unusable
// A run stopped by signal N before it ended: kExitSignal + N (130 for SIGINT), as shells do.
inline constexpr int kExitSignal = 128;

// Bad command-line input: printed with the command's usage, exit status 2.
class UsageError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;       // without the leading "--"
  std::string value_name; // empty: a switch that takes no value
  std::string help;
  std::string default_value; // shown in --help; empty: none
  bool repeatable = false;
};

// An argument without "--", e.g. the FILE of `adea experiment FILE`; all are required.
struct PositionalSpec {
  std::string name; // e.g. "FILE"
  std::string help;
  bool repeatable = false; // the last one only: it takes every further argument (one at least)
};

struct CommandSpec {
  std::string name;    // e.g. "evaluate"
  std::string summary; // one line
  std::vector<OptionSpec> options;
  std::vector<PositionalSpec> positionals = {}; // in order
};

class ParsedOptions {
public:
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  // The value given, else the spec's default, else nullopt.
  std::optional<std::string> get(const std::string& name) const;
  std::vector<std::string> all(const std::string& name) const;
  // The i-th positional argument (parse_options has checked that each is given).
  const std::string& positional(std::size_t i) const { return positionals_.at(i); }
  // All of them, a repeatable last one's every value included.
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool help_requested() const { return help_; }
  bool version_requested() const { return version_; }
  // The arguments as given, shell-quoted where they need it: "--robots 8 --out 'my dir'".
  std::string quoted_arguments() const;

  // Typed access; a value that does not parse is a UsageError naming the option.
  std::optional<long long> get_int(const std::string& name, long long min, long long max) const;
  std::optional<unsigned long long> get_u64(const std::string& name) const;
  // A finite number in [min, max].
  std::optional<double> get_double(const std::string& name, double min, double max) const;

private:
  friend ParsedOptions parse_options(const CommandSpec&, const std::vector<std::string>&);
  const CommandSpec* spec_ = nullptr;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
  std::vector<std::string> arguments_;
  bool help_ = false;
  bool version_ = false;
};

// "1 point", "2 points": a count and its noun, in the plural unless the count is 1.
std::string plural(unsigned long long count, const std::string& noun);

// "a,b,,c" as {"a", "b", "", "c"}: the items of a comma-separated list, empty ones kept ("" is
// {""}), for the caller to check.
std::vector<std::string> split_commas(const std::string& text);

// `text` as a decimal number in std::from_chars' syntax ("-1.5e3", "inf", "nan"; no leading '+'
// or space), nullopt if it is not one. One too large for a double is +-inf, one too small 0 (as
// strtod rounds them), so that a caller's range check, not "not a number", refuses 1e309.
std::optional<double> parse_number(const std::string& text);

// Accepts "--name value", "--name=value" and switches; "--help"/"-h" and "--version" anywhere;
// any argument that does not start with "--" is a positional, and so is every argument after
// "--".
ParsedOptions parse_options(const CommandSpec& spec, const std::vector<std::string>& args);

// The option rows of every command that runs a configuration, declared once: --config FILE and
// --set PATH=VALUE (`example`: a --set fitting the command; `note`: what the command does with
// the configuration, if it uses only part of it).
std::vector<OptionSpec> config_options(const std::string& example, const std::string& note = "");
// --seed S (default 1); `what`: what derives from it.
OptionSpec seed_option(const std::string& what = "every random stream derives from it");
// `rows` one after the other: a command's own options with the shared ones among them.
std::vector<OptionSpec> join(std::initializer_list<std::vector<OptionSpec>> rows);

// "usage: <program> <name> ..." (no program: "usage: <name> ...") and every option, wrapped at
// `columns` (0: the terminal's width, or 80 columns if stdout is not a terminal).
std::string format_help(const CommandSpec& spec, const std::string& program, int columns = 0);

// "<program> <version>" (or "<name> <version>" with no program): what --version prints.
std::string version_line(const CommandSpec& spec, const std::string& program);

// Parses `args` for `spec` and runs `run` with them, or prints the help for --help (the version
// for --version). Errors become the messages and exit statuses every command shares
// (kExitBadInput for a usage error, a bad configuration or an unusable folder, kExitFailed for
// anything else), each prefixed "<program> <name>: " ("<name>: " with no program).
int run_command(const CommandSpec& spec, const std::string& program,
                const std::vector<std::string>& args,
                const std::function<int(const ParsedOptions&)>& run);

} // namespace adea::cli
