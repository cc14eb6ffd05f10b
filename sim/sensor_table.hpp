#pragma once
// Distance -> raw reading of an IR proximity sensor, by linear interpolation in a calibration
// table. Past the table's last distance the sensor sees nothing (reading 0): that distance is the
// length of the sensor's field of view.
#include <string>
#include <string_view>
#include <vector>

namespace adea::sim {

struct SensorTablePoint {
  float distance_mm = 0.0f;
  float raw = 0.0f;
  float noise = 0.0f; // Gaussian s.d. as a fraction of the reading; used by the world model
};

class SensorTable {
public:
  // Throws ConfigError (field `field`) unless there are >= 2 points, distances start at >= 0 and
  // strictly increase, raws lie in [0, full_scale_raw] and noises in [0, 1].
  SensorTable(std::vector<SensorTablePoint> points, float full_scale_raw,
              const std::string& field = "sensor_table");

  // The real-robot calibration of ../shared/epuck.md.
  static SensorTable epuck_default();

  float range_mm() const { return points_.back().distance_mm; }
  // Raw reading at `distance_mm`: the first point's raw below it, 0 at or past range_mm().
  float raw_at(float distance_mm) const;
  // Noise fraction at `distance_mm`, interpolated like raw_at; 0 past range_mm().
  float noise_at(float distance_mm) const;
  const std::vector<SensorTablePoint>& points() const { return points_; }
  // raw_at()'s slope of each segment [i, i + 1].
  const std::vector<float>& raw_slopes() const { return raw_slope_; }

private:
  // The segment [i, i + 1] holding `distance_mm`, which lies past the first point and before
  // range_mm().
  std::size_t segment(float distance_mm) const;

  std::vector<SensorTablePoint> points_;
  std::vector<float> raw_slope_; // per segment, so a lookup is one multiply-add
};

// Parses `distance_mm,raw[,noise]` lines. Blank lines and lines starting with '#' are skipped,
// and so is a first line that is a header (not numeric). Errors name `source` and the line.
// Pure text in, points out: reading the file is the caller's business.
std::vector<SensorTablePoint> parse_sensor_table_csv(std::string_view text,
                                                     std::string_view source);

} // namespace adea::sim
