// stereo_correlate.hpp (autonomy-internal) — the SAD correlator's row kernel, one image row at a
// time: incremental 7×7 (w×w) window sums at every integer disparity, then, per left pixel, the
// best disparity, its neighbours' costs and the uniqueness test, and, per right pixel, the right
// eye's best disparity (for the left–right line-of-sight check).
//
// Layout: disparities are the vector lanes. Column sums and window sums are rows of `lanes`
// uint16 per pixel x (lane j ↔ disparity d_min + j; lanes ≥ d_count are padding and never win).
// The right image is given mirrored per row (right_mirror[y][k] = right[y][width − 1 − k]) so
// that the right pixels x − d for consecutive d are consecutive bytes.
//
// The same source (stereo_kernel.inc) is compiled twice, for the x86-64 baseline (SSE2) and for
// AVX2; it uses integer arithmetic only, so both compute the same bits (tests/autonomy checks).
#pragma once

#include <cstddef>
#include <cstdint>

namespace mer::autonomy::detail {

inline constexpr int kCorrelatorLaneMultiple = 16;  // `lanes` is a multiple of this
inline constexpr int kMaxDisparityLanes = 1024;     // lanes ≤ this (the pipeline limits d_count)

// 32-byte aligned storage for vectors the kernel keeps between pixels.
struct alignas(32) VectorBlock {
  std::uint8_t bytes[32];  // NOLINT(cppcoreguidelines-avoid-c-arrays,modernize-avoid-c-arrays)
};

struct CorrelatorRow {
  // Inputs. Prefiltered images, width × height.
  const std::uint8_t* left = nullptr;          // stride = width
  const std::uint8_t* right_mirror = nullptr;  // stride = mirror_stride ≥ width + d_min + lanes
  int mirror_stride = 0;
  int width = 0;
  int height = 0;
  int radius = 3;        // window = 2·radius + 1, 1 ≤ radius ≤ 7
  int d_min = 0;
  int d_count = 1;       // disparities d_min … d_min + d_count − 1, d_count ≤ lanes
  int lanes = 16;        // multiple of kCorrelatorLaneMultiple, ≤ kMaxDisparityLanes
  int uniqueness_q8 = -1;  // ambiguity margin × 256; < 0: no test
  int analyse_from = 0;  // left pixels x < this are not analysed (outputs untouched)
  bool right_eye = true; // compute right_cost / right_index (for the left–right check)
  int y = 0;             // the row: radius ≤ y < height − radius
  bool first = false;    // (re)build the column sums from scratch

  // State (caller-owned, sizes in elements).
  std::uint16_t* column_sums = nullptr;  // width × lanes
  std::uint16_t* cost_scratch = nullptr;  // lanes
  VectorBlock* vectors = nullptr;        // 3 × lanes × 2 bytes (kernel state for wide ranges)
  std::uint16_t* lane_masks = nullptr;   // (lanes + 1) × lanes: 0xFFFF on lanes unusable at
                                         // x − radius − d_min = 0 … lanes−1 (row `lanes`: padding only)

  // Outputs for row y, per left pixel x (radius + d_min ≤ x < width − radius; others untouched):
  std::uint16_t* best_index = nullptr;   // j of the least cost (smallest at ties); 0xFFFF: none
  std::uint16_t* best_cost = nullptr;
  std::uint16_t* cost_minus = nullptr;   // cost at j − 1 (0xFFFF: none)
  std::uint16_t* cost_plus = nullptr;    // cost at j + 1 (0xFFFF: none)
  std::uint16_t* ambiguous = nullptr;    // 1: some j' ∉ {j−1, j, j+1} costs ≤ best·(1 + q/256)
  // … and per right pixel x_r (0 ≤ x_r < width − radius − d_min; others untouched):
  std::uint16_t* right_cost = nullptr;   // least cost over d of the right pixel (0xFFFF: none)
  std::uint16_t* right_index = nullptr;  // its j (smallest at ties)
  std::uint16_t* right_scratch = nullptr;  // 2 × lanes
};

// Fills lane_masks for the row geometry (call once per configuration).
void build_lane_masks(CorrelatorRow& row) noexcept;

void correlate_row_baseline(const CorrelatorRow& row) noexcept;
void correlate_row_avx2(const CorrelatorRow& row) noexcept;  // only where avx2_available()

// The per-pixel filters of one correlated row (stereo.cpp's finish_row): inputs per left pixel x
// in [x_from, x_to), the correlator's outputs and the right eye's verdicts gathered at x − d.
struct ClassifyRow {
  std::size_t x_from = 0, x_to = 0;
  int d_min = 0;
  int last = 0;           // the last disparity lane (d_count − 1)
  int radius = 3;         // window radius: lanes j > x − radius − d_min are off the right image
  int min_curv = 0;
  int tol = 0;            // LRLOS tolerance, px
  unsigned enabled_bits = 0;  // bit k: StereoFilter k (the first seven) is on
  bool border_on = true;
  bool subpixel = true;
  const std::uint8_t* static_border = nullptr;
  const std::uint8_t* fixed_mask = nullptr;
  const std::uint16_t* best_index = nullptr;
  const std::uint16_t* best_cost = nullptr;
  const std::uint16_t* cost_minus = nullptr;
  const std::uint16_t* cost_plus = nullptr;
  const std::uint16_t* ambiguous = nullptr;
  const std::uint16_t* right_j = nullptr;  // the right eye's best lane at x − d
  const std::uint8_t* right_ok = nullptr;  // the right window at x − d is on sourced pixels
  // Outputs: the row's reasons (0 = valid, k + 1 = StereoFilter k) and disparities (NaN = none).
  std::uint8_t* why = nullptr;
  float* disparity = nullptr;
  // Scratch, a row each.
  std::int32_t* refine = nullptr;
  std::int32_t* numerator = nullptr;
  std::int32_t* denominator = nullptr;
  std::int32_t* integer_d = nullptr;
};

// One row of the overhang filter (bottom-up): k-deep support registers per column.
struct OverhangRow {
  float* disparity = nullptr;   // the row, width; looming pixels become NaN
  float* support = nullptr;     // k × width
  float* support_row = nullptr; // scratch, width
  std::uint32_t* push = nullptr;  // scratch, width
  std::size_t k = 1;
  std::size_t width = 0;
  float factor = 1.0F;          // 1 / (1 − overhang fraction)
};

// One output row of the box-difference prefilter (stereo.cpp): the column sums (padded width)
// slide down one row (add_n … sub_3 null on the first row), then out[x] = clamp(round((9N²·box3 −
// 9·boxN) · recip / 2^20), ±cap) + cap.
struct BoxDifferenceRow {
  int width = 0;
  int padded_width = 0;  // width + size − 1
  int size = 5;          // N, odd
  int cap = 31;
  std::int64_t recip = 0;  // round(2^20 / 9N²)
  std::int32_t* coln = nullptr;    // N-row column sums, padded width
  std::int32_t* col3 = nullptr;    // 3-row column sums
  std::int32_t* prefix = nullptr;  // scratch (the window sums), padded width + 1
  const std::int32_t* add_n = nullptr;
  const std::int32_t* sub_n = nullptr;
  const std::int32_t* add_3 = nullptr;
  const std::int32_t* sub_3 = nullptr;
  std::uint8_t* out = nullptr;
};

// The loops after the correlator, for one ISA (every ISA gives the same bits).
struct RowLoops {
  void (*correlate)(const CorrelatorRow&) noexcept;
  void (*classify)(const ClassifyRow&) noexcept;
  bool (*overhang)(const OverhangRow&) noexcept;  // whether any pixel was removed
  // The blob filter's links of a row d (width w): left[x] = |d[x] − d[x−1]| ≤ step, up[x] =
  // |d[x] − above[x]| ≤ step (0 without a row above); NaN links nothing.
  void (*links)(const float* d, const float* above, std::size_t w, float step, std::uint8_t* left,
                std::uint8_t* up) noexcept;
  void (*box_difference)(const BoxDifferenceRow&) noexcept;  // one prefilter row
};
[[nodiscard]] const RowLoops& row_loops(bool avx2) noexcept;  // avx2 only where avx2_available()

}  // namespace mer::autonomy::detail
