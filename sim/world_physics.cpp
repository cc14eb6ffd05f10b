#include "sim/world_physics.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

#include "sim/config_error.hpp"
#include "sim/random_pose.hpp"
#include "sim/rng.hpp"
#include "sim/sensor_geometry.hpp"
#include "sim/world_sensing.hpp"

namespace adea::sim {

namespace {

// What a world stream is for, in the top byte of its counter; the low bytes carry the tick. Part
// of the reproducibility contract: never renumber.
enum class WorldStream : std::uint64_t { gains = 0, placement = 1, motor = 2, sensing = 3 };

constexpr std::uint64_t stream_counter(WorldStream what, std::uint64_t tick) {
  return (static_cast<std::uint64_t>(what) << 56) | (tick & ((std::uint64_t{1} << 56) - 1));
}

// Random sequential placement of discs jams near 55 % coverage of the plane (Feder 1980) and
// slows down before it. Up to 40 % of the disc the centres may occupy it stays fast (measured: 22
// bodies in the default arena, or 1000 in a 3570 mm one, place in about a millisecond), so
// beyond that placement is refused instead of searched for; the try cap only guards the rest.
constexpr double kMaxStartCoverage = 0.4;
constexpr int kMaxPlacementTries = 1000000;

// Projection passes per tick. A head-on pair or a body against the wall settles in one; bodies
// wedged between others and the wall need a few; what is left is reverted (see step()).
constexpr int kContactPasses = 8;

float gain(Rng& rng, float sd) {
  return std::max(0.0f, 1.0f + sd * rng.normal());
}

void check_world(const char* name, double value, double lo, double hi, bool open_below) {
  check_range(std::string("world.") + name, value, lo, hi, open_below);
}

constexpr double kMinDurationS = 0.001;

// The contact grid's cells per side, at most (a cell: body radius + sensor reach): its cells are
// allocated up front, side x side of them.
constexpr double kMaxGridSide = 2048;

ConfigError too_dense(const WorldParams& p, std::uint32_t robots) {
  return ConfigError(
      "world.arena_diameter_mm",
      std::to_string(robots) + " bodies of radius " + format_number(p.body_radius_mm) +
          " mm do not fit at random into an arena of diameter " +
          format_number(2.0 * p.arena_radius_mm) + " mm (they may cover at most " +
          format_number(100.0 * kMaxStartCoverage) + " % of the disc their centres may occupy)");
}

// Sorts `contacts` and drops repeats (the passes find a contact again in each pass it lasts). By
// robot first, with a counting sort (every robot below `robots`), then each robot's few contacts
// by other: linear in the contacts and robots, where one sort of them all cost 5 % of a tick.
void sort_unique(std::vector<Contact>& contacts, std::uint32_t robots,
                 std::vector<std::uint32_t>& ends, std::vector<Contact>& by_robot) {
  ends.assign(robots + std::size_t{1}, 0);
  for (const Contact& c : contacts) {
    ++ends[c.robot + std::size_t{1}];
  }
  for (std::uint32_t r = 0; r < robots; ++r) {
    ends[r + std::size_t{1}] += ends[r]; // ends[r] is now where robot r's contacts begin
  }
  by_robot.resize(contacts.size());
  for (const Contact& c : contacts) {
    by_robot[ends[c.robot]++] = c; // ends[r] ends up where they end
  }
  contacts.clear();
  auto begin = by_robot.begin();
  for (std::uint32_t r = 0; r < robots; ++r) {
    const auto end = by_robot.begin() + ends[r];
    std::sort(begin, end);
    contacts.insert(contacts.end(), begin, std::unique(begin, end));
    begin = end;
  }
}

} // namespace

RobotTiming robot_timing(const proto::WorldConfig& c) {
  // Durations become timers in the runtime's nanoseconds. At least a millisecond: below 1 ns one
  // rounds to nothing (a timer that fires forever at the same instant), and each tick or gene
  // costs the host work (every body stepped and sensed, every robot's SPI exchange), so that a
  // microsecond's tick would run a 100-second generation for hours.
  check_world("tick_s", c.tick_s(), kMinDurationS, 1.0, false);
  check_world("max_wheel_speed_steps_s", c.max_wheel_speed_steps_s(), 0.0, 100000.0, true);
  check_world("ir_message_air_time_s", c.ir_message_air_time_s(), kMinDurationS, 1.0, false);
  check_world("ir_messages_per_gene", c.ir_messages_per_gene(), 1.0, 64.0, false);
  // A transceiver cannot start a gene before the previous one has left the air.
  const double gene_air_time_s =
      static_cast<double>(c.ir_message_air_time_s()) * c.ir_messages_per_gene();
  check_world("ir_gene_period_s", c.ir_gene_period_s(), gene_air_time_s, 60.0, false);
  return RobotTiming{c.tick_s(), c.ir_gene_period_s(),
                     static_cast<int>(c.max_wheel_speed_steps_s()), gene_air_time_s};
}

WorldParams make_world_params(const proto::WorldConfig& c, const SensorTable& table) {
  check_world("arena_diameter_mm", c.arena_diameter_mm(), 0.0, 100000.0, true);
  check_world("body_radius_mm", c.body_radius_mm(), 0.0, 1000.0, true);
  if (!(c.arena_diameter_mm() > 2.0f * c.body_radius_mm())) {
    throw ConfigError("world.arena_diameter_mm",
                      "must exceed the body diameter " + format_number(2.0 * c.body_radius_mm()) +
                          ", is " + format_number(c.arena_diameter_mm()));
  }
  check_world("axle_mm", c.axle_mm(), 0.0, 2.0 * c.body_radius_mm(), true);
  const RobotTiming timing = robot_timing(c); // tick, top speed, IR timing
  check_world("mm_per_wheel_step", c.mm_per_wheel_step(), 0.0, 10.0, true);
  check_world("sensor_noise_scale", c.sensor_noise_scale(), 0.0, 100.0, false);
  check_world("sensor_aperture_deg", c.sensor_aperture_deg(), 0.0, 179.0, true);
  check_world("sensor_gain_sd", c.sensor_gain_sd(), 0.0, 1.0, false);
  check_world("motor_noise_sd", c.motor_noise_sd(), 0.0, 1.0, false);
  check_world("wheel_gain_sd", c.wheel_gain_sd(), 0.0, 1.0, false);
  check_world("ir_range_mm", c.ir_range_mm(), 0.0, 100000.0, true);
  check_world("ir_loss_probability", c.ir_loss_probability(), 0.0, 1.0, false);

  WorldParams p;
  p.arena_radius_mm = 0.5f * c.arena_diameter_mm();
  p.body_radius_mm = c.body_radius_mm();
  p.axle_mm = c.axle_mm();
  p.tick_s = c.tick_s();
  p.max_wheel_speed_steps_s = c.max_wheel_speed_steps_s();
  p.mm_per_wheel_step = c.mm_per_wheel_step();
  p.sensor_noise_scale = c.sensor_noise_scale();
  p.table = table;
  p.sensor_gain_sd = c.sensor_gain_sd();
  p.motor_noise_sd = c.motor_noise_sd();
  p.wheel_gain_sd = c.wheel_gain_sd();
  p.ir_range_mm = c.ir_range_mm();
  p.ir_message_air_time_s = c.ir_message_air_time_s();
  p.ir_messages_per_gene = c.ir_messages_per_gene();
  p.ir_gene_air_time_s = static_cast<float>(timing.ir_gene_air_time_s);
  p.ir_gene_period_s = c.ir_gene_period_s();
  p.ir_loss_probability = c.ir_loss_probability();

  constexpr std::array<int, 8> kAllMounts{0, 1, 2, 3, 4, 5, 6, 7}; // ps0..ps7
  const SensorRing ring =
      make_sensor_ring(c.sensor_aperture_deg(), p.body_radius_mm, kAllMounts, p.sensors);
  p.cos_half_aperture = ring.cos_half_aperture;
  p.sensor_reach_mm = ring.apex_reach_mm + p.table.range_mm();
  const double cell_mm = static_cast<double>(p.sensor_reach_mm) + p.body_radius_mm;
  if (!(c.arena_diameter_mm() / cell_mm <= kMaxGridSide)) {
    throw ConfigError("world.arena_diameter_mm",
                      format_number(c.arena_diameter_mm()) + " mm spans more than " +
                          format_number(kMaxGridSide) + " cells of the world's contact grid (a " +
                          "cell: body radius + sensor reach, " + format_number(cell_mm) +
                          " mm): make the arena smaller or the body or sensor table larger");
  }
  return p;
}

void check_bodies_fit(const WorldParams& p, std::uint32_t robots) {
  // Coverage of the disc the centres may occupy: the wall wastes the rim, so this is stricter
  // than the bodies' share of the arena's area.
  const double r = p.body_radius_mm;
  const double centre_radius = p.arena_radius_mm - r;
  if (static_cast<double>(robots) * r * r > kMaxStartCoverage * centre_radius * centre_radius) {
    throw too_dense(p, robots);
  }
}

// ---- Sensing ----------------------------------------------------------------------------------

namespace {

// Slack on sense()'s culls of whole bodies, so that float rounding (of a sensor's offset from its
// body's centre, of positions at the arena's scale) can never cull what a sensor could see: what
// lies within the slack past a cull's edge is measured like anything else (and reads nothing).
float sense_slack_mm(float arena_radius_mm) {
  return 1.0f + 16.0f * arena_radius_mm * FLT_EPSILON;
}

} // namespace

WorldPhysics::SenseReach::SenseReach(const WorldParams& p)
    : ring(p.sensors, p.cos_half_aperture), wall(p.arena_radius_mm, p.table.range_mm()),
      body(p.body_radius_mm, p.table.range_mm()) {
  // A sensor's apex lies within sensor_reach_mm - range of its body's centre.
  const float slack = sense_slack_mm(p.arena_radius_mm);
  wall_free_mm = p.arena_radius_mm - p.sensor_reach_mm - slack;
  body_reach_mm = p.sensor_reach_mm + p.body_radius_mm + slack;
}

// ---- WorldPhysics -----------------------------------------------------------------------------

WorldPhysics::WorldPhysics(WorldParams params, std::uint32_t robots, std::uint64_t seed)
    : params_(std::move(params)), seed_(seed), reach_(params_) {
  const float radius = params_.arena_radius_mm;
  // Bodies are separated to a hair more than touching, so that float rounding of the projection
  // can never leave them a hair overlapping: 1 um, or a few float steps at the arena's scale.
  contact_skin_mm_ = 1e-3f + 8.0f * radius * FLT_EPSILON;
  // One cell per sensor reach: a body's sensing looks at the 3 x 3 cells round it.
  grid_.reset(radius, params_.sensor_reach_mm + params_.body_radius_mm, robots);

  gains_.resize(robots);
  streams_.resize(robots);
  for (std::uint32_t i = 0; i < robots; ++i) {
    streams_[i] = stream_family(seed_, i, StreamPurpose::world);
    Rng rng(family_seed(streams_[i], stream_counter(WorldStream::gains, 0)));
    gains_[i].sensor = gain(rng, params_.sensor_gain_sd);
    gains_[i].left = gain(rng, params_.wheel_gain_sd);
    gains_[i].right = gain(rng, params_.wheel_gain_sd);
  }
  place_bodies(robots);
  grid_.rebuild(poses_); // each cell in id order, as contact resolution visits them
  previous_ = poses_;
  suspects_.reset(robots);
  unsettled_.reset(robots);
  in_contact_.reset(robots);
  unsettled_in_cell_.assign(grid_.cells(), 0);
}

void WorldPhysics::place_bodies(std::uint32_t robots) {
  const float r = params_.body_radius_mm;
  check_bodies_fit(params_, robots);
  const float free_radius = params_.arena_radius_mm - r - contact_skin_mm_;
  poses_.clear();
  poses_.reserve(robots);
  grid_.clear();
  for (std::uint32_t i = 0; i < robots; ++i) {
    Rng rng(family_seed(streams_[i], stream_counter(WorldStream::placement, 0)));
    for (int tries = 0;; ++tries) {
      if (tries == kMaxPlacementTries) {
        throw too_dense(params_, robots);
      }
      const Vec2 p = uniform_in_disc(rng, free_radius);
      if (!overlaps_any(i, p)) {
        poses_.push_back({p, uniform_heading(rng)});
        grid_.insert(i, p);
        break;
      }
    }
  }
}

bool WorldPhysics::overlaps_any(std::uint32_t robot, Vec2 p) const {
  const float touch = 2.0f * params_.body_radius_mm;
  return grid_.any_near(p, touch, [&](std::uint32_t j) {
    return j != robot && norm2(poses_[j].position_mm - p) < touch * touch;
  });
}

void WorldPhysics::step(const std::vector<WheelSpeeds>& commands) {
  if (commands.size() != poses_.size()) {
    throw std::invalid_argument("WorldPhysics::step: " + std::to_string(commands.size()) +
                                " commands for " + std::to_string(poses_.size()) + " robots");
  }
  previous_ = poses_;
  contacts_.clear();
  const int max = params_.max_wheel_speed_steps_s;
  for (std::uint32_t i = 0; i < poses_.size(); ++i) {
    Rng rng(family_seed(streams_[i], stream_counter(WorldStream::motor, tick_)));
    // Drawn whatever the sd, so that switching the noise off changes no other draw.
    float z_left = 0.0f, z_right = 0.0f;
    rng.normal_pair(z_left, z_right);
    const float noise_left = 1.0f + params_.motor_noise_sd * z_left;
    const float noise_right = 1.0f + params_.motor_noise_sd * z_right;
    const float left = static_cast<float>(std::clamp(commands[i].left_steps_s, -max, max)) *
                       params_.mm_per_wheel_step * gains_[i].left * noise_left;
    const float right = static_cast<float>(std::clamp(commands[i].right_steps_s, -max, max)) *
                        params_.mm_per_wheel_step * gains_[i].right * noise_right;
    advance_pose(poses_[i], left, right, params_.axle_mm, params_.tick_s);
  }
  resolve_contacts();
  sort_unique(contacts_, robots(), contact_ends_, contacts_by_robot_);
  ++tick_;
}

void WorldPhysics::resolve_contacts() {
  // Projection (position-based dynamics, Jakobsen 2001): remove each contact's overlap along its
  // normal and keep the tangential motion, which is what makes bodies slide.
  // Whether grid_ holds the current positions: so after a pass that moved nothing.
  bool grid_current = false;
  for (int pass = 0; pass < kContactPasses; ++pass) {
    if (!project_pass(pass == 0)) {
      grid_current = true;
      break;
    }
  }
  revert_unresolved(grid_current);
}

// A pass is Gauss-Seidel: each projection sees the ones before it, so its order is part of the
// results, and a pass may skip only what cannot change them. Two bodies neither of which has been
// in a contact since they were last found apart are apart still, at the same positions, so in the
// same cells: after the first pass, a pass looks only at pairs with an unsettled body, one in a
// contact in the last pass or so far in this one (most bodies touch nothing, or settle in a pass
// or two, while a few wedged ones keep every pass going).
void WorldPhysics::begin_pass(bool first) {
  for (const std::uint32_t id : unsettled_.ids()) {
    unsettled_in_cell_[grid_.cell_of(id)] = 0; // the cells of the grid it was counted in
  }
  unsettled_.clear();
  grid_.rebuild(poses_);
  if (!first) {
    for (const std::uint32_t id : in_contact_.ids()) {
      unsettle(id);
    }
  }
  in_contact_.clear();
}

void WorldPhysics::unsettle(std::uint32_t id) {
  if (unsettled_.insert(id)) {
    ++unsettled_in_cell_[grid_.cell_of(id)];
  }
}

void WorldPhysics::note_contact(std::uint32_t id, bool first) {
  in_contact_.insert(id);
  if (!first) {
    unsettle(id); // from now on in this pass too
  }
}

bool WorldPhysics::project_pass(bool first) {
  const std::uint32_t n = robots();
  const float touch = 2.0f * params_.body_radius_mm;
  const float wall = params_.arena_radius_mm - params_.body_radius_mm;
  const float wall_inside = wall - contact_skin_mm_;
  begin_pass(first);
  // In the first pass every body counts as unsettled: all of them have just driven.
  const auto unsettled = [&](std::uint32_t id) { return first || unsettled_.contains(id); };
  bool moved = false;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Vec2 centre = poses_[i].position_mm;
    if (!unsettled(i) && !grid_.any_cell_near(centre, touch, [&](std::size_t cell) {
          return unsettled_in_cell_[cell] != 0;
        })) {
      continue; // nothing unsettled in the cells it would look at
    }
    grid_.for_each_near(centre, touch, [&](std::uint32_t j) {
      // Each pair once; one of the two unsettled (i may become so on the way); overlapping.
      if (j > i && (unsettled(i) || unsettled(j)) &&
          norm2(poses_[j].position_mm - poses_[i].position_mm) < touch * touch) {
        separate(i, j);
        moved = true;
        note_contact(i, first);
        note_contact(j, first);
        contacts_.push_back({i, static_cast<std::int32_t>(j)});
      }
    });
  }
  // The wall last, so that a pass never ends with a body pushed through it. A settled body has
  // not moved since the wall last let it be; and each body meets the wall alone, in any order.
  const auto wall_back = [&](std::uint32_t i) {
    Vec2& p = poses_[i].position_mm;
    const float r2 = norm2(p);
    if (r2 > wall * wall) {
      p = (wall_inside / std::sqrt(r2)) * p;
      moved = true;
      note_contact(i, first);
      contacts_.push_back({i, kWallContact});
    }
  };
  if (first) {
    for (std::uint32_t i = 0; i < n; ++i) {
      wall_back(i);
    }
  } else {
    for (const std::uint32_t i : unsettled_.ids()) {
      wall_back(i); // note_contact() adds no new unsettled body here: i is one
    }
  }
  return moved;
}

void WorldPhysics::separate(std::uint32_t i, std::uint32_t j) {
  const float separated = 2.0f * params_.body_radius_mm + contact_skin_mm_;
  Vec2& pi = poses_[i].position_mm;
  Vec2& pj = poses_[j].position_mm;
  const Vec2 between = pj - pi;
  const float d = std::sqrt(norm2(between));
  // Coincident centres (only ever by a freak of rounding): part along i's heading.
  const Vec2 normal = d > 0.0f ? (1.0f / d) * between : poses_[i].heading;
  const float overlap = separated - d;
  // Each body gives back its share of the approach this tick: a body driven into one at rest
  // stops against it instead of pushing it; two meeting head-on share the overlap.
  const float ai = std::max(0.0f, dot(pi - previous_[i].position_mm, normal));
  const float aj = std::max(0.0f, -dot(pj - previous_[j].position_mm, normal));
  const float wi = ai + aj > 0.0f ? ai / (ai + aj) : 0.5f;
  pi = pi - (wi * overlap) * normal;
  pj = pj + ((1.0f - wi) * overlap) * normal;
}

bool WorldPhysics::unresolved(std::uint32_t robot) const {
  const Vec2 p = poses_[robot].position_mm;
  const float wall = params_.arena_radius_mm - params_.body_radius_mm;
  return norm2(p) > wall * wall || overlaps_any(robot, p);
}

void WorldPhysics::revert_unresolved(bool grid_current) {
  // The guarantee: a body still past the wall or overlapping keeps its previous position (valid,
  // by induction) and only turns, which a disc may always do. Reverting a body can uncover an
  // overlap with one that moved into its old place, so repeat; each round reverts at least one
  // more body (two reverted bodies never overlap), so this ends within n rounds.
  if (!grid_current) {
    grid_.rebuild(poses_);
  }
  unresolved_.clear();
  for (std::uint32_t i = 0; i < robots(); ++i) {
    if (unresolved(i)) {
      unresolved_.push_back(i);
    }
  }
  const float touch = 2.0f * params_.body_radius_mm;
  while (!unresolved_.empty()) {
    for (const std::uint32_t i : unresolved_) {
      note_unresolved(i); // contacts_ is sorted in step(): the order of notes does not matter
    }
    for (const std::uint32_t i : unresolved_) {
      poses_[i].position_mm = previous_[i].position_mm;
    }
    grid_.rebuild(poses_);
    // Only the bodies just reverted moved, so a body left past the wall or overlapping is one of
    // them or touches one of them now: the next round tests those, not every body.
    suspects_.clear();
    for (const std::uint32_t i : unresolved_) {
      const Vec2 p = poses_[i].position_mm;
      suspects_.insert(i);
      grid_.for_each_near(p, touch, [&](std::uint32_t j) {
        if (j != i && norm2(poses_[j].position_mm - p) < touch * touch) {
          suspects_.insert(j);
        }
      });
    }
    unresolved_.clear();
    for (const std::uint32_t j : suspects_.ids()) {
      if (unresolved(j)) {
        unresolved_.push_back(j);
      }
    }
  }
}

void WorldPhysics::note_unresolved(std::uint32_t i) {
  // What the passes left: the wall, or bodies still overlapping (each pair once, by its lower id).
  const Vec2 p = poses_[i].position_mm;
  const float wall = params_.arena_radius_mm - params_.body_radius_mm;
  if (norm2(p) > wall * wall) {
    contacts_.push_back({i, kWallContact});
  }
  const float touch = 2.0f * params_.body_radius_mm;
  grid_.for_each_near(p, touch, [&](std::uint32_t j) {
    if (j != i && norm2(poses_[j].position_mm - p) < touch * touch) {
      contacts_.push_back({std::min(i, j), static_cast<std::int32_t>(std::max(i, j))});
    }
  });
}

ProximityReadings WorldPhysics::sense(std::uint32_t robot) const {
  const Pose& me = poses_.at(robot);
  const Vec2 centre = me.position_mm;
  std::array<float, 8> distance;
  distance.fill(kNothingSeen);
  const float free = reach_.wall_free_mm;
  bool wall_pending = !(free > 0.0f && norm2(centre) < free * free);
  bool seen = wall_pending;
  // The bodies near enough for any sensor to see, measured a few at a time: the buffer is this
  // call's own, so that calls may run concurrently.
  std::array<Vec2, 16> near;
  std::size_t count = 0;
  const auto measure = [&] {
    ring_distances(reach_.ring, me, wall_pending ? &reach_.wall : nullptr, reach_.body,
                   std::span(near).first(count), distance);
    wall_pending = false;
    count = 0;
  };
  // One query for all eight sensors.
  const float body_reach2 = reach_.body_reach_mm * reach_.body_reach_mm;
  grid_.for_each_near(centre, reach_.body_reach_mm, [&](std::uint32_t j) {
    const Vec2 other = poses_[j].position_mm;
    if (j != robot && norm2(other - centre) <= body_reach2) {
      near[count++] = other;
      seen = true;
      if (count == near.size()) {
        measure();
      }
    }
  });
  if (wall_pending || count > 0) {
    measure();
  }
  // Nothing in reach reads 0 on every sensor whatever the noise: no stream is needed.
  return seen ? readings(robot, distance) : ProximityReadings{};
}

ProximityReadings WorldPhysics::readings(std::uint32_t robot,
                                         const std::array<float, 8>& distance_mm) const {
  const SensorTable& table = params_.table;
  Rng rng(family_seed(streams_[robot], stream_counter(WorldStream::sensing, tick_)));
  const std::array<float, 8> table_raw = ring_raw(table, distance_mm);
  ProximityReadings out{};
  static_assert(std::tuple_size_v<ProximityReadings> % 2 == 0);
  for (std::size_t k = 0; k < out.size(); k += 2) {
    // Sensors 2m and 2m+1 take the m-th Gaussian pair, drawn whether they see anything or not, so
    // that every sensor's noise always comes from the same place in the stream. A reading of 0
    // stays 0 whatever the draw (z is finite): a pair that only such readings take is skipped,
    // its log unspent.
    const float raw[2] = {table_raw[k] * gains_[robot].sensor,
                          table_raw[k + 1] * gains_[robot].sensor};
    if (raw[0] == 0.0f && raw[1] == 0.0f) {
      rng.skip_normal_pair();
      continue; // out[k] and out[k + 1] are 0
    }
    float z[2];
    rng.normal_pair(z[0], z[1]);
    for (std::size_t m = 0; m < 2; ++m) {
      if (raw[m] != 0.0f) {
        const float noise =
            table.noise_at(distance_mm[k + m]) * raw[m] * params_.sensor_noise_scale;
        const float noisy = raw[m] + noise * z[m];
        out[k + m] =
            static_cast<std::uint16_t>(std::lround(std::clamp(noisy, 0.0f, epuck::kRawFullScale)));
      }
    }
  }
  return out;
}

void WorldPhysics::neighbours(std::uint32_t robot, float range_mm,
                              std::vector<std::uint32_t>& out) const {
  out.clear();
  const Vec2 centre = poses_.at(robot).position_mm;
  if (!(range_mm >= 0.0f)) {
    return;
  }
  grid_.for_each_near(centre, range_mm, [&](std::uint32_t j) {
    if (j != robot && norm2(poses_[j].position_mm - centre) <= range_mm * range_mm) {
      out.push_back(j);
    }
  });
  std::sort(out.begin(), out.end()); // the grid lists by cell, callers want ids
}

Pose WorldPhysics::checked_pose(std::uint32_t robot, const Pose& pose) const {
  const std::string who = "WorldPhysics::set_pose: robot " + std::to_string(robot);
  const float h2 = norm2(pose.heading);
  if (!(h2 > 0.0f) || !std::isfinite(h2)) {
    throw std::invalid_argument(who + ": the heading must be a non-zero vector");
  }
  const float wall = params_.arena_radius_mm - params_.body_radius_mm;
  if (!(norm2(pose.position_mm) <= wall * wall)) {
    throw std::invalid_argument(who + " would cross the wall");
  }
  return {pose.position_mm, (1.0f / std::sqrt(h2)) * pose.heading};
}

void WorldPhysics::set_pose(std::uint32_t robot, const Pose& pose) {
  if (robot >= robots()) {
    throw std::invalid_argument("WorldPhysics::set_pose: no robot " + std::to_string(robot));
  }
  const Pose checked = checked_pose(robot, pose);
  if (overlaps_any(robot, checked.position_mm)) {
    throw std::invalid_argument("WorldPhysics::set_pose: robot " + std::to_string(robot) +
                                " would overlap another body");
  }
  poses_[robot] = checked;
  grid_.rebuild(poses_);
  contacts_.clear();
}

void WorldPhysics::set_poses(const std::vector<Pose>& poses) {
  if (poses.size() != poses_.size()) {
    throw std::invalid_argument("WorldPhysics::set_poses: " + std::to_string(poses.size()) +
                                " poses for " + std::to_string(poses_.size()) + " robots");
  }
  std::vector<Pose> checked(poses.size());
  for (std::uint32_t i = 0; i < poses.size(); ++i) {
    checked[i] = checked_pose(i, poses[i]);
  }
  std::swap(poses_, checked);
  grid_.rebuild(poses_);
  contacts_.clear();
  for (std::uint32_t i = 0; i < poses_.size(); ++i) {
    if (overlaps_any(i, poses_[i].position_mm)) {
      std::swap(poses_, checked); // restore the previous layout
      grid_.rebuild(poses_);
      throw std::invalid_argument("WorldPhysics::set_poses: robot " + std::to_string(i) +
                                  " would overlap another body");
    }
  }
}

} // namespace adea::sim
