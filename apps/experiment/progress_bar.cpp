#include "apps/experiment/progress_bar.hpp"

#include <algorithm>
#include <cmath>

namespace adea::experiment {

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", s);
  }
  return buf;
}

std::string format_progress(const Progress& p, int bar_width) {
  const double fraction =
      p.generations_total ? static_cast<double>(p.generations_done) / p.generations_total : 1.0;
  std::string bar(static_cast<std::size_t>(bar_width), '.');
  for (int i = 0; i < static_cast<int>(fraction * bar_width + 1e-9) && i < bar_width; ++i) {
    bar[static_cast<std::size_t>(i)] = '#';
  }
  std::string left = "?";
  if (p.generations_done > p.generations_resumed && p.wall_s > 0) {
    const double rate = static_cast<double>(p.generations_done - p.generations_resumed) / p.wall_s;
    left = format_duration(static_cast<double>(p.generations_total - p.generations_done) / rate);
    left.insert(left.begin(), '~');
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "[%s]  runs %llu/%llu  generations %llu/%llu  elapsed %s  left %s",
                bar.c_str(), static_cast<unsigned long long>(p.runs_done),
                static_cast<unsigned long long>(p.runs_total),
                static_cast<unsigned long long>(p.generations_done),
                static_cast<unsigned long long>(p.generations_total),
                format_duration(p.wall_s).c_str(), left.c_str());
  return buf;
}

void ProgressBar::update(const Progress& p, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && drawn_ && now - last_ < std::chrono::milliseconds(200)) {
    return;
  }
  last_ = now;
  const std::string line = format_progress(p);
  std::fprintf(out_, "\r%s", line.c_str());
  if (line.size() < width_) {
    std::fprintf(out_, "%*s", static_cast<int>(width_ - line.size()), "");
  }
  width_ = line.size();
  drawn_ = true;
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (drawn_) {
    std::fprintf(out_, "\n");
    std::fflush(out_);
  }
  drawn_ = false;
}

} // namespace adea::experiment
