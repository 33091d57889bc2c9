// mer/kernel/guards.hpp — the kernel's numeric predicates, written once over a number domain.
//
// Each guard is a template over a domain `D` that supplies the number and boolean types and the
// few operations whose spelling differs between plain C++ and an SMT solver (absolute value,
// unsigned comparison, literals, if-then-else). `Concrete` below is the flight instantiation
// (double, std::uint32_t, bool); proofs/ instantiates the same templates with z3::expr, so the
// formula Z3 proves is built from this very source.
//
// Rules every guard follows:
//   * it says "ok" only through a comparison that is false on NaN (x <= lim, never !(x > lim)),
//     so a NaN or infinite input can never make a check pass;
//   * no branches on numbers, only D::ite, so the symbolic instantiation sees every path;
//   * time is modular: elapsed = now - start in unsigned arithmetic, never now < start + t.
//
//   bool ok = tilt_ok<Concrete>(q.w, q.x, q.y, q.z, limits.cos_tilt_limit);
#pragma once

#include <cmath>
#include <cstdint>

#include "mer/kernel/detail/mutant.hpp"

namespace mer::kernel {

// The flight instantiation.
struct Concrete {
  using Real = double;
  using Word = std::uint32_t;
  using Bool = bool;
  [[nodiscard]] static Real lit(double v) noexcept { return v; }
  [[nodiscard]] static Word word(std::uint32_t v) noexcept { return v; }
  [[nodiscard]] static Real abs(Real v) noexcept { return std::fabs(v); }
  [[nodiscard]] static Bool uge(Word a, Word b) noexcept { return a >= b; }
  [[nodiscard]] static Bool ult(Word a, Word b) noexcept { return a < b; }
  [[nodiscard]] static Bool ule(Word a, Word b) noexcept { return a <= b; }
  [[nodiscard]] static Bool ite(Bool c, Bool a, Bool b) noexcept { return c ? a : b; }
  [[nodiscard]] static Word sub(Word a, Word b) noexcept { return a - b; }
};

// A finite double: x - x is 0 for finite x and NaN for ±inf and NaN.
template <class D>
[[nodiscard]] typename D::Bool finite(typename D::Real x) {
  // x - x is 0 for finite x and NaN for ±inf and NaN: the branch-free finiteness test that also
  // works for z3::expr. NOLINTNEXTLINE(misc-redundant-expression): deliberate, see above.
  return (x - x) == D::lit(0.0);
}

// ---- attitude -------------------------------------------------------------------------------
//
// For a quaternion q = (w, x, y, z) of any non-zero norm n = w²+x²+y²+z², the rotation it
// represents has R33 = (w² - x² - y² + z²) / n, which is cos(tilt) of the body z axis against
// the site z axis. Tilt within the limit ⇔ cos(tilt) >= cos(limit) ⇔ (w²-x²-y²+z²) >= c·n.
// Dividing nothing keeps the guard exact for non-unit quaternions and free of sqrt/acos. The
// guard also demands 0 < n < ∞ itself: an infinite or zero quaternion would otherwise satisfy
// the inequality trivially (∞ ≥ c·∞, 0 ≥ c·0).

template <class D>
[[nodiscard]] typename D::Bool attitude_trusted(typename D::Real w, typename D::Real x, typename D::Real y,
                                  typename D::Real z, typename D::Real norm_tol) {
  const typename D::Real n = w * w + x * x + y * y + z * z;
  return D::abs(n - D::lit(1.0)) <= norm_tol;
}

template <class D>
[[nodiscard]] typename D::Bool tilt_ok(typename D::Real w, typename D::Real x, typename D::Real y,
                         typename D::Real z, typename D::Real cos_limit) {
  const typename D::Real n = w * w + x * x + y * y + z * z;
  const typename D::Real r33n = w * w - x * x - y * y + z * z;
#if MER_MUTANT(1)  // mutant 1: the naive guard — NaN and ∞ slip through
  return !(r33n < cos_limit * n);
#elif MER_MUTANT(22)  // mutant 22: a tilt exactly at the limit counts as beyond it
  return finite<D>(n) && (n > D::lit(0.0)) && (r33n > cos_limit * n);
#else
  return finite<D>(n) && (n > D::lit(0.0)) && (r33n >= cos_limit * n);
#endif
}

// North component (site +x) of the body z axis, times n: R13·n = 2(xz + wy). Northerly tilt
// ok ⇔ asin(R13) >= min ⇔ R13 >= sin(min).
template <class D>
[[nodiscard]] typename D::Bool north_ok(typename D::Real w, typename D::Real x, typename D::Real y,
                          typename D::Real z, typename D::Real sin_min) {
  const typename D::Real n = w * w + x * x + y * y + z * z;
  const typename D::Real r13n = D::lit(2.0) * (x * z + w * y);
  return finite<D>(n) && (n > D::lit(0.0)) && (r13n >= sin_min * n);
}

// ---- suspension and motors ------------------------------------------------------------------

template <class D>
[[nodiscard]] typename D::Bool suspension_ok(typename D::Real rocker, typename D::Real bogie_left,
                               typename D::Real bogie_right, typename D::Real rocker_limit,
                               typename D::Real bogie_limit) {
  return (D::abs(rocker) <= rocker_limit) && (D::abs(bogie_left) <= bogie_limit) &&
         (D::abs(bogie_right) <= bogie_limit);
}

template <class D>
[[nodiscard]] typename D::Bool current_ok(typename D::Real current, typename D::Real limit) {
  return D::abs(current) <= limit;
}

// ---- time -----------------------------------------------------------------------------------
//
// Wrap-safe: correct whenever the true elapsed time is below 2^32 ms, wherever the counter is.
// A clock that steps backwards yields a huge elapsed value and so times out: the safe side.

template <class D>
[[nodiscard]] typename D::Bool timed_out(typename D::Word now, typename D::Word start, typename D::Word timeout) {
#if MER_MUTANT(5)  // mutant 5: off by one — times out one millisecond late
  return D::ult(timeout, D::sub(now, start));
#else
  return D::uge(D::sub(now, start), timeout);
#endif
}

// Time-of-day window [start, limit) that may cross local midnight; all values in [0, sol).
// start == limit is an empty window (the limit is reached at once).
template <class D>
[[nodiscard]] typename D::Bool tod_in_window(typename D::Word now, typename D::Word start,
                               typename D::Word limit) {
  const typename D::Bool same_sol = D::ule(start, limit);
  const typename D::Bool in_same = D::ule(start, now) && D::ult(now, limit);
  const typename D::Bool in_cross = D::ule(start, now) || D::ult(now, limit);
#if MER_MUTANT(10)  // mutant 10: forgets windows that cross midnight
  static_cast<void>(same_sol);
  static_cast<void>(in_cross);
  return in_same;
#else
  return D::ite(same_sol, in_same, in_cross);
#endif
}

// ---- primitive envelope ---------------------------------------------------------------------

template <class D>
[[nodiscard]] typename D::Bool arc_in_envelope(typename D::Real curvature, typename D::Real length,
                                 typename D::Real max_curvature, typename D::Real max_length) {
  return (D::abs(curvature) <= max_curvature) && (D::abs(length) <= max_length);
}

template <class D>
[[nodiscard]] typename D::Bool turn_in_envelope(typename D::Real turn, typename D::Real max_turn) {
  return D::abs(turn) <= max_turn;
}


}  // namespace mer::kernel
