// The correlator's row kernel (stereo_correlate.hpp): stereo_kernel.inc compiled for the x86-64
// baseline (SSE2) and for AVX2, each over its own small vector vocabulary. Integer arithmetic
// only, so the two builds compute the same bits.
#include "stereo_correlate.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cmath>
#include <immintrin.h>
#include <limits>

namespace mer::autonomy::detail {

void build_lane_masks(CorrelatorRow& row) noexcept {
  const int lanes = row.lanes;
  for (int xv = 0; xv <= lanes; ++xv) {
    for (int j = 0; j < lanes; ++j) {
      const bool unusable = j >= row.d_count || (xv < lanes && j > xv);
      row.lane_masks[static_cast<std::ptrdiff_t>(xv) * lanes + j] = unusable ? 0xFFFF : 0;
    }
  }
}

// The intrinsics are on purpose: one integer kernel, written once (stereo_kernel.inc) over these
// few wrappers and compiled for two ISAs chosen at run time, so both give the same bits
// (std::experimental::simd offers neither the saturating u16 ops nor that guarantee). Hence
// portability-simd-intrinsics is off in the root .clang-tidy.

// ---- SSE2: 8 lanes --------------------------------------------------------------------------
namespace {
namespace sse2 {

using Vec = __m128i;
constexpr int kLanes = 8;

[[gnu::always_inline]] inline Vec load(const std::uint16_t* p) {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
}
[[gnu::always_inline]] inline void store(std::uint16_t* p, Vec v) {
  _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
}
[[gnu::always_inline]] inline Vec load_u8(const std::uint8_t* p) {
  return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)),  // NOLINT
                           _mm_setzero_si128());
}
[[gnu::always_inline]] inline Vec splat(std::uint16_t x) { return _mm_set1_epi16(static_cast<short>(x)); }
[[gnu::always_inline]] inline Vec add(Vec a, Vec b) { return _mm_add_epi16(a, b); }
[[gnu::always_inline]] inline Vec sub(Vec a, Vec b) { return _mm_sub_epi16(a, b); }
[[gnu::always_inline]] inline Vec min_u16(Vec a, Vec b) { return _mm_sub_epi16(a, _mm_subs_epu16(a, b)); }
[[gnu::always_inline]] inline Vec absdiff(Vec a, Vec b) {
  return _mm_or_si128(_mm_subs_epu16(a, b), _mm_subs_epu16(b, a));
}
[[gnu::always_inline]] inline Vec bor(Vec a, Vec b) { return _mm_or_si128(a, b); }
[[gnu::always_inline]] inline Vec eq(Vec a, Vec b) { return _mm_cmpeq_epi16(a, b); }
[[gnu::always_inline]] inline Vec blend(Vec mask, Vec a, Vec b) {
  return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
}
[[gnu::always_inline]] inline unsigned movemask(Vec v) { return static_cast<unsigned>(_mm_movemask_epi8(v)); }
[[gnu::always_inline]] inline Vec min_all_lanes(Vec v) {
  v = min_u16(v, _mm_shuffle_epi32(v, 0x4E));                                  // 64-bit halves
  v = min_u16(v, _mm_shuffle_epi32(v, 0xB1));                                  // 32-bit pairs
  return min_u16(v, _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, 0xB1), 0xB1));  // 16-bit pairs
}
[[gnu::always_inline]] inline std::uint16_t first_lane(Vec v) {
  return static_cast<std::uint16_t>(_mm_extract_epi16(v, 0));
}
[[gnu::always_inline]] inline Vec uniqueness_threshold(Vec b, Vec q) {
  // (b·q) >> 8 from the 32-bit product's halves; fits 16 bits since q ≤ 256.
  const Vec scaled = _mm_or_si128(_mm_slli_epi16(_mm_mulhi_epu16(b, q), 8), _mm_srli_epi16(_mm_mullo_epi16(b, q), 8));
  return _mm_adds_epu16(b, scaled);
}
[[gnu::always_inline]] inline Vec lane_ramp() { return _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7); }
[[gnu::always_inline]] inline Vec shift_up(Vec v, Vec below) {
  return _mm_or_si128(_mm_slli_si128(v, 2), _mm_srli_si128(below, 14));
}
[[gnu::always_inline]] inline std::uint16_t last_lane(Vec v) {
  return static_cast<std::uint16_t>(_mm_extract_epi16(v, 7));
}

#include "stereo_kernel.inc"
#include "stereo_rows.inc"

void classify(const ClassifyRow& row) noexcept { classify_row_loops(row); }
bool overhang(const OverhangRow& row) noexcept { return overhang_row_loops(row); }
void links(const float* d, const float* above, std::size_t w, float step, std::uint8_t* left,
           std::uint8_t* up) noexcept {
  link_row_loops(d, above, w, step, left, up);
}
void box_difference(const BoxDifferenceRow& row) noexcept { box_difference_loops(row); }

}  // namespace sse2
}  // namespace

// ---- AVX2: 16 lanes -------------------------------------------------------------------------
// Every function from here to the matching pop is compiled for AVX2 (GCC and clang spell it
// differently); only correlate_row_avx2 is called from outside, and only on an AVX2 CPU.
#ifdef __clang__
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
namespace {
namespace avx2 {

using Vec = __m256i;
constexpr int kLanes = 16;

[[gnu::always_inline]] inline Vec load(const std::uint16_t* p) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
}
[[gnu::always_inline]] inline void store(std::uint16_t* p, Vec v) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
}
[[gnu::always_inline]] inline Vec load_u8(const std::uint8_t* p) {
  return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));  // NOLINT
}
[[gnu::always_inline]] inline Vec splat(std::uint16_t x) { return _mm256_set1_epi16(static_cast<short>(x)); }
[[gnu::always_inline]] inline Vec add(Vec a, Vec b) { return _mm256_add_epi16(a, b); }
[[gnu::always_inline]] inline Vec sub(Vec a, Vec b) { return _mm256_sub_epi16(a, b); }
[[gnu::always_inline]] inline Vec min_u16(Vec a, Vec b) { return _mm256_min_epu16(a, b); }
[[gnu::always_inline]] inline Vec absdiff(Vec a, Vec b) {
  return _mm256_or_si256(_mm256_subs_epu16(a, b), _mm256_subs_epu16(b, a));
}
[[gnu::always_inline]] inline Vec bor(Vec a, Vec b) { return _mm256_or_si256(a, b); }
[[gnu::always_inline]] inline Vec eq(Vec a, Vec b) { return _mm256_cmpeq_epi16(a, b); }
[[gnu::always_inline]] inline Vec blend(Vec mask, Vec a, Vec b) { return _mm256_blendv_epi8(b, a, mask); }
[[gnu::always_inline]] inline unsigned movemask(Vec v) { return static_cast<unsigned>(_mm256_movemask_epi8(v)); }
[[gnu::always_inline]] inline Vec min_all_lanes(Vec v) {
  v = min_u16(v, _mm256_permute2x128_si256(v, v, 0x01));  // 128-bit halves
  v = min_u16(v, _mm256_shuffle_epi32(v, 0x4E));          // 64-bit halves
  v = min_u16(v, _mm256_shuffle_epi32(v, 0xB1));          // 32-bit pairs
  return min_u16(v, _mm256_shufflehi_epi16(_mm256_shufflelo_epi16(v, 0xB1), 0xB1));
}
[[gnu::always_inline]] inline std::uint16_t first_lane(Vec v) {
  return static_cast<std::uint16_t>(_mm256_extract_epi16(v, 0));
}
[[gnu::always_inline]] inline Vec uniqueness_threshold(Vec b, Vec q) {
  const Vec scaled = _mm256_or_si256(_mm256_slli_epi16(_mm256_mulhi_epu16(b, q), 8),
                                     _mm256_srli_epi16(_mm256_mullo_epi16(b, q), 8));
  return _mm256_adds_epu16(b, scaled);
}
[[gnu::always_inline]] inline Vec lane_ramp() {
  return _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}
[[gnu::always_inline]] inline Vec shift_up(Vec v, Vec below) {
  // Per 128-bit half: (top lane of the half beneath, this half's lanes 0 … 6).
  return _mm256_alignr_epi8(v, _mm256_permute2x128_si256(below, v, 0x21), 14);
}
[[gnu::always_inline]] inline std::uint16_t last_lane(Vec v) {
  return static_cast<std::uint16_t>(_mm256_extract_epi16(v, 15));
}

#include "stereo_kernel.inc"  // NOLINT(readability-duplicate-include): the kernel again, for AVX2
#include "stereo_rows.inc"    // NOLINT(readability-duplicate-include): the row loops again, for AVX2

void classify(const ClassifyRow& row) noexcept { classify_row_loops(row); }
bool overhang(const OverhangRow& row) noexcept { return overhang_row_loops(row); }
void links(const float* d, const float* above, std::size_t w, float step, std::uint8_t* left,
           std::uint8_t* up) noexcept {
  link_row_loops(d, above, w, step, left, up);
}
void box_difference(const BoxDifferenceRow& row) noexcept { box_difference_loops(row); }

}  // namespace avx2
}  // namespace

void correlate_row_avx2(const CorrelatorRow& row) noexcept { avx2::kernel_row(row); }
#ifdef __clang__
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

void correlate_row_baseline(const CorrelatorRow& row) noexcept { sse2::kernel_row(row); }

const RowLoops& row_loops(bool avx2) noexcept {
  static constexpr RowLoops kBaseline{&correlate_row_baseline, &sse2::classify, &sse2::overhang, &sse2::links, &sse2::box_difference};
  static constexpr RowLoops kAvx2{&correlate_row_avx2, &avx2::classify, &avx2::overhang, &avx2::links, &avx2::box_difference};
  return avx2 ? kAvx2 : kBaseline;
}

}  // namespace mer::autonomy::detail
