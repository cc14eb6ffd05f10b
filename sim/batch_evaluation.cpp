#include "sim/batch_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "sim/sensor_geometry.hpp"

// How this stays bit-identical to evaluate_genome(): every lane loop below is the scalar code of
// sensor_geometry.cpp, evaluation.cpp, controller.hpp, fitness.hpp and kinematics.cpp with the
// same float expressions in the same order (the build has -ffp-contract=off, so no FMA, save the
// one place GCC 12 fuses anyway: see scalar_fuses_view_rotations(); sqrt and division are
// correctly rounded IEEE operations in both). Where the scalar code branches or
// culls (skips work whose answer it knows), the lanes compute every candidate and select the one
// the scalar branch would have taken, so the value is the same bits whatever the other
// candidates hold (NaN and inf included). The one scalar path not copied is advance_pose()'s
// std::cos/std::sin for turn angles >= 0.25 rad: lanes that take it are redone by advance_pose()
// itself. The file is compiled with -fno-math-errno (sim/CMakeLists.txt) so that std::sqrt
// vectorises (errno is never read here, and the results do not change), with the cost model off
// (GCC 12 judges the mask loops unprofitable and leaves them scalar) and 512-bit vectors.

namespace adea::sim {

namespace {

constexpr int kInputs = epuck::kControllerInputs;
constexpr float kInf = kNothingSeen;
// kinematics.cpp's kSeriesLimit: at or beyond it advance_pose() uses std::cos and std::sin.
constexpr float kSeriesLimit = 0.25f;

// The model's numbers as the scalar code forms them (same expressions, so the same roundings),
// once per batch instead of once per use.
struct Constants {
  explicit Constants(const Model& m)
      : n(static_cast<int>(m.clones)), steps(m.evaluation_steps), range(m.sensor_table.range_mm()),
        arena_radius(m.arena_radius_mm), arena_radius2(m.arena_radius_mm * m.arena_radius_mm),
        inner(m.arena_radius_mm - range), inner2(inner * inner), body_radius(m.body_radius_mm),
        body_radius2(m.body_radius_mm * m.body_radius_mm),
        body_range_reach2((range + m.body_radius_mm) * (range + m.body_radius_mm)),
        wall_free(m.arena_radius_mm - m.sensor_reach_mm), wall_free2(wall_free * wall_free),
        body_reach2((m.sensor_reach_mm + m.body_radius_mm) *
                    (m.sensor_reach_mm + m.body_radius_mm)),
        cos_half(m.cos_half_aperture), noise_raw(m.sensor_noise_raw),
        full_scale_raw(m.activation_full_scale_raw), per_raw(m.activation_per_raw),
        bias(m.motor_bias), max_speed(m.max_wheel_speed_mm_s), axle(m.axle_mm), step_s(m.step_s),
        collide_wall2((m.arena_radius_mm - m.body_radius_mm) *
                      (m.arena_radius_mm - m.body_radius_mm)),
        collide_gap2((2.0f * m.body_radius_mm) * (2.0f * m.body_radius_mm)),
        per_step_products(m.fitness == FitnessReading::average_of_products) {
    for (const auto& p : m.sensor_table.points()) {
      table_d.push_back(p.distance_mm);
      table_raw.push_back(p.raw);
    }
    // SensorTable's raw_slope_, by its constructor's expression.
    for (std::size_t i = 0; i + 1 < table_d.size(); ++i) {
      table_slope.push_back((table_raw[i + 1] - table_raw[i]) / (table_d[i + 1] - table_d[i]));
    }
  }

  int n;
  std::uint32_t steps;
  float range;
  float arena_radius, arena_radius2;
  float inner, inner2; // wall_distance()'s, and sense_distances()' wall_inner
  float body_radius, body_radius2, body_range_reach2;
  float wall_free, wall_free2, body_reach2; // sense_distances()' culling
  float cos_half;
  float noise_raw, full_scale_raw, per_raw, bias;
  float max_speed, axle, step_s;
  float collide_wall2, collide_gap2; // find_collision()'s
  bool per_step_products;
  std::vector<float> table_d, table_raw, table_slope;
};

// wall_distance() with its branches as selects, innermost branch first.
inline float wall_distance_lane(const Constants& c, float ox, float oy, float ax, float ay,
                                float lx, float ly, float rx, float ry) {
  const float r2 = ox * ox + oy * oy;
  const float r = std::sqrt(r2);
  const float inv = 1.0f / r;
  const float outx = inv * ox;
  const float outy = inv * oy;
  // clamp_into_view(fov, outward, 1.0f, inside): 1.0f * cos_half is cos_half exactly.
  const bool inside = outx * ax + outy * ay >= c.cos_half;
  const bool to_left = ax * outy - ay * outx >= 0.0f;
  const bool off_centre = r > 0.0f;
  const float dx = off_centre ? (to_left ? lx : rx) : ax;
  const float dy = off_centre ? (to_left ? ly : ry) : ay;
  const float b = ox * dx + oy * dy;
  const float t = -b + std::sqrt(b * b - (r2 - c.arena_radius2));
  float out = t <= c.range ? t : kInf;
  const float d = c.arena_radius - r;
  out = off_centre & inside ? (d <= c.range ? d : kInf) : out;
  out = r >= c.arena_radius ? 0.0f : out;
  out = (c.inner > 0.0f) & (r2 < c.inner2) ? kInf : out;
  return out;
}

// body_distance() with its branches as selects, innermost branch first.
inline float body_distance_lane(const Constants& c, float ox, float oy, float ax, float ay,
                                float lx, float ly, float rx, float ry, float cx, float cy) {
  const float tox = cx - ox;
  const float toy = cy - oy;
  const float d2 = tox * tox + toy * toy;
  const float d = std::sqrt(d2);
  const bool inside = tox * ax + toy * ay >= d * c.cos_half;
  const bool to_left = ax * toy - ay * tox >= 0.0f;
  const float ex = to_left ? lx : rx;
  const float ey = to_left ? ly : ry;
  const float gap = d - c.body_radius;
  const float along = tox * ex + toy * ey;
  const float off2 = d2 - along * along;
  const float t = along - std::sqrt(c.body_radius2 - off2);
  float out = t <= c.range ? t : kInf;
  out = off2 > c.body_radius2 ? kInf : out;
  out = along <= 0.0f ? kInf : out;
  out = inside ? (gap <= c.range ? gap : kInf) : out;
  out = d <= c.body_radius ? 0.0f : out;
  out = d2 > c.body_range_reach2 ? kInf : out;
  return out;
}

// Everything one batch of K lanes carries, structure of arrays: [robot][lane] or [lane].
// Masks are int32 so that they share the floats' vector layout.
template <int K> struct Lanes {
  alignas(64) float px[kMaxClones][K];
  alignas(64) float py[kMaxClones][K];
  alignas(64) float hx[kMaxClones][K];
  alignas(64) float hy[kMaxClones][K];
  alignas(64) float w[kGenomeLength][K];
  alignas(64) std::uint64_t s0[K];
  alignas(64) std::uint64_t s1[K];
  alignas(64) std::uint64_t s2[K];
  alignas(64) std::uint64_t s3[K];
  alignas(64) float sum_v[kMaxClones][K];
  alignas(64) float sum_dv[kMaxClones][K];
  alignas(64) float sum_p[kMaxClones][K];
  alignas(64) float sum_prod[kMaxClones][K];
  alignas(64) std::int32_t active[K];
  alignas(64) std::int32_t steps_run[K];
  alignas(64) std::int32_t cause[K];
  alignas(64) std::int32_t robot_a[K];
  alignas(64) std::int32_t robot_b[K];

  // Scratch of one step.
  alignas(64) float left[kMaxClones][K];
  alignas(64) float right[kMaxClones][K];
  alignas(64) float dist[kInputs][K];
  alignas(64) float u[kInputs][K];
  alignas(64) std::int32_t near_wall[K];
  alignas(64) std::int32_t near[kMaxClones][K];
  alignas(64) std::int32_t body_in[K];
  alignas(64) float ox[K];
  alignas(64) float oy[K];
  alignas(64) float ax[K];
  alignas(64) float ay[K];
  alignas(64) float lx[K];
  alignas(64) float ly[K];
  alignas(64) float rx[K];
  alignas(64) float ry[K];
  alignas(64) float seg_d[K];
  alignas(64) float seg_raw[K];
  alignas(64) float seg_slope[K];
  alignas(64) float old_px[K];
  alignas(64) float old_py[K];
  alignas(64) float old_hx[K];
  alignas(64) float old_hy[K];
  alignas(64) std::int32_t big_turn[K];
};

// sense_distances() for body `i` in every lane, into L.dist.
template <int K> void sense(const Model& model, const Constants& c, Lanes<K>& L, int i) {
  const bool wall_always_near = c.wall_free <= 0.0f;
  const bool inner_nonpositive = c.inner <= 0.0f;
  for (int l = 0; l < K; ++l) {
    const float x = L.px[i][l];
    const float y = L.py[i][l];
    L.near_wall[l] = wall_always_near | (x * x + y * y >= c.wall_free2);
  }
  for (int j = 0; j < c.n; ++j) {
    if (j == i) {
      continue;
    }
    for (int l = 0; l < K; ++l) {
      const float dx = L.px[j][l] - L.px[i][l];
      const float dy = L.py[j][l] - L.py[i][l];
      L.near[j][l] = dx * dx + dy * dy <= c.body_reach2;
    }
  }
  for (int k = 0; k < kInputs; ++k) {
    // Locals, so that the loop does not reload them through a pointer that might alias L.
    const SensorGeometry s = model.sensors[k];
    for (int l = 0; l < K; ++l) {
      L.body_in[l] = 0;
    }
    for (int l = 0; l < K; ++l) {
      const float hx = L.hx[i][l];
      const float hy = L.hy[i][l];
      const float ox = L.px[i][l] + (hx * s.position_mm.x - hy * s.position_mm.y);
      const float oy = L.py[i][l] + (hy * s.position_mm.x + hx * s.position_mm.y);
      const float ax = hx * s.axis.x - hy * s.axis.y;
      const float ay = hy * s.axis.x + hx * s.axis.y;
      const float lx = hx * s.left_edge.x - hy * s.left_edge.y;
      const float ly = hy * s.left_edge.x + hx * s.left_edge.y;
      const float rx = hx * s.right_edge.x - hy * s.right_edge.y;
      const float ry = hy * s.right_edge.x + hx * s.right_edge.y;
      const std::int32_t wall_in_reach =
          L.near_wall[l] & (inner_nonpositive | (ox * ox + oy * oy >= c.inner2));
      const float wall = wall_distance_lane(c, ox, oy, ax, ay, lx, ly, rx, ry);
      L.dist[k][l] = wall_in_reach != 0 ? wall : kInf;
      L.ox[l] = ox;
      L.oy[l] = oy;
      L.ax[l] = ax;
      L.ay[l] = ay;
      L.lx[l] = lx;
      L.ly[l] = ly;
      L.rx[l] = rx;
      L.ry[l] = ry;
    }
    for (int j = 0; j < c.n; ++j) {
      if (j == i) {
        continue;
      }
      for (int l = 0; l < K; ++l) {
        const float dx = L.px[j][l] - L.ox[l];
        const float dy = L.py[j][l] - L.oy[l];
        L.body_in[l] |= L.near[j][l] & (dx * dx + dy * dy <= c.body_range_reach2);
      }
    }
    // The scalar loop visits the near bodies in index order, keeping the first smallest.
    for (int j = 0; j < c.n; ++j) {
      if (j == i) {
        continue;
      }
      for (int l = 0; l < K; ++l) {
        const float d = body_distance_lane(c, L.ox[l], L.oy[l], L.ax[l], L.ay[l], L.lx[l], L.ly[l],
                                           L.rx[l], L.ry[l], L.px[j][l], L.py[j][l]);
        const bool counted = (L.near[j][l] & L.body_in[l]) != 0;
        L.dist[k][l] = counted & (d < L.dist[k][l]) ? d : L.dist[k][l];
      }
    }
  }
}

// Three Rng::uniform01_pair() draws per lane, into L.u, as the scalar loop draws them.
template <int K> void draw_noise(Lanes<K>& L) {
  for (int k = 0; k < kInputs; k += 2) {
    for (int l = 0; l < K; ++l) {
      // Rng::next_u64(), xoshiro256+.
      const std::uint64_t x = L.s0[l] + L.s3[l];
      const std::uint64_t t = L.s1[l] << 17;
      L.s2[l] ^= L.s0[l];
      L.s3[l] ^= L.s1[l];
      L.s1[l] ^= L.s2[l];
      L.s0[l] ^= L.s3[l];
      L.s2[l] ^= t;
      L.s3[l] = (L.s3[l] << 45) | (L.s3[l] >> 19);
      // Both are below 2^24, so going through int32 gives the same float as from uint64.
      L.u[k][l] = static_cast<float>(static_cast<std::int32_t>(x >> 40)) * (1.0f / 16777216.0f);
      L.u[k + 1][l] = static_cast<float>(static_cast<std::int32_t>((x >> 16) & 0xffffffu)) *
                      (1.0f / 16777216.0f);
    }
  }
}

// sensor_activation() of each L.dist into L.dist (SensorTable::raw_at as a scan of selects).
template <int K> void activate(const Constants& c, Lanes<K>& L) {
  const std::size_t points = c.table_d.size();
  for (int k = 0; k < kInputs; ++k) {
    for (int l = 0; l < K; ++l) {
      L.seg_d[l] = c.table_d[0];
      L.seg_raw[l] = c.table_raw[0];
      L.seg_slope[l] = c.table_slope[0];
    }
    // raw_at's segment: the last i with table_d[i] <= d (distances strictly increase).
    for (std::size_t p = 1; p + 1 < points; ++p) {
      const float pd = c.table_d[p];
      const float praw = c.table_raw[p];
      const float pslope = c.table_slope[p];
      for (int l = 0; l < K; ++l) {
        const bool past = pd <= L.dist[k][l];
        L.seg_d[l] = past ? pd : L.seg_d[l];
        L.seg_raw[l] = past ? praw : L.seg_raw[l];
        L.seg_slope[l] = past ? pslope : L.seg_slope[l];
      }
    }
    const float front_d = c.table_d[0];
    const float front_raw = c.table_raw[0];
    for (int l = 0; l < K; ++l) {
      const float d = L.dist[k][l];
      float raw = L.seg_raw[l] + L.seg_slope[l] * (d - L.seg_d[l]);
      raw = d <= front_d ? front_raw : raw;
      raw = !(d < c.range) ? 0.0f : raw;
      raw += c.noise_raw * (2.0f * L.u[k][l] - 1.0f);
      // std::clamp(raw, 0, full_scale): lo if v < lo, else hi if hi < v, else v.
      raw = raw < 0.0f ? 0.0f : (c.full_scale_raw < raw ? c.full_scale_raw : raw);
      L.dist[k][l] = raw * c.per_raw;
    }
  }
}

inline float clamp_unit_lane(float v) {
  return v < -1.0f ? -1.0f : (v > 1.0f ? 1.0f : v);
}

// Controller and fitness of body `i` from the activations in L.dist.
template <int K> void control(const Constants& c, Lanes<K>& L, int i) {
  for (int l = 0; l < K; ++l) {
    float most = 0.0f;
    for (int k = 0; k < kInputs; ++k) {
      const float a = L.dist[k][l];
      most = most < a ? a : most; // std::max(most, a)
    }
    const float h1 = L.w[0][l] * L.dist[0][l] + L.w[1][l] * L.dist[1][l] + L.w[2][l] * L.dist[2][l];
    const float h2 = L.w[3][l] * L.dist[3][l] + L.w[4][l] * L.dist[4][l] + L.w[5][l] * L.dist[5][l];
    const float left = clamp_unit_lane(L.w[6][l] * h1 + L.w[7][l] * h2 + c.bias);
    const float right = clamp_unit_lane(L.w[8][l] * h1 + L.w[9][l] * h2 + c.bias);
    L.left[i][l] = left;
    L.right[i][l] = right;
    // FitnessAccumulator::add_step, masked: an ended lane's sums stay as they were.
    const float v = 0.5f * (std::fabs(left) + std::fabs(right));
    const float dv = 0.5f * std::fabs(left - right);
    const bool on = L.active[l] != 0;
    L.sum_v[i][l] = on ? L.sum_v[i][l] + v : L.sum_v[i][l];
    L.sum_dv[i][l] = on ? L.sum_dv[i][l] + dv : L.sum_dv[i][l];
    L.sum_p[i][l] = on ? L.sum_p[i][l] + most : L.sum_p[i][l];
    L.dist[0][l] = v; // kept for the per-step product below
    L.dist[1][l] = dv;
    L.dist[2][l] = most;
  }
  if (c.per_step_products) {
    for (int l = 0; l < K; ++l) {
      // utility_of(step)
      const float prod = L.dist[0][l] * (1.0f - std::sqrt(L.dist[1][l])) * (1.0f - L.dist[2][l]);
      L.sum_prod[i][l] = L.active[l] != 0 ? L.sum_prod[i][l] + prod : L.sum_prod[i][l];
    }
  }
}

// advance_pose() of body `i` in every active lane.
template <int K> void advance(const Model& model, const Constants& c, Lanes<K>& L, int i) {
  std::int32_t any_big = 0;
  for (int l = 0; l < K; ++l) {
    const float left_mm_s = L.left[i][l] * c.max_speed;
    const float right_mm_s = L.right[i][l] * c.max_speed;
    const float forward = 0.5f * (left_mm_s + right_mm_s) * c.step_s;
    const float phi = (right_mm_s - left_mm_s) / c.axle * c.step_s;
    const float p2 = phi * phi;
    const float cos_phi =
        1.0f - p2 * (1.0f / 2 - p2 * (1.0f / 24 - p2 * (1.0f / 720 - p2 * (1.0f / 40320))));
    const float sin_phi = phi * (1.0f - p2 * (1.0f / 6 - p2 * (1.0f / 120 - p2 * (1.0f / 5040))));
    const float sinc = 1.0f - p2 * (1.0f / 6 - p2 * (1.0f / 120 - p2 * (1.0f / 5040)));
    const float versinc =
        phi * (1.0f / 2 - p2 * (1.0f / 24 - p2 * (1.0f / 720 - p2 * (1.0f / 40320))));
    const float hx = L.hx[i][l];
    const float hy = L.hy[i][l];
    const float locx = forward * sinc;
    const float locy = forward * versinc;
    const float nx = L.px[i][l] + (hx * locx - hy * locy);
    const float ny = L.py[i][l] + (hy * locx + hx * locy);
    const float gx = hx * cos_phi - hy * sin_phi;
    const float gy = hy * cos_phi + hx * sin_phi;
    const float k = 1.5f - 0.5f * (gx * gx + gy * gy);
    const bool on = L.active[l] != 0;
    const std::int32_t big = on & !(std::fabs(phi) < kSeriesLimit);
    L.big_turn[l] = big;
    any_big |= big;
    L.old_px[l] = L.px[i][l];
    L.old_py[l] = L.py[i][l];
    L.old_hx[l] = hx;
    L.old_hy[l] = hy;
    L.px[i][l] = on ? nx : L.px[i][l];
    L.py[i][l] = on ? ny : L.py[i][l];
    L.hx[i][l] = on ? k * gx : hx;
    L.hy[i][l] = on ? k * gy : hy;
  }
  if (any_big == 0) {
    return;
  }
  // Turns the series does not cover (never with the e-puck's figures): the scalar code itself.
  for (int l = 0; l < K; ++l) {
    if (L.big_turn[l] != 0) {
      Pose pose{{L.old_px[l], L.old_py[l]}, {L.old_hx[l], L.old_hy[l]}};
      advance_pose(pose, L.left[i][l] * model.max_wheel_speed_mm_s,
                   L.right[i][l] * model.max_wheel_speed_mm_s, model.axle_mm, model.step_s);
      L.px[i][l] = pose.position_mm.x;
      L.py[i][l] = pose.position_mm.y;
      L.hx[i][l] = pose.heading.x;
      L.hy[i][l] = pose.heading.y;
    }
  }
}

// find_collision() in every active lane; ends the lanes that collided, recording the cause and
// robots only for them (an ended lane's frozen poses may still overlap). Returns whether any lane
// is still running.
template <int K> bool collide(const Constants& c, Lanes<K>& L, std::uint32_t step) {
  // An ended lane counts as already decided, so it records nothing more.
  std::int32_t decided[K];
  for (int l = 0; l < K; ++l) {
    decided[l] = L.active[l] == 0;
  }
  // The scalar search stops at the first hit: walls in body order, then pairs in (i, j) order.
  for (int i = 0; i < c.n; ++i) {
    for (int l = 0; l < K; ++l) {
      const float x = L.px[i][l];
      const float y = L.py[i][l];
      const std::int32_t hit = (decided[l] == 0) & (x * x + y * y > c.collide_wall2);
      L.cause[l] = hit ? static_cast<std::int32_t>(AbortCause::wall) : L.cause[l];
      L.robot_a[l] = hit ? i : L.robot_a[l];
      decided[l] |= hit;
    }
  }
  for (int i = 0; i < c.n; ++i) {
    for (int j = i + 1; j < c.n; ++j) {
      for (int l = 0; l < K; ++l) {
        const float dx = L.px[i][l] - L.px[j][l];
        const float dy = L.py[i][l] - L.py[j][l];
        const std::int32_t hit = (decided[l] == 0) & (dx * dx + dy * dy < c.collide_gap2);
        L.cause[l] = hit ? static_cast<std::int32_t>(AbortCause::robot) : L.cause[l];
        L.robot_a[l] = hit ? i : L.robot_a[l];
        L.robot_b[l] = hit ? j : L.robot_b[l];
        decided[l] |= hit;
      }
    }
  }
  std::int32_t any_active = 0;
  for (int l = 0; l < K; ++l) {
    const bool on = L.active[l] != 0;
    L.steps_run[l] = on ? static_cast<std::int32_t>(step + 1) : L.steps_run[l];
    L.active[l] = on & (decided[l] == 0);
    any_active |= L.active[l];
  }
  return any_active != 0;
}

template <int K>
void run_batch(const Model& model, const Genome* genomes, const std::uint64_t* seeds, int count,
               EvaluationResult* out) {
  const Constants c(model);
  auto lanes = std::make_unique<Lanes<K>>();
  Lanes<K>& L = *lanes;
  // Start poses by the scalar code, lane by lane: rejection sampling draws a varying number of
  // random numbers, which lockstep cannot do. Unused lanes copy lane 0 and never run.
  for (int l = 0; l < K; ++l) {
    const int src = l < count ? l : 0;
    Rng rng(seeds[src]);
    Pose poses[kMaxClones];
    place_clones(model, rng, poses);
    for (int i = 0; i < c.n; ++i) {
      L.px[i][l] = poses[i].position_mm.x;
      L.py[i][l] = poses[i].position_mm.y;
      L.hx[i][l] = poses[i].heading.x;
      L.hy[i][l] = poses[i].heading.y;
      L.sum_v[i][l] = L.sum_dv[i][l] = L.sum_p[i][l] = L.sum_prod[i][l] = 0.0f;
    }
    const auto s = rng.state();
    L.s0[l] = s[0];
    L.s1[l] = s[1];
    L.s2[l] = s[2];
    L.s3[l] = s[3];
    for (int g = 0; g < kGenomeLength; ++g) {
      L.w[g][l] = genomes[src][g];
    }
    L.active[l] = l < count;
    L.steps_run[l] = 0;
    L.cause[l] = static_cast<std::int32_t>(AbortCause::none);
    L.robot_a[l] = -1;
    L.robot_b[l] = -1;
  }
  for (std::uint32_t step = 0; step < c.steps; ++step) {
    for (int i = 0; i < c.n; ++i) {
      sense<K>(model, c, L, i);
      draw_noise(L);
      activate(c, L);
      control(c, L, i);
    }
    for (int i = 0; i < c.n; ++i) {
      advance(model, c, L, i);
    }
    if (!collide(c, L, step)) {
      break;
    }
  }
  // FitnessAccumulator::averages() and utility(), and evaluate_genome()'s minimum.
  const float k = 1.0f / static_cast<float>(c.steps);
  for (int l = 0; l < count; ++l) {
    EvaluationResult& r = out[l];
    r = EvaluationResult{};
    r.steps_run = static_cast<std::uint32_t>(L.steps_run[l]);
    r.cause = static_cast<AbortCause>(L.cause[l]);
    r.aborted = r.cause != AbortCause::none;
    r.robot_a = L.robot_a[l];
    r.robot_b = L.robot_b[l];
    r.robots.resize(static_cast<std::size_t>(c.n));
    r.utility = 1.0f;
    for (int i = 0; i < c.n; ++i) {
      RobotOutcome& o = r.robots[static_cast<std::size_t>(i)];
      o.terms = {L.sum_v[i][l] * k, L.sum_dv[i][l] * k, L.sum_p[i][l] * k};
      o.utility = c.per_step_products ? L.sum_prod[i][l] / static_cast<float>(c.steps)
                                      : utility_of(o.terms);
      r.utility = std::min(r.utility, o.utility);
    }
  }
}

} // namespace

void evaluate_batch(const Model& model, const Genome* genomes, const std::uint64_t* seeds,
                    int count, EvaluationResult* out) {
  if (count < 1 || count > kBatchLanes) {
    throw std::invalid_argument("evaluate_batch: count must lie in [1, kBatchLanes]");
  }
  if (count <= 8) {
    run_batch<8>(model, genomes, seeds, count, out);
  } else {
    run_batch<kBatchLanes>(model, genomes, seeds, count, out);
  }
}

std::vector<EvaluationResult> evaluate_batch(const Model& model, std::span<const Genome> genomes,
                                             std::span<const std::uint64_t> seeds) {
  if (genomes.size() != seeds.size()) {
    throw std::invalid_argument("evaluate_batch: genomes and seeds differ in number");
  }
  std::vector<EvaluationResult> results(genomes.size());
  for (std::size_t first = 0; first < genomes.size(); first += kBatchLanes) {
    const int count = static_cast<int>(std::min<std::size_t>(kBatchLanes, genomes.size() - first));
    evaluate_batch(model, genomes.data() + first, seeds.data() + first, count,
                   results.data() + first);
  }
  return results;
}

} // namespace adea::sim
