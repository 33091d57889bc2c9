// stereo_rows.inc — the pipeline's per-row loops after the correlator (stereo_correlate.hpp:
// RowLoops), written once as plain loops and included twice by stereo_correlate.cpp: for the
// x86-64 baseline (SSE2) and under `#pragma GCC target("avx2")`, where GCC vectorises the same
// loops 256 bits wide. Integer arithmetic, bitwise selects and IEEE float division and
// comparisons only (no contraction: -ffp-contract=off), so both builds give the same bits.
// Pointers are __restrict and the bodies use & and | on 0/1 integers, not && or ||: no branch
// and no aliasing check stops the vectoriser.

// The lowest set bit's filter index + 1 (0: valid) of a per-pixel verdict: selects from the last
// per-pixel filter to the first (written out: a loop here would stop the vectoriser).
[[gnu::always_inline]] inline std::uint8_t first_filter_code(unsigned bits) {
  unsigned code = 0;
  code = (bits & (1U << 6U)) != 0 ? 7U : code;
  code = (bits & (1U << 5U)) != 0 ? 6U : code;
  code = (bits & (1U << 4U)) != 0 ? 5U : code;
  code = (bits & (1U << 3U)) != 0 ? 4U : code;
  code = (bits & (1U << 2U)) != 0 ? 3U : code;
  code = (bits & (1U << 1U)) != 0 ? 2U : code;
  code = (bits & 1U) != 0 ? 1U : code;
  return static_cast<std::uint8_t>(code);
}

[[gnu::always_inline]] inline std::uint32_t float_bits(float f) { return std::bit_cast<std::uint32_t>(f); }

// The per-pixel filters of one correlated row (border, fixed mask, flat, range edge, ambiguity,
// curvature, LRLOS): each verdict a bit in filter order, the reason the first set bit; ref/num/
// den/id carry the sub-pixel step to the float loop that follows. (__restrict parameters, not
// locals: GCC keeps the no-alias promise of parameters.)
inline void classify_pixels(const ClassifyRow& in, const std::uint8_t* __restrict sb,
                            const std::uint8_t* __restrict fm, const std::uint16_t* __restrict bi,
                            const std::uint16_t* __restrict bc, const std::uint16_t* __restrict cmv,
                            const std::uint16_t* __restrict cpv, const std::uint16_t* __restrict amb,
                            const std::uint16_t* __restrict rj, const std::uint8_t* __restrict rok,
                            std::uint8_t* __restrict why, std::int32_t* __restrict ref,
                            std::int32_t* __restrict num, std::int32_t* __restrict den,
                            std::int32_t* __restrict id) {
  const unsigned border_static = in.border_on ? 1U : 0U;
  const unsigned refine_on = in.subpixel ? 1U : 0U;
  constexpr unsigned kBorderBit = 1U;  // the border filter is the first (stereo.hpp)
  constexpr int kNone = 0xFFFF;
  const int range_last = in.last;
  const int d_min = in.d_min;
  const int edge_offset = in.radius + in.d_min;  // x − this: the last lane the left edge allows
  const int min_curv = in.min_curv;
  const int tol = in.tol;
  const unsigned enabled = in.enabled_bits | kBorderBit;
  for (std::size_t x = in.x_from; x < in.x_to; ++x) {
    // The search's last lane: the range's, or where the left image edge cuts it short. A search
    // cut to less than half the range is border: too few candidates for the uniqueness tests to
    // refute a chance minimum (measured: autonav scenarios regress when every cut search is kept).
    const int last = std::min(range_last, static_cast<int>(x) - edge_offset);
    const unsigned too_short = static_cast<unsigned>(2 * last < range_last);
    const int j = bi[x];
    const auto none = static_cast<unsigned>(j == kNone);
    const int c0 = bc[x];
    const int cm = cmv[x];
    const int cp = cpv[x];
    const unsigned has_m = static_cast<unsigned>(j > 0) & static_cast<unsigned>(cm != kNone);
    const unsigned has_p = static_cast<unsigned>(j < last) & static_cast<unsigned>(cp != kNone);
    const int side = has_m != 0 ? cm : (has_p != 0 ? cp : c0);
    const int curvature = (has_m & has_p) != 0 ? cm + cp - 2 * c0 : 2 * (side - c0);
    const int lr = rj[x] - j;
    const unsigned b_border = (border_static & (static_cast<unsigned>(sb[x] != 0) | too_short)) | none |
                              static_cast<unsigned>(rok[x] == 0);
    const auto b_mask = static_cast<unsigned>(fm[x] != 0);
    const unsigned b_flat = (has_m & static_cast<unsigned>(cm == c0)) | (has_p & static_cast<unsigned>(cp == c0));
    const unsigned b_edge = static_cast<unsigned>(j == 0) | static_cast<unsigned>(j == last);
    const auto b_amb = static_cast<unsigned>(amb[x] != 0);
    const auto b_curv = static_cast<unsigned>(curvature < min_curv);
    const unsigned b_lr = static_cast<unsigned>(lr > tol) | static_cast<unsigned>(lr < -tol);
    unsigned bits = (b_border << 0U) | (b_mask << 1U) | (b_flat << 2U) | (b_edge << 3U) | (b_amb << 4U) |
                    (b_curv << 5U) | (b_lr << 6U);
    // Disabled filters pass; a pixel with no candidate at all is border even with the filter
    // off, and nothing else.
    bits &= enabled;
    bits = none != 0 ? kBorderBit : bits;
    why[x] = first_filter_code(bits);
    ref[x] = static_cast<std::int32_t>(refine_on & has_m & has_p & static_cast<unsigned>(curvature > 0));
    num[x] = cm - cp;
    den[x] = 2 * std::max(curvature, 1);
    id[x] = d_min + j * static_cast<int>(1U - none);
  }
}

// The row's disparities: d + clamp(δ, ±½) where refinable, NaN where rejected. den ≥ 2, so δ is
// finite and max/min are the clamp; the selects are masks, not branches.
inline void disparities(std::size_t x_from, std::size_t x_to, const std::uint8_t* __restrict why,
                        const std::int32_t* __restrict ref, const std::int32_t* __restrict num,
                        const std::int32_t* __restrict den, const std::int32_t* __restrict id,
                        float* __restrict disp) {
  const std::uint32_t nan_bits = float_bits(std::numeric_limits<float>::quiet_NaN());
  for (std::size_t x = x_from; x < x_to; ++x) {
    const float delta = std::min(std::max(static_cast<float>(num[x]) / static_cast<float>(den[x]), -0.5F), 0.5F);
    const std::uint32_t refined = 0U - static_cast<std::uint32_t>(ref[x] != 0);
    const float value = static_cast<float>(id[x]) + std::bit_cast<float>(float_bits(delta) & refined);
    const std::uint32_t kept = 0U - static_cast<std::uint32_t>(why[x] == 0);
    disp[x] = std::bit_cast<float>((float_bits(value) & kept) | (nan_bits & ~kept));
  }
}

inline void classify_row_loops(const ClassifyRow& in) {
  classify_pixels(in, in.static_border, in.fixed_mask, in.best_index, in.best_cost, in.cost_minus, in.cost_plus,
                  in.ambiguous, in.right_j, in.right_ok, in.why, in.refine, in.numerator, in.denominator,
                  in.integer_d);
  disparities(in.x_from, in.x_to, in.why, in.refine, in.numerator, in.denominator, in.integer_d, in.disparity);
}

// The overhang filter's pieces, over one row of all columns.
// The support of each column: the largest of its last k kept disparities (−1: none yet).
inline void support_max_loops(const float* support, std::size_t k, std::size_t uw, float* __restrict ref) {
  for (std::size_t x = 0; x < uw; ++x) ref[x] = -1.0F;
  for (std::size_t s = 0; s < k; ++s) {
    const float* __restrict ring = support + s * uw;
    for (std::size_t x = 0; x < uw; ++x) ref[x] = std::max(ref[x], ring[x]);
  }
}

// Removes (NaN) the disparities that loom over their support; push[x] is all ones where the
// pixel is kept and valid. NaN disparities (invalid pixels) compare false, so they are neither
// removed nor pushed. Returns whether any pixel was removed.
inline bool remove_looming_loops(float* __restrict disp, const float* __restrict ref, float factor, std::size_t uw,
                                 std::uint32_t* __restrict push) {
  const std::uint32_t nan_bits = float_bits(std::numeric_limits<float>::quiet_NaN());
  unsigned row_removed = 0;
  for (std::size_t x = 0; x < uw; ++x) {
    const auto looms = static_cast<std::uint32_t>(ref[x] >= 0.0F) & static_cast<std::uint32_t>(disp[x] > ref[x] * factor);
    const auto valid = static_cast<std::uint32_t>(disp[x] >= 0.0F);
    row_removed |= looms;
    push[x] = (valid & ~looms) * 0xFFFFFFFFU;
    const std::uint32_t m = looms * 0xFFFFFFFFU;
    disp[x] = std::bit_cast<float>((nan_bits & m) | (float_bits(disp[x]) & ~m));
  }
  return row_removed != 0;
}

// Shifts each column's support register by one where push is set, the row's disparity in front.
inline void push_support_loops(const float* __restrict disp, const std::uint32_t* __restrict push, std::size_t k,
                               std::size_t uw, float* support) {
  for (std::size_t s = k - 1; s > 0; --s) {
    float* __restrict to = support + s * uw;
    const float* __restrict below = support + (s - 1) * uw;
    for (std::size_t x = 0; x < uw; ++x) {
      to[x] = std::bit_cast<float>((float_bits(below[x]) & push[x]) | (float_bits(to[x]) & ~push[x]));
    }
  }
  float* __restrict first = support;
  for (std::size_t x = 0; x < uw; ++x) {
    first[x] = std::bit_cast<float>((float_bits(disp[x]) & push[x]) | (float_bits(first[x]) & ~push[x]));
  }
}

// One row of the overhang filter, bottom-up (stereo.cpp): the support of each column, the
// looming pixels removed, the kept ones pushed. Returns whether any pixel was removed.
inline bool overhang_row_loops(const OverhangRow& in) {
  support_max_loops(in.support, in.k, in.width, in.support_row);
  const bool removed = remove_looming_loops(in.disparity, in.support_row, in.factor, in.width, in.push);
  push_support_loops(in.disparity, in.push, in.k, in.width, in.support);
  return removed;
}

// The blob filter's links of one row: left[x] joins x to x − 1, up[x] joins x to the row above
// (above = nullptr on the first row). NaN (no disparity) fails every comparison, so a link needs
// two valid pixels.
inline void link_row_loops(const float* __restrict d, const float* __restrict above, std::size_t uw, float step,
                           std::uint8_t* __restrict left, std::uint8_t* __restrict up) {
  left[0] = 0;
  for (std::size_t x = 1; x < uw; ++x) left[x] = std::abs(d[x] - d[x - 1]) <= step ? 1 : 0;
  if (above == nullptr) {
    for (std::size_t x = 0; x < uw; ++x) up[x] = 0;
    return;
  }
  for (std::size_t x = 0; x < uw; ++x) up[x] = std::abs(d[x] - above[x]) <= step ? 1 : 0;
}

// The box-difference prefilter's row (BoxDifferenceRow): the column sums slide, every N-wide
// window sum is taken at once (so the per-pixel loop has no running sum and vectorises), then the
// integer scale and clamp.
inline void box_difference_pixels(int w, int size, int cap, std::int64_t recip, const std::int32_t* __restrict col3,
                                  const std::int32_t* __restrict window, std::uint8_t* __restrict out) {
  const int rn = size / 2;
  const std::int64_t n2 = static_cast<std::int64_t>(size) * size;
  for (int x = 0; x < w; ++x) {
    const std::int32_t sn = window[x];
    const std::int32_t s3 = col3[x + rn - 1] + col3[x + rn] + col3[x + rn + 1];
    const std::int64_t num = static_cast<std::int64_t>(s3) * n2 - 9 * static_cast<std::int64_t>(sn);
    const std::int64_t v = (num * recip + (std::int64_t{1} << 19)) >> 20;  // round half up
    out[x] = static_cast<std::uint8_t>(std::clamp<std::int64_t>(v, -cap, cap) + cap);
  }
}

// sn[x] = Σ_{k < size} coln[x + k]: size vectorised passes (a running sum would be one serial chain).
inline void window_sums(int w, int size, const std::int32_t* __restrict coln, std::int32_t* __restrict sn) {
  for (int x = 0; x < w; ++x) sn[x] = coln[x];
  for (int k = 1; k < size; ++k) {
    for (int x = 0; x < w; ++x) sn[x] += coln[x + k];
  }
}

inline void slide_column_sums(int pw, std::int32_t* __restrict coln, std::int32_t* __restrict col3,
                              const std::int32_t* __restrict add_n, const std::int32_t* __restrict sub_n,
                              const std::int32_t* __restrict add_3, const std::int32_t* __restrict sub_3) {
  for (int x = 0; x < pw; ++x) {
    coln[x] += add_n[x] - sub_n[x];
    col3[x] += add_3[x] - sub_3[x];
  }
}

inline void box_difference_loops(const BoxDifferenceRow& row) {
  const int pw = row.padded_width;
  if (row.add_n != nullptr) slide_column_sums(pw, row.coln, row.col3, row.add_n, row.sub_n, row.add_3, row.sub_3);
  window_sums(row.width, row.size, row.coln, row.prefix);
  box_difference_pixels(row.width, row.size, row.cap, row.recip, row.col3, row.prefix, row.out);
}
