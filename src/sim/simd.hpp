// Eight-lane float vectors (GCC vector extensions) for the neighbour loops.
//
// The compiler cannot vectorise a float sum over neighbours on its own: that
// reorders the additions, which is only allowed under -fassociative-math, and
// that flag breaks the exact antisymmetry of pair terms (CMakeLists.txt).
// Here every pair term is computed by the same vector code, whichever
// particle's loop it is in, so a pair's two terms stay exact negatives; each
// particle sums its lanes in a fixed order, so results do not depend on the
// thread count. With -march=native this is AVX2 or AVX-512; without, GCC lowers
// the vectors to SSE or scalar code.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__AVX__)
#include <immintrin.h>
#endif
#if defined(__wasm_simd128__)
#include <wasm_simd128.h>
#endif

namespace ooze::detail::simd {

constexpr int kLanes = 8;
using vfloat = float __attribute__((vector_size(32)));
using vint = int32_t __attribute__((vector_size(32)));

inline vfloat load(const float* p) {
  vfloat v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void store(float* p, vfloat v) {
  std::memcpy(p, &v, sizeof v);
}

inline vfloat splat(float f) {
  return vfloat{f, f, f, f, f, f, f, f};
}

inline vint splat_int(int32_t k) {
  return vint{k, k, k, k, k, k, k, k};
}

// {first, first + 1, ..., first + 7}: a broadcast and one add (built lane by
// lane, the compiler inserts each element, which cost a third of a pass).
inline vint lane_index(int32_t first) {
  constexpr vint kIota = {0, 1, 2, 3, 4, 5, 6, 7};
  return splat_int(first) + kIota;
}

inline vfloat sqrt(vfloat v) {
#if defined(__AVX__)
  __m256 m;
  std::memcpy(&m, &v, sizeof m);
  m = _mm256_sqrt_ps(m);
  std::memcpy(&v, &m, sizeof v);
  return v;
#elif defined(__wasm_simd128__)
  v128_t half[2];
  std::memcpy(half, &v, sizeof v);
  half[0] = wasm_f32x4_sqrt(half[0]);
  half[1] = wasm_f32x4_sqrt(half[1]);
  std::memcpy(&v, half, sizeof v);
  return v;
#else
  for (int k = 0; k < kLanes; ++k)
    v[k] = std::sqrt(v[k]);
  return v;
#endif
}

// mask lanes (all bits set) take a, the others b.
inline vfloat select(vint mask, vfloat a, vfloat b) {
  return mask ? a : b;
}

inline vfloat max(vfloat a, vfloat b) {
  return a > b ? a : b;
}

inline vfloat min(vfloat a, vfloat b) {
  return a < b ? a : b;
}

// The lanes' sum, always in the same order:
// ((v0 + v4) + (v2 + v6)) + ((v1 + v5) + (v3 + v7)), as three shuffles and adds
// (lane by lane it was seven extracts and a chain of scalar adds).
// GCC and clang spell a constant lane shuffle differently.
#if defined(__clang__)
#define OOZE_SHUFFLE(v, ...) __builtin_shufflevector(v, v, __VA_ARGS__)
#else
#define OOZE_SHUFFLE(v, ...) __builtin_shuffle(v, vint{__VA_ARGS__})
#endif
inline float sum(vfloat v) {
  const vfloat a = v + OOZE_SHUFFLE(v, 4, 5, 6, 7, 0, 1, 2, 3);
  const vfloat b = a + OOZE_SHUFFLE(a, 2, 3, 0, 1, 6, 7, 4, 5);
  const vfloat c = b + OOZE_SHUFFLE(b, 1, 0, 3, 2, 5, 4, 7, 6);
  return c[0];
}
#undef OOZE_SHUFFLE

inline bool any(vint mask) {
#if defined(__AVX__)
  __m256i m;
  std::memcpy(&m, &mask, sizeof m);
  return !_mm256_testz_si256(m, m);  // one instruction, not a loop over the lanes
#elif defined(__wasm_simd128__)
  v128_t half[2];
  std::memcpy(half, &mask, sizeof mask);
  return wasm_v128_any_true(wasm_v128_or(half[0], half[1]));
#else
  for (int k = 0; k < kLanes; ++k)
    if (mask[k]) return true;
  return false;
#endif
}

// The same 32 bits in each lane, as the other lane type: gathers, scatters and
// compress-stores move bits, so one of each serves floats and integers.
inline vint bits_of(vfloat v) {
  vint b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
inline vfloat floats_of(vint b) {
  vfloat v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

// Bit k set where lane k of the mask is set.
inline uint32_t mask_bits(vint mask) {
#if defined(__AVX__)
  __m256 m;
  std::memcpy(&m, &mask, sizeof m);
  return static_cast<uint32_t>(_mm256_movemask_ps(m));
#elif defined(__wasm_simd128__)
  v128_t half[2];
  std::memcpy(half, &mask, sizeof mask);
  return wasm_i32x4_bitmask(half[0]) | wasm_i32x4_bitmask(half[1]) << 4;
#else
  uint32_t bits = 0;
  for (int k = 0; k < kLanes; ++k)
    bits |= mask[k] ? 1u << k : 0u;
  return bits;
#endif
}

// The 32-bit word base[index[k]] in lane k where mask[k] is set, 0 elsewhere;
// the other lanes' addresses are not read.
inline vint gather_bits(const void* base, vint index, vint mask) {
#if defined(__AVX2__)
  __m256i i, m;
  std::memcpy(&i, &index, sizeof i);
  std::memcpy(&m, &mask, sizeof m);
  const __m256i v =
      _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), static_cast<const int*>(base), i, m, 4);
  vint out;
  std::memcpy(&out, &v, sizeof out);
  return out;
#else
  int32_t lanes[kLanes] = {};
  for (int k = 0; k < kLanes; ++k)
    if (mask[k]) std::memcpy(lanes + k, static_cast<const char*>(base) + 4 * index[k], 4);
  vint out;
  std::memcpy(&out, lanes, sizeof out);
  return out;
#endif
}

// Writes the lanes whose mask is set to the words out[0], out[1], ... in lane
// order (AVX-512 compress-store); returns how many. out needs room for them only.
inline uint32_t compress_store_bits(void* out, vint mask, vint bits) {
#if defined(__AVX512VL__)
  const __mmask8 k = static_cast<__mmask8>(mask_bits(mask));
  __m256i m;
  std::memcpy(&m, &bits, sizeof m);
  _mm256_mask_compressstoreu_epi32(out, k, m);
  return static_cast<uint32_t>(__builtin_popcount(k));
#else
  int32_t lanes[kLanes];
  std::memcpy(lanes, &bits, sizeof lanes);
  uint32_t count = 0;
  for (int l = 0; l < kLanes; ++l)
    if (mask[l]) std::memcpy(static_cast<char*>(out) + 4 * count++, lanes + l, 4);
  return count;
#endif
}

// The word base[index[k]] = bits[k] for the lanes whose mask is set; the
// indices of those lanes must differ.
inline void scatter_bits(void* base, vint index, vint mask, vint bits) {
#if defined(__AVX512VL__)
  const __mmask8 k = static_cast<__mmask8>(mask_bits(mask));
  __m256i i, v;
  std::memcpy(&i, &index, sizeof i);
  std::memcpy(&v, &bits, sizeof v);
  _mm256_mask_i32scatter_epi32(base, k, i, v, 4);
#else
  int32_t lanes[kLanes];
  std::memcpy(lanes, &bits, sizeof lanes);
  for (int l = 0; l < kLanes; ++l)
    if (mask[l]) std::memcpy(static_cast<char*>(base) + 4 * index[l], lanes + l, 4);
#endif
}

inline vfloat gather(const float* base, vint index, vint mask) {
  return floats_of(gather_bits(base, index, mask));
}
inline vint gather(const uint32_t* base, vint index, vint mask) {
  return gather_bits(base, index, mask);
}
inline uint32_t compress_store(float* out, vint mask, vfloat v) {
  return compress_store_bits(out, mask, bits_of(v));
}
inline uint32_t compress_store(uint32_t* out, vint mask, vint v) {
  return compress_store_bits(out, mask, v);
}
inline void scatter(float* base, vint index, vint mask, vfloat value) {
  scatter_bits(base, index, mask, bits_of(value));
}
inline void scatter(uint32_t* base, vint index, vint mask, vint value) {
  scatter_bits(base, index, mask, value);
}

}  // namespace ooze::detail::simd
