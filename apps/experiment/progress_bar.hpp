#pragma once
// The experiment's progress on a terminal: one line redrawn in place with a carriage return,
// at most a few times a second. Only for a terminal: in a log, a carriage return is noise.
#include <chrono>
#include <cstdio>
#include <string>

#include "apps/experiment/experiment_runner.hpp"

namespace adea::experiment {

// "[###########.........]  runs 12/40  generations 1830/6000  elapsed 1m05s  left ~2m31s"
// The estimate extrapolates the robot-generations done in this invocation (resumed ones cost
// nothing now); a robot-generation costs about the same at any group size.
std::string format_progress(const Progress& p, int bar_width = 24);

// "1h02m", "2m31s", "9s"
std::string format_duration(double seconds);

class ProgressBar {
public:
  explicit ProgressBar(std::FILE* out) : out_(out) {}
  void update(const Progress& p, bool force = false);
  void finish(); // ends the line

private:
  std::FILE* out_;
  std::chrono::steady_clock::time_point last_{};
  std::size_t width_ = 0; // of the line on screen, to blank what a shorter line leaves
  bool drawn_ = false;
};

} // namespace adea::experiment
