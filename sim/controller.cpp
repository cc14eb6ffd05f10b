#include "sim/controller.hpp"

#include <cmath>
#include <cstdio>

#include "sim/config_error.hpp"

namespace adea::sim {

void check_genome(const Genome& genome) {
  for (int i = 0; i < kGenomeLength; ++i) {
    if (!std::isfinite(genome[i]) || genome[i] < -1.0f || genome[i] > 1.0f) {
      throw ConfigError("genome", "weight " + std::to_string(i + 1) + " must lie in [-1, 1], is " +
                                      std::to_string(genome[i]));
    }
  }
}

std::string format_genome(const Genome& genome) {
  std::string out;
  char buf[32];
  for (int i = 0; i < kGenomeLength; ++i) {
    // 9 significant digits round-trip any float exactly.
    std::snprintf(buf, sizeof buf, "%s%.9g", i ? "," : "", static_cast<double>(genome[i]));
    out += buf;
  }
  return out;
}

} // namespace adea::sim
