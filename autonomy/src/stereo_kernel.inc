// stereo_kernel.inc — the correlator's row kernel (stereo_correlate.hpp), written once against a
// small vector vocabulary and included twice by stereo_correlate.cpp: once for the x86-64
// baseline (SSE2, 8 uint16 lanes) and once under `#pragma GCC target("avx2")` (16 lanes). The
// including namespace defines:
//   Vec, kLanes                       a vector of kLanes uint16
//   load(p) store(p, v) load_u8(p)    unaligned; load_u8 zero-extends kLanes bytes
//   splat(x) add sub                  wrap-around uint16 arithmetic
//   min_u16 absdiff bor eq            unsigned min, |a − b|, or, equality mask (all ones)
//   blend(mask, a, b)                 mask ? a : b, per lane
//   movemask(v)                       one bit per byte (two per lane), lowest lane first
//   min_all_lanes(v)                  the least lane, in every lane
//   first_lane(v)                     lane 0, as a scalar
//   uniqueness_threshold(b, q)        b + (b·q >> 8), saturating (q ≤ 256)
//   lane_ramp()                       (0, 1, …, kLanes − 1)
//   shift_up(v, below)                (below's last lane, v's lanes 0 … kLanes − 2): one lane up
//   last_lane(v)                      lane kLanes − 1, as a scalar
// Everything is integer arithmetic, so both builds give the same bits.

// Masks of up to kMaxDisparityLanes lanes, two bits per lane.
inline constexpr std::size_t kMaxMaskWords = kMaxDisparityLanes / 32;
__extension__ using Mask128 = unsigned __int128;  // the masks of up to 64 lanes

// The window sum slides along x; each left pixel's cost curve is analysed as it passes, and the
// right eye's minima ride along in a second sliding window: at pixel x its lane e holds the least
// cost seen so far for the right pixel x − d_min − e (whose candidate from this x is cost lane e).
// Moving to x + 1 shifts it up one lane; the lane that falls off the top has seen all its
// candidates and is written out. NV > 0: NV vectors per curve, kept in registers; NV = 0: any
// count, kept in a.vectors.
template <int NV>
[[gnu::always_inline]] inline void slide_row(const CorrelatorRow& a, int nv_any) {
  constexpr bool kFixed = NV > 0;
  const int nv = kFixed ? NV : nv_any;
  const int w = a.width;
  const int r = a.radius;
  const int lanes = a.lanes;
  const std::ptrdiff_t ul = lanes;
  const std::uint16_t* const cs = a.column_sums;
  // Window sums, right costs, right indices. (A C array: std::array<__m256i> drops the vector
  // type's attributes.)
  constexpr std::size_t kSlots = kFixed ? static_cast<std::size_t>(3 * NV) : 1U;
  Vec local[kSlots];  // NOLINT(cppcoreguidelines-avoid-c-arrays,modernize-avoid-c-arrays)
  Vec* const vec = kFixed ? local : reinterpret_cast<Vec*>(a.vectors);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
  Vec* const wsum = vec;
  Vec* const rcost = vec + nv;
  Vec* const rindex = vec + 2 * nv;
  for (int v = 0; v < nv; ++v) {
    Vec acc = splat(0);
    for (int x = 0; x <= 2 * r; ++x) acc = add(acc, load(cs + x * ul + v * kLanes));
    wsum[v] = acc;
    rcost[v] = splat(0xFFFF);
    rindex[v] = splat(0);
  }
  const auto emit_right = [&](int xr, std::uint16_t c, std::uint16_t j) {
    if (xr >= 0) {
      a.right_cost[xr] = c;
      a.right_index[xr] = j;
    }
  };
  const auto words = static_cast<std::size_t>((2 * lanes + 63) / 64);
  const bool uniqueness = a.uniqueness_q8 >= 0;
  const Vec qv = splat(static_cast<std::uint16_t>(uniqueness ? a.uniqueness_q8 : 0));
  std::uint16_t* const cost = a.cost_scratch;  // this pixel's masked costs, for scalar reads
  Vec curve[kFixed ? static_cast<std::size_t>(NV) : 1U];  // … and in registers (fixed NV)  NOLINT(cppcoreguidelines-avoid-c-arrays,modernize-avoid-c-arrays)
  for (Vec& c : curve) c = splat(0);
  const auto curve_vec = [&](int v) {
    if constexpr (kFixed) return curve[v];
    return load(cost + v * kLanes);
  };
  for (int x = r; x < w - r; ++x) {
    if (x > r) {
      const std::uint16_t* const plus = cs + (x + r) * ul;
      const std::uint16_t* const minus = cs + (x - r - 1) * ul;
      for (int v = 0; v < nv; ++v) {
        wsum[v] = sub(add(wsum[v], load(plus + v * kLanes)), load(minus + v * kLanes));
      }
    }
    const int xv = x - r - a.d_min;  // lane j is usable iff j ≤ xv (the right window on the image)
    if (xv < 0) continue;
    const std::uint16_t* const mask = a.lane_masks + std::min(xv, lanes) * ul;
    if (xv > 0 && a.right_eye) {  // slide the right window one lane up; the top lane is final
      emit_right(x - 1 - a.d_min - (lanes - 1), last_lane(rcost[nv - 1]), last_lane(rindex[nv - 1]));
      for (int v = nv - 1; v > 0; --v) {
        rcost[v] = shift_up(rcost[v], rcost[v - 1]);
        rindex[v] = shift_up(rindex[v], rindex[v - 1]);
      }
      rcost[0] = shift_up(rcost[0], splat(0xFFFF));
      rindex[0] = shift_up(rindex[0], splat(0));
    }
    const bool analyse = x >= a.analyse_from;
    Vec vmin = splat(0xFFFF);
    Vec lane_index = lane_ramp();
    for (int v = 0; v < nv; ++v) {
      const Vec c = bor(wsum[v], load(mask + v * kLanes));
      if (analyse) {
        store(cost + v * kLanes, c);
        if constexpr (kFixed) curve[v] = c;
        vmin = min_u16(vmin, c);
      }
      if (a.right_eye) {
        const Vec m = min_u16(c, rcost[v]);
        rindex[v] = blend(eq(m, rcost[v]), rindex[v], lane_index);  // strictly less: first d wins
        rcost[v] = m;
        lane_index = add(lane_index, splat(static_cast<std::uint16_t>(kLanes)));
      }
    }
    if (!analyse) continue;
    // The least cost in every lane, and the uniqueness threshold min(best + best·q/256, 0xFFFE),
    // computed in the vector registers (no round trip through a scalar on the critical path).
    const Vec bv = min_all_lanes(vmin);
    const Vec tv = min_u16(uniqueness_threshold(bv, qv), splat(0xFFFE));
    const std::uint16_t best = first_lane(bv);
    if (best == 0xFFFF) {
      a.best_index[x] = 0xFFFF;
      continue;
    }
    // Lane masks, two bits per lane (movemask's bytes): lanes at the minimum and, for the
    // uniqueness test, lanes within the margin of it. Up to 64 lanes (every search range the
    // rover's cameras use) the masks live in registers; wider ranges take the general path.
    int j = 0;
    bool ambiguous = false;
    if constexpr (kFixed && NV * kLanes <= 32) {  // one 64-bit word (32 lanes: no spill)
      std::uint64_t at_min = 0;
      std::uint64_t within = 0;
      for (int v = 0; v < nv; ++v) {
        const Vec c = curve_vec(v);
        const int shift = 2 * kLanes * v;
        at_min |= static_cast<std::uint64_t>(movemask(eq(c, bv))) << shift;
        if (uniqueness) within |= static_cast<std::uint64_t>(movemask(eq(min_u16(c, tv), c))) << shift;
      }
      j = std::min(std::countr_zero(at_min), 62) / 2;  // some lane holds the minimum: j ≤ 31
      // Lanes j−1, j, j+1 (the shifts stay below 64).
      const std::uint64_t neighbours = (std::uint64_t{0xF} << (2 * j)) | ((std::uint64_t{3} << (2 * j)) >> 2);
      ambiguous = (within & ~neighbours) != 0;
    } else if (lanes <= 64) {
      Mask128 at_min = 0;
      Mask128 within = 0;
      for (int v = 0; v < nv; ++v) {
        const Vec c = curve_vec(v);
        const int shift = 2 * kLanes * v;
        at_min |= static_cast<Mask128>(movemask(eq(c, bv))) << shift;
        if (uniqueness) within |= static_cast<Mask128>(movemask(eq(min_u16(c, tv), c))) << shift;
      }
      const auto low = static_cast<std::uint64_t>(at_min);
      j = (low != 0 ? std::countr_zero(low) : 64 + std::countr_zero(static_cast<std::uint64_t>(at_min >> 64))) / 2;
      const Mask128 neighbours = (static_cast<Mask128>(0x3F) << (2 * j)) >> 2;  // lanes j−1, j, j+1
      ambiguous = (within & ~neighbours) != 0;
    } else {
      std::array<std::uint64_t, kMaxMaskWords> at_min;  // NOLINT(cppcoreguidelines-pro-type-member-init): words below
      std::array<std::uint64_t, kMaxMaskWords> within;  // NOLINT(cppcoreguidelines-pro-type-member-init)
      for (std::size_t k = 0; k < words; ++k) {
        at_min[k] = 0;
        within[k] = 0;
      }
      for (int v = 0; v < nv; ++v) {
        const Vec c = curve_vec(v);
        const int bit = 2 * kLanes * v;
        const auto word = static_cast<std::size_t>(bit / 64);
        at_min[word] |= static_cast<std::uint64_t>(movemask(eq(c, bv))) << (bit % 64);
        within[word] |= static_cast<std::uint64_t>(movemask(eq(min_u16(c, tv), c))) << (bit % 64);
      }
      std::size_t first_word = 0;
      while (at_min[first_word] == 0) ++first_word;  // some lane holds the minimum
      j = static_cast<int>(first_word) * 32 + std::countr_zero(at_min[first_word]) / 2;
      for (int k = std::max(j - 1, 0); k <= std::min(j + 1, lanes - 1); ++k) {
        within[static_cast<std::size_t>(k / 32)] &= ~(std::uint64_t{3} << (2 * (k % 32)));
      }
      std::uint64_t any = 0;
      for (std::size_t k = 0; k < words; ++k) any |= within[k];
      ambiguous = uniqueness && any != 0;
    }
    a.best_index[x] = static_cast<std::uint16_t>(j);
    a.best_cost[x] = best;
    a.cost_minus[x] = j > 0 ? cost[j - 1] : std::uint16_t{0xFFFF};
    a.cost_plus[x] = j + 1 < lanes ? cost[j + 1] : std::uint16_t{0xFFFF};
    a.ambiguous[x] = ambiguous ? 1 : 0;
  }
  // The right pixels still in the window have seen all their candidates.
  const int x_last = w - r - 1;
  if (a.right_eye && x_last - r - a.d_min >= 0) {
    for (int v = 0; v < nv; ++v) {
      store(a.right_scratch + v * kLanes, rcost[v]);
      store(a.right_scratch + ul + v * kLanes, rindex[v]);
    }
    for (int e = 0; e < lanes; ++e) emit_right(x_last - a.d_min - e, a.right_scratch[e], a.right_scratch[ul + e]);
  }
}

[[gnu::always_inline]] inline void kernel_row(const CorrelatorRow& a) {
  const int w = a.width;
  const int r = a.radius;
  const int lanes = a.lanes;
  const int nv = lanes / kLanes;
  const std::ptrdiff_t uw = w;
  const std::ptrdiff_t ul = lanes;
  const std::ptrdiff_t ms = a.mirror_stride;
  std::uint16_t* const cs = a.column_sums;
  const std::uint8_t* const left = a.left;
  const std::uint8_t* const mirror = a.right_mirror;
  const int y = a.y;

  // 1. Column sums Σ_{|dy| ≤ r} |L(y+dy, x) − R(y+dy, x − d)| for every x and disparity lane.
  if (a.first) {
    for (int x = 0; x < w; ++x) {
      const std::ptrdiff_t base = (w - 1 - x) + a.d_min;
      for (int v = 0; v < nv; ++v) {
        Vec acc = splat(0);
        for (int yy = y - r; yy <= y + r; ++yy) {
          const Vec lv = splat(left[yy * uw + x]);
          const Vec rv = load_u8(mirror + yy * ms + base + v * kLanes);
          acc = add(acc, absdiff(lv, rv));
        }
        store(cs + x * ul + v * kLanes, acc);
      }
    }
  } else {
    const std::ptrdiff_t yn = y + r;
    const std::ptrdiff_t yo = y - r - 1;
    for (int x = 0; x < w; ++x) {
      const std::ptrdiff_t base = (w - 1 - x) + a.d_min;
      const Vec ln = splat(left[yn * uw + x]);
      const Vec lo = splat(left[yo * uw + x]);
      const std::uint8_t* const rn = mirror + yn * ms + base;
      const std::uint8_t* const ro = mirror + yo * ms + base;
      std::uint16_t* const c = cs + x * ul;
      for (int v = 0; v < nv; ++v) {
        const Vec entering = absdiff(ln, load_u8(rn + v * kLanes));
        const Vec leaving = absdiff(lo, load_u8(ro + v * kLanes));
        store(c + v * kLanes, sub(add(load(c + v * kLanes), entering), leaving));
      }
    }
  }

  // 2. and 3. The window sums slide along x, with the right eye's window (slide_row).
  switch (nv) {
    case 1: slide_row<1>(a, nv); break;
    case 2: slide_row<2>(a, nv); break;
    case 3: slide_row<3>(a, nv); break;
    case 4: slide_row<4>(a, nv); break;
    default: slide_row<0>(a, nv); break;
  }
}
