#pragma once
// Seeded random streams. Every stream is derived from (run seed, robot, purpose, counter) so that
// results never depend on threads, time, addresses or iteration order (the README's "Determinism").
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "sim/lane.hpp"

namespace adea::sim {

// What a stream is for. Values are part of the reproducibility contract: never renumber.
enum class StreamPurpose : std::uint64_t {
  evaluation = 1,     // one embedded evaluation: start poses, then sensor noise
  ga_init = 2,        // initial population
  ga_mutation = 3,    // mutation of one generation's children
  ga_evaluation = 4,  // seeds of one generation's evaluations
  world = 5,          // the virtual world's noise and start poses
  ir_loss = 6,        // packet loss on the virtual IR medium
  experiment_run = 7, // seeds of an experiment's runs
};

// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// derive_seed() in two steps, for a caller that derives many streams of one (seed, robot,
// purpose), one per counter (the world: a robot's streams of every tick): the family's part once,
// then one mix per stream.
constexpr std::uint64_t stream_family(std::uint64_t seed, std::uint64_t robot,
                                      StreamPurpose purpose) {
  std::uint64_t h = mix64(seed);
  h = mix64(h ^ robot);
  return mix64(h ^ static_cast<std::uint64_t>(purpose));
}
constexpr std::uint64_t family_seed(std::uint64_t family, std::uint64_t counter) {
  return mix64(family ^ counter);
}

// The seed of the stream (seed, robot, purpose, counter).
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t robot, StreamPurpose purpose,
                                    std::uint64_t counter = 0) {
  return family_seed(stream_family(seed, robot, purpose), counter);
}

// The high 64 bits of the 128-bit product a * b, from 32-bit halves: exact on any target,
// 32-bit ARM (armel) included, which has no 128-bit integer.
constexpr std::uint64_t mul_high64_portable(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t a_lo = a & 0xffffffffu, a_hi = a >> 32;
  const std::uint64_t b_lo = b & 0xffffffffu, b_hi = b >> 32;
  const std::uint64_t lo_lo = a_lo * b_lo;
  const std::uint64_t hi_lo = a_hi * b_lo;
  const std::uint64_t lo_hi = a_lo * b_hi;
  // At most 3 (2^32 - 1) + (2^32 - 1)^2 < 2^64: no carry is lost.
  const std::uint64_t middle = (lo_lo >> 32) + (hi_lo & 0xffffffffu) + lo_hi;
  return a_hi * b_hi + (hi_lo >> 32) + (middle >> 32);
}

// The same, with the 128-bit multiply where the target has one (x86-64, AArch64).
constexpr std::uint64_t mul_high64(std::uint64_t a, std::uint64_t b) {
#if defined(__SIZEOF_INT128__)
  __extension__ typedef unsigned __int128 uint128; // GCC and Clang; -Wpedantic-clean
  return static_cast<std::uint64_t>((static_cast<uint128>(a) * b) >> 64);
#else
  return mul_high64_portable(a, b);
#endif
}

// xoshiro256+ (Blackman and Vigna 2018): fast, and good in its upper bits, which are all we use.
// Over 64-bit words, or over lanes of them (sim/lane.hpp's U), so that the batched evaluator
// carries each genome's stream on exactly where Rng::next_u64() would.
template <class U> struct Xoshiro256Plus {
  U s[4];

  constexpr U next_u64() {
    const U result = s[0] + s[3];
    const U t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = (s[3] << 45) | (s[3] >> 19);
    return result;
  }
};

// A draw's 24 bits `bits` (below 2^24) as a uniform value in [0, 1), exactly representable.
template <class L> constexpr typename L::F unit_of_24_bits(typename L::U bits) {
  return L::to_float(bits) * (1.0f / 16777216.0f);
}

// Two independent uniforms in [0, 1) from one draw `x`: bits 40..63 and 16..39 (xoshiro256+'s
// weak bits are its lowest few, which neither uses).
template <class L>
constexpr void uniform01_pair(typename L::U x, typename L::F& a, typename L::F& b) {
  a = unit_of_24_bits<L>(x >> 40);
  b = unit_of_24_bits<L>((x >> 16) & 0xffffffu);
}

class Rng {
public:
  explicit constexpr Rng(std::uint64_t seed) {
    for (auto& word : gen_.s) {
      seed = mix64(seed);
      word = seed;
    }
  }

  constexpr std::uint64_t next_u64() { return gen_.next_u64(); }

  // Uniform in [0, 1), 24 bits: exactly representable in a float.
  constexpr float uniform01() { return unit_of_24_bits<ScalarLane>(next_u64() >> 40); }
  // Uniform in [lo, hi).
  constexpr float uniform(float lo, float hi) { return lo + (hi - lo) * uniform01(); }
  // Two independent uniforms in [0, 1) from one draw (sim::uniform01_pair).
  constexpr void uniform01_pair(float& a, float& b) {
    sim::uniform01_pair<ScalarLane>(next_u64(), a, b);
  }
  // Uniform in [0, 1), 53 bits.
  constexpr double uniform01_double() {
    return static_cast<double>(next_u64() >> 11) * (1.0 / 9007199254740992.0);
  }
  // Standard Gaussian N(0, 1): Box-Muller (Box and Muller 1958) from two 53-bit uniforms. The
  // partner value sin(2 pi u2) is discarded so that the generator keeps no hidden cache: every
  // draw costs exactly two next_u64() calls and a stream's position is its only state.
  double normal_double() {
    const double u1 = 1.0 - uniform01_double(); // (0, 1]: log() stays finite
    const double u2 = uniform01_double();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  float normal() { return static_cast<float>(normal_double()); }
  // Two independent standard Gaussians: Marsaglia's polar method (Marsaglia and Bray 1964), a
  // point drawn uniformly in the unit disc by rejection (about 21 % of the draws of the square
  // fall outside), then scaled: one log and no trigonometry for two values. The world's noise
  // draws its readings and wheel factors two by two with it.
  void normal_pair(float& a, float& b) {
    double u = 0.0, v = 0.0;
    const double s = point_in_disc(u, v);
    const double scale = std::sqrt(-2.0 * std::log(s) / s);
    a = static_cast<float>(u * scale);
    b = static_cast<float>(v * scale);
  }
  // Moves the stream on exactly as normal_pair() does, without the log.
  void skip_normal_pair() {
    double u = 0.0, v = 0.0;
    point_in_disc(u, v);
  }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; the bias is below 2^-32 for n <
  // 2^32).
  constexpr std::uint64_t below(std::uint64_t n) { return mul_high64(next_u64(), n); }

  // The generator, so that the batched evaluator can carry the stream on in SIMD lanes.
  constexpr const Xoshiro256Plus<std::uint64_t>& generator() const { return gen_; }

private:
  // A point (u, v) uniform in the unit disc without its centre, and its u^2 + v^2 in (0, 1).
  double point_in_disc(double& u, double& v) {
    for (;;) {
      u = 2.0 * uniform01_double() - 1.0;
      v = 2.0 * uniform01_double() - 1.0;
      const double s = u * u + v * v;
      if (s < 1.0 && s > 0.0) {
        return s;
      }
    }
  }

  Xoshiro256Plus<std::uint64_t> gen_{};
};

} // namespace adea::sim
