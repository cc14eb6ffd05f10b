#include "apps/cli/genome_arg.hpp"

#include <charconv>
#include <cmath>

#include "apps/cli/options.hpp"

namespace adea::cli {

sim::Genome parse_genome(const std::string& text) {
  const std::vector<std::string> cells = split_commas(text);
  if (cells.size() != sim::kGenomeLength) {
    throw UsageError("--genome: expected " + std::to_string(sim::kGenomeLength) +
                     " comma-separated weights, got " + std::to_string(cells.size()));
  }
  sim::Genome genome{};
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string& cell = cells[i];
    const auto number = parse_number(cell);
    if (!number || std::isnan(*number)) {
      throw UsageError("--genome: weight " + std::to_string(i + 1) + " is not a number: '" + cell +
                       "'");
    }
    // Read as a float (never rounded twice, through a double); one out of a float's range is
    // either too large, so out of [-1, 1] (1e39, 1e309), or rounds to 0 or a denormal (1e-50).
    float v = 0.0f;
    if (std::from_chars(cell.data(), cell.data() + cell.size(), v).ec != std::errc()) {
      v = std::fabs(*number) < 1.0 ? static_cast<float>(*number) : HUGE_VALF;
    }
    if (!(v >= -1.0f && v <= 1.0f)) {
      throw UsageError("--genome: weight " + std::to_string(i + 1) + " must lie in [-1, 1], is " +
                       cell);
    }
    genome[i] = v;
  }
  return genome;
}

} // namespace adea::cli
