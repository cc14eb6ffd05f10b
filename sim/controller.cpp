#include "sim/controller.hpp"

#include <charconv>
#include <cmath>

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

std::string format_genome(std::span<const float> weights) {
  std::string out;
  out.reserve(weights.size() * 12);
  char buf[32];
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (i) {
      out += ',';
    }
    // general + precision 9 is printf's %.9g in the C locale: 9 significant digits round-trip
    // any float exactly, and no locale can turn the point into a comma.
    const auto r = std::to_chars(buf, buf + sizeof buf, weights[i], std::chars_format::general, 9);
    out.append(buf, r.ptr);
  }
  return out;
}

} // namespace adea::sim
