#include "sim/batch_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "sim/lanes.hpp"
#include "sim/sensor_geometry.hpp"

// How this stays bit-identical to evaluate_genome(): every lane expression below is the scalar
// code of sensor_geometry.cpp, evaluation.cpp, controller.hpp, fitness.hpp and kinematics.cpp
// with the same float operations in the same order (sim/lanes.hpp: element-wise IEEE operations,
// nothing contracted). Where the scalar code branches or culls (skips work whose answer it
// knows), the lanes compute every candidate and select the one the scalar branch would have
// taken, so a lane's value is the same bits whatever the other candidates hold (NaN and inf
// included). Work is skipped only for the whole batch, when no lane needs it (no lane has a wall
// or a body in a sensor's reach, no lane sees anything to look up in the table): the selects
// would then have kept the default in every lane. The one scalar path not copied is
// advance_pose()'s std::cos/std::sin for turn angles >= 0.25 rad: lanes that take it are redone by
// advance_pose() itself.
//
// A lane whose evaluation ends (a collision, or the full length) hands in its result and takes
// the next genome of the queue, so a batch is not held up by its longest lane. Which lane
// evaluates which genome changes nothing in the result, which depends only on the genome, the
// seed and the model.

namespace adea::sim {

namespace {

constexpr int kInputs = epuck::kControllerInputs;
constexpr float kInf = kNothingSeen;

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
        per_step_products(m.fitness == FitnessReading::average_of_products),
        table_slope(m.sensor_table.raw_slopes()) {
    for (const auto& p : m.sensor_table.points()) {
      table_d.push_back(p.distance_mm);
      table_raw.push_back(p.raw);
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

template <int K> struct Kernel {
  using F = typename lanes::Of<K>::f;
  using I = typename lanes::Of<K>::i;
  using U = typename lanes::Of<K>::u;

  static F f(float x) { return lanes::splat<F>(x); }
  static I mask(bool b) { return lanes::splat<I>(b ? -1 : 0); }
  static F sqrt(F v) { return lanes::sqrt<K>(v); }
  static bool any(I m) { return lanes::any<K>(m); }
  static F abs(F v) { return lanes::abs<K>(v); }

  // A sensor's field of view, placed on the body, in every lane.
  struct View {
    F ox, oy, ax, ay, lx, ly, rx, ry;
  };

  // wall_distance() with its branches as selects, innermost branch first.
  static F wall_distance(const Constants& c, const View& v) {
    const F r2 = v.ox * v.ox + v.oy * v.oy;
    const F r = sqrt(r2);
    const F inv = f(1.0f) / r;
    const F outx = inv * v.ox;
    const F outy = inv * v.oy;
    // clamp_into_view(fov, outward, 1.0f, inside): 1.0f * cos_half is cos_half exactly.
    const I inside = outx * v.ax + outy * v.ay >= f(c.cos_half);
    const I to_left = v.ax * outy - v.ay * outx >= f(0.0f);
    const I off_centre = r > f(0.0f);
    const F dx = off_centre ? (to_left ? v.lx : v.rx) : v.ax;
    const F dy = off_centre ? (to_left ? v.ly : v.ry) : v.ay;
    const F b = v.ox * dx + v.oy * dy;
    const F t = -b + sqrt(b * b - (r2 - f(c.arena_radius2)));
    F out = t <= f(c.range) ? t : f(kInf);
    const F d = f(c.arena_radius) - r;
    out = off_centre & inside ? (d <= f(c.range) ? d : f(kInf)) : out;
    out = r >= f(c.arena_radius) ? f(0.0f) : out;
    out = mask(c.inner > 0.0f) & (r2 < f(c.inner2)) ? f(kInf) : out;
    return out;
  }

  // body_distance() with its branches as selects, innermost branch first.
  static F body_distance(const Constants& c, const View& v, F cx, F cy) {
    const F tox = cx - v.ox;
    const F toy = cy - v.oy;
    const F d2 = tox * tox + toy * toy;
    const F d = sqrt(d2);
    const I inside = tox * v.ax + toy * v.ay >= d * f(c.cos_half);
    const I to_left = v.ax * toy - v.ay * tox >= f(0.0f);
    const F ex = to_left ? v.lx : v.rx;
    const F ey = to_left ? v.ly : v.ry;
    const F gap = d - f(c.body_radius);
    const F along = tox * ex + toy * ey;
    const F off2 = d2 - along * along;
    const F t = along - sqrt(f(c.body_radius2) - off2);
    F out = t <= f(c.range) ? t : f(kInf);
    out = off2 > f(c.body_radius2) ? f(kInf) : out;
    out = along <= f(0.0f) ? f(kInf) : out;
    out = inside ? (gap <= f(c.range) ? gap : f(kInf)) : out;
    out = d <= f(c.body_radius) ? f(0.0f) : out;
    out = d2 > f(c.body_range_reach2) ? f(kInf) : out;
    return out;
  }

  // Everything a batch carries, by robot where it is per robot.
  struct State {
    F px[kMaxClones], py[kMaxClones], hx[kMaxClones], hy[kMaxClones];
    F w[kGenomeLength];
    U s0, s1, s2, s3;
    F sum_v[kMaxClones], sum_dv[kMaxClones], sum_p[kMaxClones], sum_prod[kMaxClones];
    F left[kMaxClones], right[kMaxClones];
    I active, steps_run, cause, robot_a, robot_b;
    int task[K];
  };

  // sense_distances() for body `i` in every lane. Ended lanes see nothing.
  static void sense(const Model& model, const Constants& c, const State& S, int i, F dist[]) {
    const F x = S.px[i];
    const F y = S.py[i];
    const I near_wall = S.active & (mask(c.wall_free <= 0.0f) | (x * x + y * y >= f(c.wall_free2)));
    I near[kMaxClones];
    I any_near = near_wall;
    for (int j = 0; j < c.n; ++j) {
      const F dx = S.px[j] - x;
      const F dy = S.py[j] - y;
      near[j] = j == i ? mask(false) : S.active & (dx * dx + dy * dy <= f(c.body_reach2));
      any_near |= near[j];
    }
    for (int k = 0; k < kInputs; ++k) {
      dist[k] = f(kInf);
    }
    if (!any(any_near)) {
      return; // the common case: nothing within any sensor's reach, in any lane
    }
    const I inner_nonpositive = mask(c.inner <= 0.0f);
    const F hx = S.hx[i];
    const F hy = S.hy[i];
    for (int k = 0; k < kInputs; ++k) {
      const SensorGeometry& s = model.sensors[k];
      View v;
      v.ox = x + (hx * s.position_mm.x - hy * s.position_mm.y);
      v.oy = y + (hy * s.position_mm.x + hx * s.position_mm.y);
      const I wall_in_reach =
          near_wall & (inner_nonpositive | (v.ox * v.ox + v.oy * v.oy >= f(c.inner2)));
      I body_in = mask(false);
      for (int j = 0; j < c.n; ++j) {
        const F dx = S.px[j] - v.ox;
        const F dy = S.py[j] - v.oy;
        body_in |= near[j] & (dx * dx + dy * dy <= f(c.body_range_reach2));
      }
      if (!any(wall_in_reach | body_in)) {
        continue;
      }
      v.ax = hx * s.axis.x - hy * s.axis.y;
      v.ay = hy * s.axis.x + hx * s.axis.y;
      v.lx = hx * s.left_edge.x - hy * s.left_edge.y;
      v.ly = hy * s.left_edge.x + hx * s.left_edge.y;
      v.rx = hx * s.right_edge.x - hy * s.right_edge.y;
      v.ry = hy * s.right_edge.x + hx * s.right_edge.y;
      F best = f(kInf);
      if (any(wall_in_reach)) {
        best = wall_in_reach ? wall_distance(c, v) : best;
      }
      // The scalar loop visits the near bodies in index order, keeping the first smallest.
      for (int j = 0; j < c.n; ++j) {
        const I counted = near[j] & body_in;
        if (any(counted)) {
          const F d = body_distance(c, v, S.px[j], S.py[j]);
          best = counted & (d < best) ? d : best;
        }
      }
      dist[k] = best;
    }
  }

  // One Rng::next_u64() (xoshiro256+) in every lane.
  static U next_u64(State& S) {
    const U x = S.s0 + S.s3;
    const U t = S.s1 << 17;
    S.s2 ^= S.s0;
    S.s3 ^= S.s1;
    S.s1 ^= S.s2;
    S.s0 ^= S.s3;
    S.s2 ^= t;
    S.s3 = (S.s3 << 45) | (S.s3 >> 19);
    return x;
  }

  // Rng::uniform01_pair(): both values are below 2^24, so going through int32 gives the same
  // float as the scalar conversion from uint64.
  static void uniform01_pair(State& S, F& a, F& b) {
    const U x = next_u64(S);
    a = __builtin_convertvector(__builtin_convertvector(x >> 40, I), F) * f(1.0f / 16777216.0f);
    b = __builtin_convertvector(__builtin_convertvector((x >> 16) & 0xffffffu, I), F) *
        f(1.0f / 16777216.0f);
  }

  // SensorTable::raw_at(): its segment is the last p with table_d[p] <= d (distances strictly
  // increase), found as a scan of selects.
  static F raw_at(const Constants& c, F d) {
    const std::size_t points = c.table_d.size();
    F seg_d = f(c.table_d[0]);
    F seg_raw = f(c.table_raw[0]);
    F seg_slope = f(c.table_slope[0]);
    for (std::size_t p = 1; p + 1 < points; ++p) {
      const I past = f(c.table_d[p]) <= d;
      seg_d = past ? f(c.table_d[p]) : seg_d;
      seg_raw = past ? f(c.table_raw[p]) : seg_raw;
      seg_slope = past ? f(c.table_slope[p]) : seg_slope;
    }
    F raw = seg_raw + seg_slope * (d - seg_d);
    raw = d <= f(c.table_d[0]) ? f(c.table_raw[0]) : raw;
    return d < f(c.range) ? raw : f(0.0f);
  }

  // sensor_activation() of each distance, in place.
  static void activate(const Constants& c, State& S, F dist[]) {
    F u[kInputs];
    for (int k = 0; k < kInputs; k += 2) {
      uniform01_pair(S, u[k], u[k + 1]);
    }
    for (int k = 0; k < kInputs; ++k) {
      const I seen = dist[k] < f(c.range);
      F raw = any(seen) ? raw_at(c, dist[k]) : f(0.0f);
      raw += f(c.noise_raw) * (f(2.0f) * u[k] - f(1.0f));
      // std::clamp(raw, 0, full_scale): lo if v < lo, else hi if hi < v, else v.
      raw = raw < f(0.0f) ? f(0.0f) : (f(c.full_scale_raw) < raw ? f(c.full_scale_raw) : raw);
      dist[k] = raw * f(c.per_raw);
    }
  }

  // run_controller() and FitnessAccumulator::add_step() of body `i`; ended lanes keep their sums.
  static void control(const Constants& c, State& S, int i, const F a[]) {
    F most = f(0.0f);
    for (int k = 0; k < kInputs; ++k) {
      most = most < a[k] ? a[k] : most; // std::max(most, a)
    }
    const F h1 = S.w[0] * a[0] + S.w[1] * a[1] + S.w[2] * a[2];
    const F h2 = S.w[3] * a[3] + S.w[4] * a[4] + S.w[5] * a[5];
    const F left = clamp_unit(S.w[6] * h1 + S.w[7] * h2 + f(c.bias));
    const F right = clamp_unit(S.w[8] * h1 + S.w[9] * h2 + f(c.bias));
    S.left[i] = left;
    S.right[i] = right;
    const F v = f(0.5f) * (abs(left) + abs(right));
    const F dv = f(0.5f) * abs(left - right);
    const I on = S.active;
    S.sum_v[i] = on ? S.sum_v[i] + v : S.sum_v[i];
    S.sum_dv[i] = on ? S.sum_dv[i] + dv : S.sum_dv[i];
    S.sum_p[i] = on ? S.sum_p[i] + most : S.sum_p[i];
    if (c.per_step_products) {
      // utility_of(step)
      const F prod = v * (f(1.0f) - sqrt(dv)) * (f(1.0f) - most);
      S.sum_prod[i] = on ? S.sum_prod[i] + prod : S.sum_prod[i];
    }
  }

  // advance_pose() of body `i` in every active lane.
  static void advance(const Model& model, const Constants& c, State& S, int i) {
    const F left_mm_s = S.left[i] * f(c.max_speed);
    const F right_mm_s = S.right[i] * f(c.max_speed);
    const F forward = f(0.5f) * (left_mm_s + right_mm_s) * f(c.step_s);
    const F phi = (right_mm_s - left_mm_s) / f(c.axle) * f(c.step_s);
    const ArcTerms<F> t = arc_series(phi);
    const F hx = S.hx[i];
    const F hy = S.hy[i];
    const F locx = forward * t.sinc;
    const F locy = forward * t.versinc;
    const F nx = S.px[i] + (hx * locx - hy * locy);
    const F ny = S.py[i] + (hy * locx + hx * locy);
    const F gx = hx * t.cos_phi - hy * t.sin_phi;
    const F gy = hy * t.cos_phi + hx * t.sin_phi;
    const F k = f(1.5f) - f(0.5f) * (gx * gx + gy * gy);
    const I on = S.active;
    const I big = on & ~(abs(phi) < f(kArcSeriesLimit));
    const F old_px = S.px[i];
    const F old_py = S.py[i];
    S.px[i] = on ? nx : S.px[i];
    S.py[i] = on ? ny : S.py[i];
    S.hx[i] = on ? k * gx : hx;
    S.hy[i] = on ? k * gy : hy;
    if (!any(big)) {
      return;
    }
    // Turns the series does not cover (never with the e-puck's figures): the scalar code itself.
    for (int l = 0; l < K; ++l) {
      if (big[l] != 0) {
        Pose pose{{old_px[l], old_py[l]}, {hx[l], hy[l]}};
        advance_pose(pose, S.left[i][l] * model.max_wheel_speed_mm_s,
                     S.right[i][l] * model.max_wheel_speed_mm_s, model.axle_mm, model.step_s);
        S.px[i][l] = pose.position_mm.x;
        S.py[i][l] = pose.position_mm.y;
        S.hx[i][l] = pose.heading.x;
        S.hy[i][l] = pose.heading.y;
      }
    }
  }

  // find_collision() in every active lane, which then ends if it collided or has run the full
  // length; the cause and robots are recorded only for lanes that collided now.
  static void collide(const Constants& c, State& S) {
    // An ended lane counts as already decided, so it records nothing more.
    I decided = ~S.active;
    // The scalar search stops at the first hit: walls in body order, then pairs in (i, j) order.
    for (int i = 0; i < c.n; ++i) {
      const I hit = ~decided & (S.px[i] * S.px[i] + S.py[i] * S.py[i] > f(c.collide_wall2));
      S.cause = hit ? lanes::splat<I>(static_cast<std::int32_t>(AbortCause::wall)) : S.cause;
      S.robot_a = hit ? lanes::splat<I>(i) : S.robot_a;
      decided |= hit;
    }
    for (int i = 0; i < c.n; ++i) {
      for (int j = i + 1; j < c.n; ++j) {
        const F dx = S.px[i] - S.px[j];
        const F dy = S.py[i] - S.py[j];
        const I hit = ~decided & (dx * dx + dy * dy < f(c.collide_gap2));
        S.cause = hit ? lanes::splat<I>(static_cast<std::int32_t>(AbortCause::robot)) : S.cause;
        S.robot_a = hit ? lanes::splat<I>(i) : S.robot_a;
        S.robot_b = hit ? lanes::splat<I>(j) : S.robot_b;
        decided |= hit;
      }
    }
    S.steps_run = S.active ? S.steps_run + 1 : S.steps_run;
    const I full_length = S.steps_run >= lanes::splat<I>(static_cast<std::int32_t>(c.steps));
    S.active &= ~decided & ~full_length;
  }
};

// A genome's start: its clones placed by the scalar code (rejection sampling draws a varying
// number of random numbers, which lockstep cannot do), and the random stream after placing them.
struct Start {
  Pose poses[kMaxClones];
  std::array<std::uint64_t, 4> rng;
};

template <int K> class Batch {
  using Kn = Kernel<K>;
  using I = typename Kn::I;

public:
  Batch(const Model& model, const Genome* genomes, std::span<const Start> starts,
        EvaluationResult* out, const StepsProgress& progress)
      : model_(model), c_(model), genomes_(genomes), starts_(starts), out_(out),
        progress_(progress), state_(std::make_unique<typename Kn::State>()) {}

  void run() {
    auto& S = *state_;
    S.active = Kn::mask(false);
    for (int l = 0; l < K; ++l) {
      S.task[l] = -1;
      if (next_ < starts_.size()) {
        load(l);
      }
    }
    typename Kn::F dist[kInputs];
    for (std::uint32_t iteration = 1; Kn::any(S.active); ++iteration) {
      if (progress_ && iteration % kProgressEvery == 0) {
        report_progress();
      }
      for (int i = 0; i < c_.n; ++i) {
        Kn::sense(model_, c_, S, i, dist);
        Kn::activate(c_, S, dist);
        Kn::control(c_, S, i, dist);
      }
      const I was_active = S.active;
      for (int i = 0; i < c_.n; ++i) {
        Kn::advance(model_, c_, S, i);
      }
      Kn::collide(c_, S);
      const I ended = was_active & ~S.active;
      if (Kn::any(ended)) {
        for (int l = 0; l < K; ++l) {
          if (ended[l] != 0) {
            finish(l);
            if (next_ < starts_.size()) {
              load(l);
            }
          }
        }
      }
    }
  }

private:
  // Batch steps between two StepsProgress reports: often enough that a waiting event loop is
  // never held back for long (each step is about a microsecond), rarely enough to cost nothing.
  static constexpr std::uint32_t kProgressEvery = 32;

  void report_progress() const {
    const auto& S = *state_;
    std::uint64_t steps = ended_steps_;
    for (int l = 0; l < K; ++l) {
      steps += S.active[l] != 0 ? static_cast<std::uint64_t>(S.steps_run[l]) : 0;
    }
    progress_(steps);
  }

  // Puts the next genome of the queue into lane `l`.
  void load(int l) {
    auto& S = *state_;
    const Start& start = starts_[next_];
    for (int i = 0; i < c_.n; ++i) {
      S.px[i][l] = start.poses[i].position_mm.x;
      S.py[i][l] = start.poses[i].position_mm.y;
      S.hx[i][l] = start.poses[i].heading.x;
      S.hy[i][l] = start.poses[i].heading.y;
      S.sum_v[i][l] = S.sum_dv[i][l] = S.sum_p[i][l] = S.sum_prod[i][l] = 0.0f;
    }
    S.s0[l] = start.rng[0];
    S.s1[l] = start.rng[1];
    S.s2[l] = start.rng[2];
    S.s3[l] = start.rng[3];
    for (int g = 0; g < kGenomeLength; ++g) {
      S.w[g][l] = genomes_[next_][g];
    }
    S.active[l] = -1;
    S.steps_run[l] = 0;
    S.cause[l] = static_cast<std::int32_t>(AbortCause::none);
    S.robot_a[l] = -1;
    S.robot_b[l] = -1;
    S.task[l] = static_cast<int>(next_++);
  }

  // Lane `l`'s result, its outcomes by evaluate_genome()'s own code from the lane's sums.
  void finish(int l) {
    const auto& S = *state_;
    EvaluationResult& r = out_[S.task[l]];
    r = EvaluationResult{};
    r.steps_run = static_cast<std::uint32_t>(S.steps_run[l]);
    ended_steps_ += r.steps_run;
    r.cause = static_cast<AbortCause>(S.cause[l]);
    r.aborted = r.cause != AbortCause::none;
    r.robot_a = S.robot_a[l];
    r.robot_b = S.robot_b[l];
    FitnessAccumulator fitness[kMaxClones];
    for (int i = 0; i < c_.n; ++i) {
      fitness[i] = FitnessAccumulator(
          model_.fitness, {S.sum_v[i][l], S.sum_dv[i][l], S.sum_p[i][l]}, S.sum_prod[i][l]);
    }
    set_outcomes(model_, fitness, r);
  }

  const Model& model_;
  const Constants c_;
  const Genome* genomes_;
  std::span<const Start> starts_;
  EvaluationResult* out_;
  const StepsProgress& progress_;
  std::unique_ptr<typename Kn::State> state_;
  std::size_t next_ = 0;
  std::uint64_t ended_steps_ = 0;
};

void run(const Model& model, const Genome* genomes, const std::uint64_t* seeds, std::size_t count,
         EvaluationResult* out, const StepsProgress& progress) {
  // Without AVX the vector types are split into 128-bit pieces or single floats, and the lanes
  // ran 3 times slower than the scalar evaluator (a -DADEA_NATIVE=OFF x86-64 build, bench_sim).
  // One genome needs no lanes, and an evaluation of no steps (make_model() forbids it) no loop.
  // The scalar evaluator gives the same results.
  const bool scalar = lanes::kNativeLanes == 1 || count == 1 || model.evaluation_steps == 0;
  if (scalar) {
    std::uint64_t steps = 0;
    for (std::size_t t = 0; t < count; ++t) {
      out[t] = evaluate_genome(model, genomes[t], seeds[t]);
      steps += out[t].steps_run;
      if (progress) {
        progress(steps);
      }
    }
    return;
  }
  // Every start first, so that place_clones' error comes before any lane runs.
  std::vector<Start> starts(count);
  for (std::size_t t = 0; t < count; ++t) {
    Rng rng(seeds[t]);
    place_clones(model, rng, starts[t].poses);
    starts[t].rng = rng.state();
  }
  // The batch is as wide as the host's registers (8 lanes with AVX, 16 with AVX-512), and 8
  // wide when there are no more genomes than that.
  if (count <= 8 || lanes::kNativeLanes < kBatchLanes) {
    Batch<8>(model, genomes, starts, out, progress).run();
  } else {
    Batch<kBatchLanes>(model, genomes, starts, out, progress).run();
  }
}

} // namespace

void evaluate_batch(const Model& model, const Genome* genomes, const std::uint64_t* seeds,
                    int count, EvaluationResult* out) {
  if (count < 1 || count > kBatchLanes) {
    throw std::invalid_argument("evaluate_batch: count must lie in [1, kBatchLanes]");
  }
  run(model, genomes, seeds, static_cast<std::size_t>(count), out, {});
}

std::vector<EvaluationResult> evaluate_batch(const Model& model, std::span<const Genome> genomes,
                                             std::span<const std::uint64_t> seeds,
                                             const StepsProgress& progress) {
  if (genomes.size() != seeds.size()) {
    throw std::invalid_argument("evaluate_batch: genomes and seeds differ in number");
  }
  std::vector<EvaluationResult> results(genomes.size());
  run(model, genomes.data(), seeds.data(), genomes.size(), results.data(), progress);
  return results;
}

} // namespace adea::sim
