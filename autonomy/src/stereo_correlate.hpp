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

}  // namespace mer::autonomy::detail
