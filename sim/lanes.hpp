#pragma once
// SIMD lanes for the batched evaluator: GCC vector extensions of K floats, K int32 masks and K
// uint64 random states, with the few operations the vector extensions lack (square root, "any
// lane set", absolute value). Every operation is the IEEE operation of the scalar code, lane by
// lane: element-wise + - * / are the scalar ones, sqrt is correctly rounded in both, and the build
// contracts nothing (-ffp-contract=off), so a lane computes the same bits as the scalar code.
// Comparisons give masks of -1 (true) or 0; `m ? a : b` selects lane by lane.
#include <cstdint>
#include <cstring>

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace adea::sim::lanes {

template <int K> struct Of {
  typedef float f __attribute__((vector_size(4 * K)));
  typedef std::int32_t i __attribute__((vector_size(4 * K)));
  typedef std::uint64_t u __attribute__((vector_size(8 * K)));
};

template <class V, class T> inline V splat(T x) {
  return V{} + x;
}

// The host's widest square root and mask test, applied to each register-sized piece of a batch
// (GCC splits a batch wider than the host's registers into such pieces for everything else).
#if defined(__AVX512F__)
inline constexpr int kNativeLanes = 16;
inline __m512 native_sqrt(__m512 x) {
  // The masked form: the unmasked intrinsic reads an "undefined" register that GCC 12 warns of.
  return _mm512_mask_sqrt_ps(x, 0xffff, x);
}
inline bool native_any(__m512i x) {
  return _mm512_test_epi32_mask(x, x) != 0;
}
using NativeF = __m512;
using NativeI = __m512i;
#elif defined(__AVX__)
inline constexpr int kNativeLanes = 8;
inline __m256 native_sqrt(__m256 x) {
  return _mm256_sqrt_ps(x);
}
inline bool native_any(__m256i x) {
  return _mm256_testz_si256(x, x) == 0;
}
using NativeF = __m256;
using NativeI = __m256i;
#else
inline constexpr int kNativeLanes = 1;
#endif

template <int K> inline typename Of<K>::f sqrt(typename Of<K>::f v) {
  if constexpr (kNativeLanes > 1 && K % kNativeLanes == 0) {
#if defined(__AVX__)
    NativeF parts[K / kNativeLanes];
    std::memcpy(parts, &v, sizeof v);
    for (auto& p : parts) {
      p = native_sqrt(p);
    }
    std::memcpy(&v, parts, sizeof v);
#endif
    return v;
  } else {
    typename Of<K>::f out;
    for (int l = 0; l < K; ++l) {
      out[l] = __builtin_sqrtf(v[l]);
    }
    return out;
  }
}

// Whether any lane of mask `m` is set.
template <int K> inline bool any(typename Of<K>::i m) {
  if constexpr (kNativeLanes > 1 && K % kNativeLanes == 0) {
#if defined(__AVX__)
    NativeI parts[K / kNativeLanes];
    std::memcpy(parts, &m, sizeof m);
    NativeI acc = parts[0];
    for (int p = 1; p < K / kNativeLanes; ++p) {
      acc = reinterpret_cast<NativeI>(reinterpret_cast<typename Of<kNativeLanes>::i>(acc) |
                                      reinterpret_cast<typename Of<kNativeLanes>::i>(parts[p]));
    }
    return native_any(acc);
#endif
  } else {
    std::int32_t acc = 0;
    for (int l = 0; l < K; ++l) {
      acc |= m[l];
    }
    return acc != 0;
  }
}

// std::fabs lane by lane: the sign bit cleared.
template <int K> inline typename Of<K>::f abs(typename Of<K>::f v) {
  using I = typename Of<K>::i;
  return reinterpret_cast<typename Of<K>::f>(reinterpret_cast<I>(v) & 0x7fffffff);
}

} // namespace adea::sim::lanes
