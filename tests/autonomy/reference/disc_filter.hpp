// FROZEN REFERENCE (bench/README "autonav_step_bench", autonomy/README "Speed"): GESTALT and the
// obstacle votes exactly as they were before the speed-up of issue 10 (gestalt.* from main at
// 1c2ce45, obstacle_votes.* and disc_filter.hpp from 10f2090, unchanged between the two), in
// namespace mer::autonomy::reference_v1. Not product code and never to be edited: it is the
// oracle of autonomy_gestalt_identity_test (the optimised code must give bit-identical maps and
// votes) and the "before" of the benchmark's before/after ratios. When GESTALT's behaviour changes
// on purpose, re-freeze it from the commit before the change.
// disc_filter.hpp (internal to autonomy/) — digital discs on a square grid, the one
// morphological filter GESTALT is built from (out(c) = op over the disc around c), and disc sums
// from row prefix sums.
//
// A disc of radius r (in cells) holds the cells whose centres are within r of the centre cell's
// centre, stored as one half-width per row offset. The filter costs O(cells · reach) whatever
// the disc's area: each grid row is first reduced over every half-width h = 0..reach
// incrementally (row_h(c) = op(row_{h−1}(c), in(c − h), in(c + h))), then each output cell
// combines one reduced row per row offset. `op` must be associative, commutative and idempotent
// (min, max): the incremental rows reduce overlapping spans.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace mer::autonomy::reference_v1::detail {

struct Disc {
  int reach = 0;          // largest |row offset| (and the half-width at offset 0)
  std::vector<int> half;  // half[dy + reach]: the disc spans columns c − half … c + half

  // Cells with centre distance ≤ radius_cells (a hair of slack so exact radii such as 6.5 hold
  // their boundary cells whatever the rounding). radius < 0 gives the empty disc (reach −1).
  static Disc of_radius(double radius_cells) {
    Disc d;
    if (radius_cells < 0.0) {
      d.reach = -1;
      return d;
    }
    const double r2 = radius_cells * radius_cells + 1e-9;
    d.reach = static_cast<int>(std::floor(std::sqrt(r2)));
    const int rows = 2 * d.reach + 1;
    d.half.resize(static_cast<std::size_t>(rows));
    for (int dy = -d.reach; dy <= d.reach; ++dy) {
      const int k = dy + d.reach;
      const double rest = r2 - static_cast<double>(dy) * static_cast<double>(dy);
      d.half[static_cast<std::size_t>(k)] = static_cast<int>(std::floor(std::sqrt(rest)));
    }
    return d;
  }
  [[nodiscard]] int half_at(int dy) const {
    const int k = dy + reach;
    return half[static_cast<std::size_t>(k)];
  }
  [[nodiscard]] int cells() const {
    int n = 0;
    for (const int h : half) n += 2 * h + 1;
    return n;
  }
};

// Level h of every row: levels[h·n + r·side + c] = op over columns c − h … c + h of row r, for
// h = 0 … reach, each from the level below (cells outside the grid read `outside`).
template <class T, class Op>
void reduce_rows(const std::vector<T>& in, std::size_t side, std::size_t reach, T outside, Op op,
                 std::vector<T>& levels) {
  const std::size_t n = side * side;
  levels.resize((reach + 1) * n);
  std::copy(in.begin(), in.end(), levels.begin());
  for (std::size_t h = 1; h <= reach; ++h) {
    for (std::size_t r = 0; r < side; ++r) {
      const T* src = in.data() + r * side;
      const T* prev = levels.data() + (h - 1) * n + r * side;
      T* dst = levels.data() + h * n + r * side;
      // The edges, where c − h or c + h leaves the grid; then the branch-free middle (which the
      // compiler vectorises for min/max).
      for (std::size_t c = 0; c < std::min(h, side); ++c) {
        dst[c] = op(prev[c], op(outside, c + h < side ? src[c + h] : outside));
      }
      for (std::size_t c = std::max(h, side > h ? side - h : side); c < side; ++c) {
        dst[c] = op(prev[c], op(src[c - h], outside));
      }
      for (std::size_t c = h; c + h < side; ++c) dst[c] = op(prev[c], op(src[c - h], src[c + h]));
    }
  }
}

// out[r·side + c] = op over the disc cells around (r, c) of in[·]; cells outside the grid read
// `outside` (pass op's identity to ignore them). `scratch` is resized as needed (reuse it across
// calls to avoid allocating).
template <class T, class Op>
void disc_filter(const std::vector<T>& in, std::vector<T>& out, int side, const Disc& disc,
                 T outside, Op op, std::vector<T>& scratch) {
  const auto s = static_cast<std::size_t>(side);
  const std::size_t n = s * s;
  out.assign(n, outside);
  if (disc.reach < 0) return;  // the empty disc: every cell reads `outside`
  const auto reach = static_cast<std::size_t>(disc.reach);
  reduce_rows(in, s, reach, outside, op, scratch);
  // Row offset 0 always lies inside the grid: it initialises the output row.
  for (int r = 0; r < side; ++r) {
    const std::size_t orow = static_cast<std::size_t>(r) * s;
    const auto centre = static_cast<std::ptrdiff_t>(reach * n + orow);
    std::copy(scratch.begin() + centre, scratch.begin() + centre + static_cast<std::ptrdiff_t>(s),
              out.begin() + static_cast<std::ptrdiff_t>(orow));
    for (int dy = -disc.reach; dy <= disc.reach; ++dy) {
      const int rr = r + dy;
      if (dy == 0) continue;
      if (rr < 0 || rr >= side) {
        for (std::size_t c = 0; c < s; ++c) out[orow + c] = op(out[orow + c], outside);
        continue;
      }
      const std::size_t src = static_cast<std::size_t>(disc.half_at(dy)) * n + static_cast<std::size_t>(rr) * s;
      for (std::size_t c = 0; c < s; ++c) out[orow + c] = op(out[orow + c], scratch[src + c]);
    }
  }
}

// Row prefix sums of a side × side grid: prefix[r·(side + 1) + c] = Σ in[r·side + 0 … c − 1].
// T: value-initialised to zero, with +=.
template <class T>
void row_prefix_sums(const std::vector<T>& in, int side, std::vector<T>& prefix) {
  const auto s = static_cast<std::size_t>(side);
  prefix.assign(s * (s + 1), T{});
  for (std::size_t r = 0; r < s; ++r) {
    T run{};
    for (std::size_t c = 0; c < s; ++c) {
      run += in[r * s + c];
      prefix[r * (s + 1) + c + 1] = run;
    }
  }
}

// Σ of the grid over the disc around (r, c), cells outside the grid skipped: two prefix lookups
// per disc row (O(reach), not O(disc area)). T: as row_prefix_sums, with −= too.
template <class T>
T disc_sum(const std::vector<T>& prefix, int side, const Disc& disc, int r, int c) {
  const auto s = static_cast<std::size_t>(side);
  T sum{};
  for (int dy = -disc.reach; dy <= disc.reach; ++dy) {
    const int rr = r + dy;
    if (rr < 0 || rr >= side) continue;
    const int h = disc.half_at(dy);
    const std::size_t row = static_cast<std::size_t>(rr) * (s + 1);
    sum += prefix[row + static_cast<std::size_t>(std::min(c + h, side - 1)) + 1];
    sum -= prefix[row + static_cast<std::size_t>(std::max(c - h, 0))];
  }
  return sum;
}

}  // namespace mer::autonomy::reference_v1::detail
