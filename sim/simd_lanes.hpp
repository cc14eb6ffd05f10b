#pragma once
// SimdLanes<K>, the lane type (sim/lane.hpp) of the batched evaluator: GCC vector extensions of
// K floats, K int32 masks and K uint64 random states, with the few operations the vector
// extensions lack (square root, "any lane set", absolute value). Every operation is the IEEE
// operation of the scalar code, lane by lane: element-wise + - * / are the scalar ones, sqrt is
// correctly rounded in both, and the build contracts nothing (-ffp-contract=off), so a lane
// computes the same bits as the scalar code. Comparisons give masks of -1 (true) or 0; `m ? a :
// b` selects lane by lane.
//
// Only sim/batch_evaluation.cpp and sim/world_sensing.cpp include this, and everything here has
// internal linkage: the bodies depend on the instruction set the file is built for.
#include <cstdint>
#include <cstring>

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace adea::sim {
namespace {

// The widest registers of the host (floats per register), and so the natural batch width.
#if defined(__AVX512F__)
inline constexpr int kNativeLanes = 16;
#elif defined(__AVX__)
inline constexpr int kNativeLanes = 8;
#else
inline constexpr int kNativeLanes = 1;
#endif

// Applies `op` to each W-float piece of `v` (W = 16 or 8, the register the intrinsic takes).
template <class Piece, class V, class Op> inline V by_pieces(V v, Op op) {
  Piece parts[sizeof(V) / sizeof(Piece)];
  std::memcpy(parts, &v, sizeof v);
  for (auto& p : parts) {
    p = op(p);
  }
  std::memcpy(&v, parts, sizeof v);
  return v;
}

template <int K> struct VectorsOf {
  typedef float F __attribute__((vector_size(4 * K)));
  typedef std::int32_t I __attribute__((vector_size(4 * K)));
  typedef std::uint64_t U __attribute__((vector_size(8 * K)));
};

template <int K> struct SimdLanes {
  using F = typename VectorsOf<K>::F;
  using I = typename VectorsOf<K>::I;
  using U = typename VectorsOf<K>::U;
  using M = I;

  // `x - 0` rather than `0 + x`: +0 + -0 is +0, which would lose a -0's sign.
  static F splat(float x) { return x - F{}; }
  static M mask(bool b) { return (b ? -1 : 0) - M{}; }
  static I splat_int(std::int32_t i) { return i - I{}; }
  static constexpr bool kListsNearBodies = false;

  static F sqrt(F v) {
#if defined(__AVX512F__)
    if constexpr (K % 16 == 0) {
      // The masked form: the unmasked intrinsic reads an "undefined" register GCC 12 warns of.
      return by_pieces<__m512>(v, [](__m512 x) { return _mm512_mask_sqrt_ps(x, 0xffff, x); });
    }
#endif
#if defined(__AVX__)
    if constexpr (K % 8 == 0) {
      return by_pieces<__m256>(v, [](__m256 x) { return _mm256_sqrt_ps(x); });
    }
#endif
    for (int l = 0; l < K; ++l) {
      v[l] = __builtin_sqrtf(v[l]);
    }
    return v;
  }

  // std::fabs lane by lane: the sign bit cleared.
  static F abs(F v) {
    return reinterpret_cast<F>(reinterpret_cast<I>(v) & 0x7fffffff);
  }

  static bool any(M m) {
#if defined(__AVX512F__)
    if constexpr (K % 16 == 0) {
      __m512i parts[K / 16];
      std::memcpy(parts, &m, sizeof m);
      __mmask16 acc = 0;
      for (const auto& p : parts) {
        acc |= _mm512_test_epi32_mask(p, p);
      }
      return acc != 0;
    }
#endif
#if defined(__AVX__)
    if constexpr (K % 8 == 0) {
      __m256i parts[K / 8];
      std::memcpy(parts, &m, sizeof m);
      bool acc = false;
      for (const auto& p : parts) {
        acc |= _mm256_testz_si256(p, p) == 0;
      }
      return acc;
    }
#endif
    std::int32_t acc = 0;
    for (int l = 0; l < K; ++l) {
      acc |= m[l];
    }
    return acc != 0;
  }
  // Never: K lanes seldom all end a case at once, and the test and its branch would cost each
  // early return of the model more than the returns save (the selects after it are cheap).
  static bool settled(M) {
    return false;
  }

  // Both conversions are exact for values below 2^24, so going through int32 (which has a vector
  // instruction) gives the float the scalar conversion from uint64 gives.
  static F to_float(U u) {
    return __builtin_convertvector(__builtin_convertvector(u, I), F);
  }

  // With AVX-512 a comparison gives a mask register, and the select is one masked add; with
  // AVX a comparison gives -1 per lane, and subtracting it is one instruction where the select
  // is an add and a blend.
  static I add_one_where(I i, M m) {
#if defined(__AVX512F__)
    return m ? i + 1 : i;
#else
    return i - m;
#endif
  }

  // From one or two registers of the column (a permute) where it fits, else lane by lane.
  static F pick(const float* column, int size, I i) {
    static_assert(2 * K <= 32, "L::pick reads up to 32 floats of a column");
    // Clang (the fuzz build) has no __builtin_shuffle with a variable index (its shufflevector
    // takes constants only), so it goes lane by lane, which picks the same floats.
#if !defined(__clang__)
    F low;
    std::memcpy(&low, column, sizeof low);
    if (size <= K) {
      return __builtin_shuffle(low, i);
    }
    if (size <= 2 * K) {
      F high;
      std::memcpy(&high, column + K, sizeof high);
#if defined(__AVX2__) && !defined(__AVX512VL__)
      if constexpr (K == 8) {
        // Both permutes, and the high one where bit 3 of the index (shifted to the sign bit,
        // which the blend reads) is set: GCC's two-register shuffle forms that mask from an and
        // and a compare of a constant it builds in each call.
        const __m256i index = reinterpret_cast<__m256i>(i);
        const __m256 from_low = _mm256_permutevar8x32_ps(reinterpret_cast<__m256>(low), index);
        const __m256 from_high = _mm256_permutevar8x32_ps(reinterpret_cast<__m256>(high), index);
        return reinterpret_cast<F>(_mm256_blendv_ps(
            from_low, from_high, _mm256_castsi256_ps(_mm256_slli_epi32(index, 28))));
      }
#endif
      return __builtin_shuffle(low, high, i);
    }
#else
    (void)size;
#endif
    F v;
    for (int l = 0; l < K; ++l) {
      v[l] = column[i[l]];
    }
    return v;
  }

  template <class Fn> static F each(F v, Fn fn) {
    for (int l = 0; l < K; ++l) {
      v[l] = fn(v[l]);
    }
    return v;
  }
};

} // namespace
} // namespace adea::sim
