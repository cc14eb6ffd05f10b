#pragma once
#include <string>

#include "sim/controller.hpp"

namespace adea::cli {

// "w1,...,w10": exactly kGenomeLength numbers in [-1, 1]. Throws UsageError saying what is wrong.
sim::Genome parse_genome(const std::string& text);

} // namespace adea::cli
