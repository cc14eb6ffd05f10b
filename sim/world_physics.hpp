#pragma once
// The virtual world's physics: the stand-in for reality in virtual runs.
// N e-puck bodies in a circular arena, driven tick by tick by their wheel speeds; bodies collide
// physically (they slide along the wall and along each other, and stop where they would overlap;
// nothing ends the run). Its sensor model is deliberately not the embedded simulator's: Gaussian
// noise from the calibration table's noise column, motor noise, and fixed robot-to-robot gains,
// so that there is a reality gap to study. Pure computation: a function of (params, seed, the
// commands given); every random draw comes from a stream (seed, robot, world, counter).
#include <array>
#include <cstdint>
#include <vector>

#include "adea/world_config.pb.h"
#include "sim/body_grid.hpp"
#include "sim/body_set.hpp"
#include "sim/epuck.hpp"
#include "sim/kinematics.hpp"
#include "sim/model.hpp"
#include "sim/sensor_geometry.hpp"
#include "sim/sensor_table.hpp"
#include "sim/vec2.hpp"
#include "sim/world_sensing.hpp"

namespace adea::sim {

// proto::WorldConfig validated and compiled into the numbers the tick reads; its figures default
// to proto::WorldConfig's defaults, the sensor geometry only make_world_params() computes.
struct WorldParams {
  float arena_radius_mm = 0.5f * defaults().arena_diameter_mm();
  float body_radius_mm = defaults().body_radius_mm();
  float axle_mm = defaults().axle_mm();
  float tick_s = defaults().tick_s();
  int max_wheel_speed_steps_s = defaults().max_wheel_speed_steps_s();
  float mm_per_wheel_step = defaults().mm_per_wheel_step();

  float sensor_noise_scale = defaults().sensor_noise_scale();
  float cos_half_aperture = 0.0f;
  std::array<SensorGeometry, 8> sensors{}; // all of epuck::kAllSensors, ps0..ps7
  // Distance from a body's centre beyond which none of its sensors can see anything.
  float sensor_reach_mm = 0.0f;
  SensorTable table = SensorTable::epuck_default();
  float sensor_gain_sd = defaults().sensor_gain_sd();
  float motor_noise_sd = defaults().motor_noise_sd();
  float wheel_gain_sd = defaults().wheel_gain_sd();

  float ir_range_mm = defaults().ir_range_mm();
  float ir_message_air_time_s = defaults().ir_message_air_time_s();
  std::uint32_t ir_messages_per_gene = defaults().ir_messages_per_gene();
  float ir_gene_air_time_s = static_cast<float>(static_cast<double>(ir_message_air_time_s) *
                                                ir_messages_per_gene); // as robot_timing()
  float ir_gene_period_s = defaults().ir_gene_period_s();
  float ir_loss_probability = defaults().ir_loss_probability();

private:
  static const proto::WorldConfig& defaults() { return proto::WorldConfig::default_instance(); }
};

// A robot's own timing and top speed, from the WorldConfig that also describes the arena: what
// a robot's actors need wherever the world is (adea swarm's world actor or an adea-robot's remote
// world). Checked here for both, as make_world_params checks them: ConfigError naming the field.
struct RobotTiming {
  float tick_s = 0.0f;
  float ir_gene_period_s = 0.0f;
  int max_wheel_speed_steps_s = 0;
  double ir_gene_air_time_s = 0.0; // ir_message_air_time_s * ir_messages_per_gene
};
RobotTiming robot_timing(const proto::WorldConfig& config);

// Throws ConfigError naming the field ("world.<name>") and the value for out-of-range values.
WorldParams make_world_params(const proto::WorldConfig& config,
                              const SensorTable& table = SensorTable::epuck_default());

// Throws ConfigError("world.arena_diameter_mm") unless `robots` bodies can be placed at random in
// the arena (WorldPhysics refuses them by this same test). A function of the parameters and the
// count alone, so that a swarm checks it before it builds anything.
void check_bodies_fit(const WorldParams& params, std::uint32_t robots);

struct WheelSpeeds {
  int left_steps_s = 0;
  int right_steps_s = 0;
};

// `other` of a contact with the arena's wall.
inline constexpr std::int32_t kWallContact = -1;

// A contact of the last step: the physics held `robot` back from the wall (other ==
// kWallContact) or kept it and body `other` apart (robot < other), by projection or by reverting.
struct Contact {
  std::uint32_t robot = 0;
  std::int32_t other = kWallContact;
  auto operator<=>(const Contact&) const = default;
};

// The 8 raw proximity readings of one robot, ps0..ps7 (0..4095).
using ProximityReadings = std::array<std::uint16_t, 8>;

class WorldPhysics {
public:
  // `robots` bodies at random non-overlapping poses, uniform over the free disc, placed in id
  // order, robot i drawing from the stream (seed, i, world, placement). Each robot also draws once
  // its sensor gain and its two wheel gains, 1 + N(0, sd) clamped at 0 (robot-to-robot
  // differences). Throws ConfigError("world.arena_diameter_mm") when the bodies cannot fit.
  WorldPhysics(WorldParams params, std::uint32_t robots, std::uint64_t seed);

  std::uint32_t robots() const { return static_cast<std::uint32_t>(poses_.size()); }
  const WorldParams& params() const { return params_; }
  const Pose& pose(std::uint32_t robot) const { return poses_.at(robot); }
  std::uint64_t tick() const { return tick_; } // ticks stepped so far
  float sensor_gain(std::uint32_t robot) const { return gains_.at(robot).sensor; }

  // One tick of params.tick_s. Each robot drives with its wheel speeds (clamped to +-max, times
  // its wheel gains and this tick's motor noise) along the exact arc (advance_pose); then contacts
  // are resolved by projection: overlapping bodies are separated along the line of centres, each
  // by its share of the approach, and bodies past the wall are put back onto it, which keeps the
  // tangential part of the motion (sliding). A body still in contact after the passes keeps its
  // previous (valid) position and only turns. After step() no two bodies overlap and no body
  // crosses the wall. `commands` holds one entry per robot (std::invalid_argument otherwise).
  void step(const std::vector<WheelSpeeds>& commands);

  // The contacts the last step() resolved, each once, in (robot, other) order; empty before the
  // first step and after set_pose(s). For observers of the world (its record): nothing in the
  // physics reads it.
  const std::vector<Contact>& contacts() const { return contacts_; }

  // The 8 raw readings (ps0..ps7, 0..4095) of `robot`'s proximity sensors at the current poses:
  // the nearest of the wall and the other bodies in each field of view, the table's raw value
  // there times the robot's sensor gain, plus Gaussian noise of s.d. table.noise_at(d) * raw *
  // sensor_noise_scale; clamped to [0, 4095] and rounded. The noise comes from the stream
  // (seed, robot, world, sensing | tick): the same state gives the same readings, whatever the
  // order or number of calls. Thread-safe: it only reads the world (its scratch is its own, each
  // robot's noise its own stream), so calls may run concurrently with each other and with the
  // other const members, though not with step() or set_pose(s).
  ProximityReadings sense(std::uint32_t robot) const;

  // Robots (ascending ids, excluding `robot`) whose centres lie within `range_mm` of its centre.
  void neighbours(std::uint32_t robot, float range_mm, std::vector<std::uint32_t>& out) const;

  // Places one body (the heading is normalised). Throws std::invalid_argument if it would cross
  // the wall or overlap another body, or the heading is zero.
  void set_pose(std::uint32_t robot, const Pose& pose);
  // Places all bodies at once (one pose per robot), so that a layout can be given whatever the
  // current one. Throws std::invalid_argument, changing nothing, if any body would cross the wall
  // or overlap another, or a heading is zero.
  void set_poses(const std::vector<Pose>& poses);

private:
  struct Gains {
    float sensor = 1.0f;
    float left = 1.0f;
    float right = 1.0f;
  };
  // What sense() culls by, from WorldParams: formed once per world rather than per robot.
  struct SenseReach {
    explicit SenseReach(const WorldParams& p);
    SensorRingColumns ring; // the eight sensors, as sensing loads them
    SensedCircle wall;      // the arena's wall, as the sensors see it
    SensedCircle body;      // any body, as the sensors see it
    // A body whose centre lies nearer the arena's centre than this has every sensor out of the
    // wall's range (<= 0 where the wall is in range of every point).
    float wall_free_mm;
    // No sensor of a body sees another whose centre lies farther than this from its own.
    float body_reach_mm;
  };
  void place_bodies(std::uint32_t robots);
  bool overlaps_any(std::uint32_t robot, Vec2 p) const;
  Pose checked_pose(std::uint32_t robot, const Pose& pose) const;
  void resolve_contacts();
  bool project_pass(bool first); // whether it moved anything
  void begin_pass(bool first);
  void unsettle(std::uint32_t robot);
  void note_contact(std::uint32_t robot, bool first);
  void separate(std::uint32_t i, std::uint32_t j); // two overlapping bodies, by projection
  bool unresolved(std::uint32_t robot) const;      // past the wall or overlapping a body
  void revert_unresolved(bool grid_current);
  void note_unresolved(std::uint32_t robot); // into contacts_
  ProximityReadings readings(std::uint32_t robot, const std::array<float, 8>& distance_mm) const;

  WorldParams params_;
  std::uint64_t seed_;
  std::uint64_t tick_ = 0;
  float contact_skin_mm_ = 0.0f;
  SenseReach reach_; // from params_, for sense()
  std::vector<Pose> poses_;
  std::vector<Pose> previous_;
  std::vector<Gains> gains_;
  std::vector<std::uint64_t> streams_; // per robot: stream_family(seed, robot, world)
  BodyGrid grid_;                      // always holds poses_; rebuilt whenever they change
  // The contact passes' bookkeeping (begin_pass()): the bodies in a contact in this pass, the
  // bodies a pass must look at, and how many of those each cell holds. Kept, as the scratch of
  // revert_unresolved() (the bodies of a round, and those it tests next) and of step(), so that a
  // tick allocates nothing once warm.
  BodySet in_contact_, unsettled_;
  std::vector<std::uint32_t> unsettled_in_cell_;
  std::vector<std::uint32_t> unresolved_;
  BodySet suspects_;
  std::vector<std::uint32_t> contact_ends_; // step()'s scratch for sorting contacts_
  std::vector<Contact> contacts_by_robot_;
  std::vector<Contact> contacts_;
};

} // namespace adea::sim
