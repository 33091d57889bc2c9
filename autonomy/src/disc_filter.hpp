// disc_filter.hpp (internal to autonomy/) — digital discs on a square grid and the one
// morphological filter GESTALT is built from: out(c) = op over the disc around c.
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

namespace mer::autonomy::detail {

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
    d.half.resize(static_cast<std::size_t>(2 * d.reach + 1));
    for (int dy = -d.reach; dy <= d.reach; ++dy) {
      const double rest = r2 - static_cast<double>(dy * dy);
      d.half[static_cast<std::size_t>(dy + d.reach)] = static_cast<int>(std::floor(std::sqrt(rest)));
    }
    return d;
  }
  [[nodiscard]] int half_at(int dy) const { return half[static_cast<std::size_t>(dy + reach)]; }
  [[nodiscard]] int cells() const {
    int n = 0;
    for (const int h : half) n += 2 * h + 1;
    return n;
  }
};

// out[r·side + c] = op over the disc cells around (r, c) of in[·]; cells outside the grid read
// `outside` (pass op's identity to ignore them). `scratch` is resized as needed (reuse it across
// calls to avoid allocating).
template <class T, class Op>
void disc_filter(const std::vector<T>& in, std::vector<T>& out, int side, const Disc& disc,
                 T outside, Op op, std::vector<T>& scratch) {
  const auto n = static_cast<std::size_t>(side) * static_cast<std::size_t>(side);
  out.assign(n, outside);
  if (disc.reach < 0) return;  // the empty disc: every cell reads `outside`
  const int reach = disc.reach;
  const auto s = static_cast<std::size_t>(side);
  scratch.resize(static_cast<std::size_t>(reach + 1) * n);
  // Level h of row r: scratch[h·n + r·side + c] = op over columns c − h … c + h.
  std::copy(in.begin(), in.end(), scratch.begin());
  for (int h = 1; h <= reach; ++h) {
    const std::size_t level = static_cast<std::size_t>(h) * n;
    const auto hh = static_cast<std::size_t>(h);
    for (std::size_t r = 0; r < s; ++r) {
      const T* src = in.data() + r * s;
      const T* prev = scratch.data() + level - n + r * s;
      T* dst = scratch.data() + level + r * s;
      // The edges, where c − h or c + h leaves the grid; then the branch-free middle (which the
      // compiler vectorises for min/max).
      for (std::size_t c = 0; c < s; ++c) {
        if (c >= hh && c + hh < s) {
          c = s - hh - 1;  // skip the middle
          continue;
        }
        const T left = c >= hh ? src[c - hh] : outside;
        const T right = c + hh < s ? src[c + hh] : outside;
        dst[c] = op(prev[c], op(left, right));
      }
      for (std::size_t c = hh; c + hh < s; ++c) dst[c] = op(prev[c], op(src[c - hh], src[c + hh]));
    }
  }
  // Row offset 0 always lies inside the grid: it initialises the output row.
  for (int r = 0; r < side; ++r) {
    const std::size_t orow = static_cast<std::size_t>(r) * s;
    const std::size_t centre = static_cast<std::size_t>(reach) * n + orow;
    std::copy(scratch.begin() + static_cast<std::ptrdiff_t>(centre),
              scratch.begin() + static_cast<std::ptrdiff_t>(centre + s),
              out.begin() + static_cast<std::ptrdiff_t>(orow));
    for (int dy = -reach; dy <= reach; ++dy) {
      if (dy == 0) continue;
      const int rr = r + dy;
      if (rr < 0 || rr >= side) {
        for (std::size_t c = 0; c < s; ++c) out[orow + c] = op(out[orow + c], outside);
        continue;
      }
      const std::size_t src = static_cast<std::size_t>(disc.half_at(dy)) * n +
                              static_cast<std::size_t>(rr) * s;
      for (std::size_t c = 0; c < s; ++c) out[orow + c] = op(out[orow + c], scratch[src + c]);
    }
  }
}

}  // namespace mer::autonomy::detail
