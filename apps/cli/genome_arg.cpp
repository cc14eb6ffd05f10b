#include "apps/cli/genome_arg.hpp"

#include <charconv>
#include <cmath>

#include "apps/cli/options.hpp"

namespace adea::cli {

sim::Genome parse_genome(const std::string& text) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    cells.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) {
      break;
    }
    start = comma + 1;
  }
  if (cells.size() != sim::kGenomeLength) {
    throw UsageError("--genome: expected " + std::to_string(sim::kGenomeLength) +
                     " comma-separated weights, got " + std::to_string(cells.size()));
  }
  sim::Genome genome{};
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string& cell = cells[i];
    float v = 0.0f;
    const auto* end = cell.data() + cell.size();
    const auto [ptr, ec] = std::from_chars(cell.data(), end, v);
    if (cell.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
      throw UsageError("--genome: weight " + std::to_string(i + 1) + " is not a number: '" + cell +
                       "'");
    }
    if (v < -1.0f || v > 1.0f) {
      throw UsageError("--genome: weight " + std::to_string(i + 1) + " must lie in [-1, 1], is " +
                       cell);
    }
    genome[i] = v;
  }
  return genome;
}

} // namespace adea::cli
