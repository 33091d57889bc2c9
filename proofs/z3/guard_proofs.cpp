// proofs/z3/guard_proofs.cpp — proves the kernel's numeric guards (kernel/.../guards.hpp) with Z3.
//
// Every guard is instantiated from the one template source with four domains:
//   Concrete  (kernel)        double / uint32_t / bool: what flies; used here to replay models;
//   Symbolic  (symbolic.hpp)  Z3 binary64 (RNE) and 32-bit bit-vectors: bit-exact formulas;
//   Classes   (symbolic.hpp)  IEEE classes (NaN, ±inf, ±0, ±finite) over proved operation
//                             tables: the special-value facts;
//   Rounded   (symbolic.hpp)  reals + the binary64 rounding-error model: error bounds.
// and each claim is stated independently of the guard (in IEEE predicates, exact real
// arithmetic, or 64-bit time), negated, and handed to Z3: unsat = proved for every input. See
// README.md for exactly what each line establishes and under which assumptions.
//
//   guard_proofs --dump-dir build/z3/proofs/z3/smt2 --cvc5 /usr/bin/cvc5
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "mer/kernel/guards.hpp"
#include "mer/kernel/params.hpp"
#include "mer/kernel/types.hpp"
#include "runner.hpp"
#include "symbolic.hpp"

namespace {

using mer::kernel::Concrete;
using mer::proofs::ctx;
using mer::proofs::Expect;
using mer::proofs::fp_var;
using mer::proofs::is_finite;
using mer::proofs::Query;
using mer::proofs::real_abs;
using mer::proofs::Rounded;
using mer::proofs::RReal;
using mer::proofs::Runner;
using mer::proofs::SBool;
using mer::proofs::Spec;
using mer::proofs::SReal;
using mer::proofs::SWord;
using mer::proofs::Symbolic;
using mer::proofs::Theory;
using mer::proofs::word_var;
namespace mk = mer::kernel;
namespace mp = mer::proofs;

constexpr std::uint64_t kTwo32 = std::uint64_t{1} << 32;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- decoding models -----------------------------------------------------------------------

double fp_value(const z3::model& m, const SReal& x) {
  const z3::expr v = m.eval(x.e, true);
  if (m.eval(v.mk_is_nan(), true).is_true()) return kNaN;
  const z3::expr bits = m.eval(v.mk_to_ieee_bv(), true).simplify();
  const std::uint64_t b = bits.get_numeral_uint64();
  double d = 0.0;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

std::uint64_t bv_value(const z3::model& m, const z3::expr& x) {
  return m.eval(x, true).get_numeral_uint64();
}

std::uint32_t word_value(const z3::model& m, const SWord& x) {
  return static_cast<std::uint32_t>(bv_value(m, x.e));
}

bool bool_value(const z3::model& m, const SBool& b) { return m.eval(b.e, true).is_true(); }

double real_value(const z3::model& m, const z3::expr& r) {
  return std::strtod(m.eval(r, true).get_decimal_string(25).c_str(), nullptr);
}

std::string show(double d) {
  std::ostringstream s;
  s << std::setprecision(17) << d;
  if (std::isfinite(d)) {
    char hex[64];
    std::snprintf(hex, sizeof hex, " (%a)", d);
    s << hex;
  }
  return s.str();
}

// Prints each named input and both verdicts; true when they agree.
bool report(std::ostream& out, const std::vector<std::pair<std::string, std::string>>& inputs,
            bool symbolic, bool concrete, const std::string& what) {
  for (const auto& [name, value] : inputs) out << "      " << name << " = " << value << "\n";
  out << "      replay " << what << ": z3 model says " << (symbolic ? "true" : "false")
      << ", compiled Concrete says " << (concrete ? "true" : "false")
      << (symbolic == concrete ? "  (agree)" : "  (MISMATCH)") << "\n";
  return symbolic == concrete;
}

z3::expr all_of(const std::vector<z3::expr>& v) {
  z3::expr r = ctx().bool_val(true);
  for (const z3::expr& e : v) r = r && e;
  return r;
}

// ---- the terms of n = w² + x² + y² + z² --------------------------------------------------------
//
// Built exactly as guards.hpp writes them (C++ evaluates w*w + x*x + y*y + z*z as
// ((w*w + x*x) + y*y) + z*z), plus n - 1 (attitude_trusted) and n - n (finite(n) in tilt/north).
// The same template is instantiated with Symbolic (the finiteness lemma) and Rounded (the error
// proofs), so both speak of the same operations.

template <class D>
struct NormTerms {
  typename D::Real sq_w, sq_x, sq_y, sq_z, s1, s2, n, n_minus_1, n_minus_n;
  std::vector<typename D::Real> all() const {
    return {sq_w, sq_x, sq_y, sq_z, s1, s2, n, n_minus_1, n_minus_n};
  }
};

template <class D>
NormTerms<D> norm_terms(const typename D::Real& w, const typename D::Real& x,
                        const typename D::Real& y, const typename D::Real& z) {
  const typename D::Real sq_w = w * w, sq_x = x * x, sq_y = y * y, sq_z = z * z;
  const typename D::Real s1 = sq_w + sq_x;
  const typename D::Real s2 = s1 + sq_y;
  const typename D::Real n = s2 + sq_z;
  return {sq_w, sq_x, sq_y, sq_z, s1, s2, n, n - D::lit(1.0), n - n};
}

// ---- naive guards (demonstrations: what the kernel must not do) ------------------------------

template <class D>
typename D::Bool naive_timed_out(typename D::Word now, typename D::Word start,
                                 typename D::Word timeout) {
  return now >= start + timeout;  // wraps when start + timeout passes 2^32
}

// tilt_ok as guards.hpp first had it, before `finite(n) && n > 0`: ∞ >= c·∞ and 0 >= c·0 pass.
template <class D>
typename D::Bool unguarded_tilt_ok(typename D::Real w, typename D::Real x, typename D::Real y,
                                   typename D::Real z, typename D::Real cos_limit) {
  const typename D::Real n = w * w + x * x + y * y + z * z;
  const typename D::Real r33n = w * w - x * x - y * y + z * z;
  return r33n >= cos_limit * n;
}

// The NaN-unsafe spelling of a limit check: !(x > lim) is true for NaN.
template <class D>
typename D::Bool naive_current_ok(typename D::Real current, typename D::Real limit) {
  return !(D::abs(current) > limit);
}

template <class D>
typename D::Bool naive_tod_in_window(typename D::Word now, typename D::Word start,
                                     typename D::Word limit) {
  return D::ule(start, now) && D::ult(now, limit);  // forgets the window crossing midnight
}

// ---- parameter ranges (from the kernel's own table) ------------------------------------------

struct Range {
  double lo, hi;
};

Range param_range(const char* name) {
  const mk::ParamDesc* d = mk::KernelParams::find(name);
  if (d == nullptr) {
    std::cerr << "guard_proofs: kernel parameter " << name << " not found\n";
    std::exit(2);
  }
  return {d->min, d->max};
}

// ---- lemmas about real multiplication ----------------------------------------------------------
//
// The error proofs stay linear by naming each product of two variables (RoundingModel::product);
// these are the only facts they use about those names, each proved here for all reals. The same
// functions build the lemma (on real products) and its instances (on product variables).

z3::expr lemma_square(const z3::expr& aa) { return aa >= 0; }  // aa = a·a

// 2|a·b| <= a·a + b·b, as two polynomial inequalities (cvc5 proves this form, not the |.| one).
z3::expr lemma_amgm(const z3::expr& ab, const z3::expr& aa, const z3::expr& bb) {
  return aa + bb - 2 * ab >= 0 && aa + bb + 2 * ab >= 0;  // ab = a·b, aa = a·a, bb = b·b
}

// For |c| <= 1, ca = c·a, cb = c·b: |ca - cb| <= |a - b|, |ca| <= |a|, |cb| <= |b|.
z3::expr lemma_scale(const z3::expr& ca, const z3::expr& cb, const z3::expr& a, const z3::expr& b) {
  return real_abs(ca - cb) <= real_abs(a - b) && real_abs(ca) <= real_abs(a) &&
         real_abs(cb) <= real_abs(b);
}

void prove_lemmas(Runner& run) {
  const z3::expr a = ctx().real_const("a"), b = ctx().real_const("b"), c = ctx().real_const("c");
  run.prove({"lemma.square_nonneg", "for all reals a: a*a >= 0", Expect::holds, Theory::nra, true},
            {Query{"", {!lemma_square(a * a)}, nullptr}});
  // From lemma.square_nonneg on a - b and a + b: the solvers' polynomial normal forms turn
  // (a-b)(a-b) into a*a - 2ab + b*b, after which it is linear (cvc5 finds no proof without them).
  run.prove(
      {"lemma.amgm", "for all reals a, b: 2|a*b| <= a*a + b*b  [by square_nonneg on a-b, a+b]",
       Expect::holds, Theory::nra, true},
      {Query{"",
             {lemma_square((a - b) * (a - b)), lemma_square((a + b) * (a + b)),
              !lemma_amgm(a * b, a * a, b * b)},
             nullptr}});
  run.prove(
      {"lemma.scale", "for all reals a, b, c with |c| <= 1: |ca - cb| <= |a - b|, |ca| <= |a|",
       Expect::holds, Theory::nra, true},
      {Query{"", {c >= -1, c <= 1, !lemma_scale(c * a, c * b, a, b)}, nullptr}});
}

// ---- IEEE class tables ------------------------------------------------------------------------
//
// Each table of symbolic.hpp's class abstraction, proved for all binary64 operands (bit-exact,
// RNE). The guard-level special-value proofs below use nothing else about the operations.

z3::expr class_in(const z3::expr& code, const std::vector<mp::FpClass>& set) {
  z3::expr r = ctx().bool_val(false);
  for (mp::FpClass k : set) r = r || code == mp::class_code(k);
  return r;
}

mp::FpClass class_value(const z3::model& m, const z3::expr& code) {
  return static_cast<mp::FpClass>(bv_value(m, code));
}

void prove_ieee_tables(Runner& run) {
  using mp::ClassCmp;
  using mp::ClassOp;
  using mp::FpClass;
  const SReal a = fp_var("a"), b = fp_var("b");
  const z3::expr ca = mp::class_of(a), cb = mp::class_of(b);
  struct Arith {
    const char* name;
    const char* text;
    ClassOp op;
    SReal r;
    double (*concrete)(double, double);
  };
  const std::vector<Arith> ariths = {
      {"ieee.add_table", "a + b", ClassOp::add, a + b, [](double x, double y) { return x + y; }},
      {"ieee.sub_table", "a - b", ClassOp::sub, a - b, [](double x, double y) { return x - y; }},
      {"ieee.mul_table", "a * b", ClassOp::mul, a * b, [](double x, double y) { return x * y; }},
      {"ieee.sub_self_table", "a - a", ClassOp::sub_self, a - a,
       [](double x, double) { return x - x; }},
      {"ieee.mul_self_table", "a * a", ClassOp::mul_self, a * a,
       [](double x, double) { return x * x; }},
      {"ieee.abs_table", "fabs(a)", ClassOp::abs, Symbolic::abs(a),
       [](double x, double) { return std::fabs(x); }},
  };
  for (const Arith& t : ariths) {
    const bool unary =
        t.op == ClassOp::sub_self || t.op == ClassOp::mul_self || t.op == ClassOp::abs;
    const SReal r = t.r;
    const auto concrete = t.concrete;
    auto replay = [a, b, r, concrete, unary](const z3::model& m, std::ostream& out) {
      const double x = fp_value(m, a), y = unary ? x : fp_value(m, b);
      const double zr = fp_value(m, r), cr = concrete(x, y);
      out << "      a = " << show(x) << " [" << mp::name(mp::class_of(x)) << "]";
      if (!unary) out << ", b = " << show(y) << " [" << mp::name(mp::class_of(y)) << "]";
      out << "\n      result: z3 " << show(zr) << " [" << mp::name(mp::class_of(zr))
          << "], compiled double " << show(cr) << " [" << mp::name(mp::class_of(cr)) << "]\n";
      return mp::class_of(zr) == mp::class_of(cr) &&
             (std::isnan(zr) ? std::isnan(cr) : std::memcmp(&zr, &cr, sizeof zr) == 0);
    };
    // One query per class of a (a row of the table): six small problems solve faster than one.
    std::vector<Query> rows;
    for (unsigned i = 0; i < mp::kFpClasses; ++i) {
      const auto fi = static_cast<FpClass>(i);
      std::vector<z3::expr> row;
      for (unsigned j = 0; j < (unary ? 1U : mp::kFpClasses); ++j) {
        const auto fj = static_cast<FpClass>(j);
        const z3::expr when = unary ? ctx().bool_val(true) : cb == mp::class_code(fj);
        row.push_back(
            z3::implies(when, class_in(mp::class_of(t.r), mp::class_table(t.op, fi, fj))));
      }
      const std::string tag = std::string("a_") + mp::short_name(fi);
      rows.push_back(Query{unary ? "" : tag, {ca == mp::class_code(fi), !all_of(row)}, replay});
      if (unary) rows.back().tag = tag;
    }
    run.prove({t.name,
               std::string("for all binary64 operands: class(") + t.text +
                   ") is in the abstraction's table",
               Expect::holds, Theory::fp, true},
              rows);
  }
  struct Cmp {
    const char* name;
    const char* text;
    ClassCmp cmp;
    SBool r;
    bool (*concrete)(double, double);
  };
  const std::vector<Cmp> cmps = {
      {"ieee.lt_table", "a < b", ClassCmp::lt, a < b, [](double x, double y) { return x < y; }},
      {"ieee.le_table", "a <= b", ClassCmp::le, a <= b, [](double x, double y) { return x <= y; }},
      {"ieee.gt_table", "a > b", ClassCmp::gt, a > b, [](double x, double y) { return x > y; }},
      {"ieee.ge_table", "a >= b", ClassCmp::ge, a >= b, [](double x, double y) { return x >= y; }},
      {"ieee.eq_table", "a == b", ClassCmp::eq, a == b, [](double x, double y) { return x == y; }},
  };
  for (const Cmp& t : cmps) {
    std::vector<z3::expr> rows;
    for (unsigned i = 0; i < mp::kFpClasses; ++i) {
      for (unsigned j = 0; j < mp::kFpClasses; ++j) {
        const auto fi = static_cast<FpClass>(i), fj = static_cast<FpClass>(j);
        const std::array<bool, 2> allowed = mp::compare_table(t.cmp, fi, fj);
        if (allowed[0] && allowed[1]) continue;
        rows.push_back(z3::implies(ca == mp::class_code(fi) && cb == mp::class_code(fj),
                                   allowed[1] ? t.r.e : !t.r.e));
      }
    }
    const SBool r = t.r;
    const auto concrete = t.concrete;
    auto replay = [a, b, r, concrete](const z3::model& m, std::ostream& out) {
      const double x = fp_value(m, a), y = fp_value(m, b);
      return report(out, {{"a", show(x)}, {"b", show(y)}}, bool_value(m, r), concrete(x, y),
                    "comparison");
    };
    run.prove(
        {t.name,
         std::string("for all binary64 operands: (") + t.text + ") is in the abstraction's table",
         Expect::holds, Theory::fp, true},
        {Query{"", {!all_of(rows)}, replay}});
  }
}

// ---- attitude: NaN, finiteness (over IEEE classes) ----------------------------------------------

struct CQuat {
  mp::CReal w, x, y, z;
  explicit CQuat(mp::ClassModel& m)
      : w(m.input("w")), x(m.input("x")), y(m.input("y")), z(m.input("z")) {}
  z3::expr finite() const {
    return mp::is_finite_class(w.c) && mp::is_finite_class(x.c) && mp::is_finite_class(y.c) &&
           mp::is_finite_class(z.c);
  }
};

double representative(mp::FpClass c) {
  switch (c) {
    case mp::FpClass::nan: return kNaN;
    case mp::FpClass::pinf: return std::numeric_limits<double>::infinity();
    case mp::FpClass::ninf: return -std::numeric_limits<double>::infinity();
    case mp::FpClass::zero: return 0.0;
    case mp::FpClass::pos: return 0.5;
    case mp::FpClass::neg: return -0.5;
  }
  return kNaN;
}

using AttCon = bool (*)(double, double, double, double, double);

// On sat the model gives classes, not values: print them and try one representative of each.
// With `confirm`, the representatives must reproduce the abstract verdict in Concrete.
std::function<bool(const z3::model&, std::ostream&)> class_replay(const CQuat& q,
                                                                  const mp::CReal& limit,
                                                                  const SBool& ok, AttCon con,
                                                                  bool confirm = false) {
  return [q, limit, ok, con, confirm](const z3::model& m, std::ostream& out) {
    const std::vector<std::pair<const char*, const mp::CReal*>> in = {
        {"w", &q.w}, {"x", &q.x}, {"y", &q.y}, {"z", &q.z}, {"limit", &limit}};
    double v[5];
    for (std::size_t i = 0; i < in.size(); ++i) {
      const mp::FpClass c = class_value(m, in[i].second->c);
      v[i] = representative(c);
      out << "      class(" << in[i].first << ") = " << mp::name(c) << "\n";
    }
    const bool concrete = con(v[0], v[1], v[2], v[3], v[4]);
    out << "      replayed on representatives (";
    for (std::size_t i = 0; i < in.size(); ++i) out << (i ? ", " : "") << show(v[i]);
    out << "): compiled Concrete says " << (concrete ? "true" : "false") << ", class model says "
        << (bool_value(m, ok) ? "true" : "false") << "\n";
    return !confirm || concrete == bool_value(m, ok);
  };
}

void prove_attitude_finiteness(Runner& run) {
  struct Guard {
    const char* name;
    const char* limit;
    SBool (*sym)(mp::CReal, mp::CReal, mp::CReal, mp::CReal, mp::CReal);
    AttCon con;
  };
  const std::vector<Guard> guards = {
      {"attitude_trusted", "tol",
       [](mp::CReal w, mp::CReal x, mp::CReal y, mp::CReal z, mp::CReal l) {
         return mk::attitude_trusted<mp::Classes>(w, x, y, z, l);
       },
       [](double w, double x, double y, double z, double l) {
         return mk::attitude_trusted<Concrete>(w, x, y, z, l);
       }},
      {"tilt_ok", "cos_limit",
       [](mp::CReal w, mp::CReal x, mp::CReal y, mp::CReal z, mp::CReal l) {
         return mk::tilt_ok<mp::Classes>(w, x, y, z, l);
       },
       [](double w, double x, double y, double z, double l) {
         return mk::tilt_ok<Concrete>(w, x, y, z, l);
       }},
      {"north_ok", "sin_min",
       [](mp::CReal w, mp::CReal x, mp::CReal y, mp::CReal z, mp::CReal l) {
         return mk::north_ok<mp::Classes>(w, x, y, z, l);
       },
       [](double w, double x, double y, double z, double l) {
         return mk::north_ok<Concrete>(w, x, y, z, l);
       }},
  };
  for (const Guard& g : guards) {
    // NaN in any argument => not ok; the other arguments of any class.
    {
      mp::ClassModel m;
      const mp::ClassModel::Scope scope(m);
      const CQuat q(m);
      const mp::CReal lim = m.input(g.limit);
      const SBool ok = g.sym(q.w, q.x, q.y, q.z, lim);
      std::vector<Query> cases;
      const std::vector<std::pair<std::string, mp::CReal>> args = {
          {"w", q.w}, {"x", q.x}, {"y", q.y}, {"z", q.z}, {g.limit, lim}};
      for (const auto& [arg, c] : args) {
        cases.push_back(Query{arg + "_nan",
                              {m.hypotheses(), ok.e, c.c == mp::class_code(mp::FpClass::nan)},
                              class_replay(q, lim, ok, g.con)});
      }
      run.prove({std::string(g.name) + ".nan",
                 "any argument NaN (others: any binary64) => false  [over ieee.* tables]",
                 Expect::holds, Theory::bv, true},
                cases);
    }
    // ok => the quaternion is finite. For attitude_trusted also every term of n, n - 1 and n - n:
    // the premise that makes the error proofs' rounding constraints facts.
    {
      mp::ClassModel m;
      const mp::ClassModel::Scope scope(m);
      const CQuat q(m);
      const mp::CReal lim = m.input(g.limit);
      const SBool ok = g.sym(q.w, q.x, q.y, q.z, lim);
      std::vector<z3::expr> facts{m.hypotheses(), ok.e};
      z3::expr claim = q.finite();
      std::string text = std::string(g.limit) + " any binary64: ok => w, x, y, z finite";
      if (std::string(g.name) == "attitude_trusted") {
        // The same norm_terms template as the error proofs use (there it is checked to rebuild the
        // guard's own terms), so this speaks of the operations those proofs constrain.
        const NormTerms<mp::Classes> terms = norm_terms<mp::Classes>(q.w, q.x, q.y, q.z);
        for (const mp::CReal& t : terms.all()) claim = claim && mp::is_finite_class(t.c);
        facts = {m.hypotheses(), ok.e, lim.c == mp::class_code(mp::FpClass::pos)};
        text = "tol any positive finite (so the range [" +
               show(param_range("attitude_norm_tolerance").lo) + ", " +
               show(param_range("attitude_norm_tolerance").hi) +
               "]): trusted => w,x,y,z and w²..z², partial sums, n, n-1, n-n finite";
      }
      facts.push_back(!claim);
      run.prove({std::string(g.name) + ".finite", text + "  [over ieee.* tables]", Expect::holds,
                 Theory::bv, true},
                {Query{"", facts, class_replay(q, lim, ok, g.con)}});
    }
  }
}

// ---- attitude: the real-valued requirement, through the rounding-error model -------------------
//
// Claim (tilt): for every binary64 q = (w, x, y, z), c in [-1, 1] and tol in the parameter range,
//   attitude_trusted(q, tol) && tilt_ok(q, c)  =>  R >= (c - k·u)·S   exactly, where
//   R = w²-x²-y²+z², S = w²+x²+y²+z² (so R/S = cos of the true tilt of the rotation q denotes).
// Premises used: attitude_trusted.finite (every operation of n, n-1, n-n has a finite binary64
// result, so its rounding constraint is a fact); lemma.square_nonneg and lemma.scale instances.
// The query also demands no overflow in the remaining operations (r33n's, c*n): for those the
// rounding constraints are justified by that very conclusion (a first overflowing operation would
// already contradict it, since nothing before it depends on it).

struct RQuat {
  RReal w = mp::real_var("w"), x = mp::real_var("x"), y = mp::real_var("y"), z = mp::real_var("z");
};

std::vector<z3::expr> model_premises(mp::RoundingModel& m, const RQuat& q, const RReal& limit,
                                     const RReal& tol, const NormTerms<Rounded>& terms,
                                     Range tol_range) {
  std::vector<z3::expr> f;
  f.push_back(limit.e >= -1 && limit.e <= 1);
  f.push_back(mp::exact_real(tol_range.lo) <= tol.e && tol.e <= mp::exact_real(tol_range.hi));
  // finite doubles: |v| <= DBL_MAX (inputs; the terms attitude_trusted.finite shows finite)
  std::vector<z3::expr> finite_values{q.w.e, q.x.e, q.y.e, q.z.e};
  for (const RReal& t : terms.all()) finite_values.push_back(t.e);
  for (const z3::expr& v : finite_values) f.push_back(real_abs(v) <= mp::dbl_max());
  for (const mp::RoundingModel::Product& p : m.products()) {
    if (z3::eq(p.a, p.b)) f.push_back(lemma_square(p.p));  // lemma.square_nonneg
  }
  f.push_back(m.hypotheses());
  return f;
}

void prove_attitude_bounds(Runner& run) {
  const Range tol_range = param_range("attitude_norm_tolerance");
  auto eps_text = [](unsigned k) {
    std::ostringstream s;
    s << k << "u = " << k << "·2^-53 ≈ " << std::setprecision(3)
      << std::ldexp(static_cast<double>(k), -53);
    return s.str();
  };

  // -- tilt --
  if (run.selected("tilt.cos_bound")) {
    const unsigned k = run.options().tilt_k;
    const z3::expr eps = mp::unit_roundoff(k);
    mp::RoundingModel m;
    const mp::RoundingModel::Scope scope(m);
    const RQuat q;
    const RReal c = mp::real_var("cos_limit"), tol = mp::real_var("tol");
    const SBool trusted = mk::attitude_trusted<Rounded>(q.w, q.x, q.y, q.z, tol);
    const SBool ok = mk::tilt_ok<Rounded>(q.w, q.x, q.y, q.z, c);
    const std::size_t ops = m.ops().size();
    const NormTerms<Rounded> terms = norm_terms<Rounded>(q.w, q.x, q.y, q.z);
    if (m.ops().size() != ops) run.internal_error("norm_terms<Rounded> are not the guard's terms");
    const z3::expr pw = m.product(q.w.e, q.w.e), px = m.product(q.x.e, q.x.e),
                   py = m.product(q.y.e, q.y.e), pz = m.product(q.z.e, q.z.e);
    const z3::expr S = pw + px + py + pz, R = pw - px - py + pz;
    const z3::expr cS = m.product(c.e, S);          // c·S, the requirement's product
    const z3::expr cn = m.product(c.e, terms.n.e);  // c·n, the guard's product (already named)
    std::vector<z3::expr> f = model_premises(m, q, c, tol, terms, tol_range);
    f.push_back(lemma_scale(cS, cn, S, terms.n.e));  // lemma.scale with a = S, b = n
    f.push_back(trusted.e);
    std::vector<z3::expr> known;
    for (const RReal& t : terms.all()) known.push_back(t.e);
    f.push_back(!(m.no_overflow(known) && z3::implies(ok.e, R >= cS - eps * S)));
    auto replay = [q, c, tol, ok, trusted](const z3::model& mod, std::ostream& out) {
      const double w = real_value(mod, q.w.e), x = real_value(mod, q.x.e),
                   y = real_value(mod, q.y.e), z = real_value(mod, q.z.e),
                   cl = real_value(mod, c.e), t = real_value(mod, tol.e);
      out << "      (a model of the error bounds, not necessarily a binary64 trace; replaying the"
             " nearest doubles)\n";
      const bool con =
          mk::attitude_trusted<Concrete>(w, x, y, z, t) && mk::tilt_ok<Concrete>(w, x, y, z, cl);
      report(out,
             {{"w", show(w)},
              {"x", show(x)},
              {"y", show(y)},
              {"z", show(z)},
              {"cos_limit", show(cl)},
              {"tol", show(t)}},
             bool_value(mod, trusted) && bool_value(mod, ok), con, "trusted && tilt_ok");
      return true;
    };
    run.prove({"tilt.cos_bound",
               "trusted && tilt_ok => w²-x²-y²+z² >= (c - " + eps_text(k) +
                   ")·(w²+x²+y²+z²) exactly, c in [-1,1]; no overflow",
               Expect::holds, Theory::lra, true},
              {Query{"", f, replay, {ok.e}}});
  }

  // -- north --
  if (run.selected("north.sin_bound")) {
    const unsigned k = run.options().north_k;
    const z3::expr eps = mp::unit_roundoff(k);
    mp::RoundingModel m;
    const mp::RoundingModel::Scope scope(m);
    const RQuat q;
    const RReal s = mp::real_var("sin_min"), tol = mp::real_var("tol");
    const SBool trusted = mk::attitude_trusted<Rounded>(q.w, q.x, q.y, q.z, tol);
    const SBool ok = mk::north_ok<Rounded>(q.w, q.x, q.y, q.z, s);
    const std::size_t ops = m.ops().size();
    const NormTerms<Rounded> terms = norm_terms<Rounded>(q.w, q.x, q.y, q.z);
    if (m.ops().size() != ops) run.internal_error("norm_terms<Rounded> are not the guard's terms");
    const z3::expr pw = m.product(q.w.e, q.w.e), px = m.product(q.x.e, q.x.e),
                   py = m.product(q.y.e, q.y.e), pz = m.product(q.z.e, q.z.e);
    const z3::expr pxz = m.product(q.x.e, q.z.e), pwy = m.product(q.w.e, q.y.e);
    const z3::expr S = pw + px + py + pz, R13 = 2 * (pxz + pwy);
    const z3::expr sS = m.product(s.e, S);
    const z3::expr sn = m.product(s.e, terms.n.e);
    std::vector<z3::expr> f = model_premises(m, q, s, tol, terms, tol_range);
    f.push_back(lemma_amgm(pxz, px, pz));  // lemma.amgm
    f.push_back(lemma_amgm(pwy, pw, py));
    f.push_back(lemma_scale(sS, sn, S, terms.n.e));
    f.push_back(trusted.e);
    std::vector<z3::expr> known;
    for (const RReal& t : terms.all()) known.push_back(t.e);
    f.push_back(!(m.no_overflow(known) && z3::implies(ok.e, R13 >= sS - eps * S)));
    auto replay = [q, s, tol, ok, trusted](const z3::model& mod, std::ostream& out) {
      const double w = real_value(mod, q.w.e), x = real_value(mod, q.x.e),
                   y = real_value(mod, q.y.e), z = real_value(mod, q.z.e),
                   sm = real_value(mod, s.e), t = real_value(mod, tol.e);
      out << "      (a model of the error bounds, not necessarily a binary64 trace; replaying the"
             " nearest doubles)\n";
      const bool con =
          mk::attitude_trusted<Concrete>(w, x, y, z, t) && mk::north_ok<Concrete>(w, x, y, z, sm);
      report(out,
             {{"w", show(w)},
              {"x", show(x)},
              {"y", show(y)},
              {"z", show(z)},
              {"sin_min", show(sm)},
              {"tol", show(t)}},
             bool_value(mod, trusted) && bool_value(mod, ok), con, "trusted && north_ok");
      return true;
    };
    run.prove({"north.sin_bound",
               "trusted && north_ok => 2(xz+wy) >= (s - " + eps_text(k) +
                   ")·(w²+x²+y²+z²) exactly, s in [-1,1]; no overflow",
               Expect::holds, Theory::lra, true},
              {Query{"", f, replay, {ok.e}}});
  }
}

// The guard before the `finite(n) && n > 0` fix, through the same class-level proof as
// tilt_ok.finite: an infinite quaternion passes. The class model is replayed on one representative
// value per class (NaN, ±inf, ±0, ±0.5) through the compiled Concrete guard, which must agree.
void unguarded_tilt_demo(Runner& run) {
  mp::ClassModel m;
  const mp::ClassModel::Scope scope(m);
  const CQuat q(m);
  const mp::CReal c = m.input("cos_limit");
  const SBool ok = unguarded_tilt_ok<mp::Classes>(q.w, q.x, q.y, q.z, c);
  const AttCon con = [](double w, double x, double y, double z, double l) {
    return unguarded_tilt_ok<Concrete>(w, x, y, z, l);
  };
  run.prove({"tilt_ok.unguarded_refuted",
             "tilt_ok without `finite(n) && n > 0`: ok => w, x, y, z finite  [over ieee.* tables]",
             Expect::refuted, Theory::bv, true},
            {Query{"", {m.hypotheses(), ok.e, !q.finite()}, class_replay(q, c, ok, con, true)}});
}

// tilt_ok without attitude_trusted: a subnormal quaternion whose squares round to 2^-1074 and 0
// passes, although its true tilt is far beyond any limit. The kernel never asks tilt_ok alone
// (TILT = !trusted || !tilt_ok), so this documents why the conjunction is the proved claim.
void tilt_alone_witness(Runner& run) {
  const double w = std::sqrt(0.75) * std::ldexp(1.0, -537);  // w² = 0.75·2^-1074 -> 2^-1074
  const double x = std::sqrt(0.45) * std::ldexp(1.0, -537);  // x² = 0.45·2^-1074 -> 0
  const double c = std::cos(45.0 * 3.14159265358979323846 / 180.0);  // widest tilt limit
  const bool ok = mk::tilt_ok<Concrete>(w, x, 0.0, 0.0, c);
  const bool trusted = mk::attitude_trusted<Concrete>(w, x, 0.0, 0.0, 1e-3);
  const z3::expr W = mp::exact_real(w), X = mp::exact_real(x);
  const z3::expr cos_tilt = ((W * W - X * X) / (W * W + X * X)).simplify();
  const double cos_value = std::strtod(cos_tilt.get_decimal_string(17).c_str(), nullptr);
  std::ostringstream d;
  d << "      w = " << show(w) << ", x = " << show(x) << ", y = z = 0, cos_limit = " << show(c)
    << "\n      Concrete: tilt_ok = " << (ok ? "true" : "false")
    << ", attitude_trusted(tol 1e-3) = " << (trusted ? "true" : "false")
    << "\n      exact cos(tilt) = (w²-x²)/(w²+x²) = " << cos_value << " (tilt "
    << std::acos(cos_value) * 180.0 / 3.14159265358979323846 << " deg) < cos_limit\n";
  const bool refuted = ok && !trusted && cos_value < c;
  run.note({"tilt_ok.alone_cos_bound",
            "tilt_ok alone (no attitude_trusted) => cos(tilt) >= c - eps: concrete witness",
            Expect::refuted, Theory::fp, false},
           refuted ? mp::Verdict::refuted : mp::Verdict::unknown, d.str());
}

// ---- suspension, currents, envelope: exact bounds --------------------------------------------
//
// Claim shape: limits finite (any finite binary64) and ok  =>  every input finite and
// -limit <= x <= limit. Stated with IEEE comparisons and negation, which are exact (IEEE 754-2008
// §5.11: comparisons are of the represented real values; negation only flips the sign), so this is
// the real-valued |x| <= limit, written without the guard's fabs. (fp.to_real would say the same
// but drives both solvers into nonlinear arithmetic: z3 answers unknown, cvc5 times out.)
// A NaN limit makes each false.

z3::expr exactly_within(const SReal& x, const SReal& limit) {
  return is_finite(x) && (-limit.e) <= x.e && x.e <= limit.e;
}

void prove_exact_bounds(Runner& run) {
  {
    const SReal r = fp_var("rocker"), bl = fp_var("bogie_left"), br = fp_var("bogie_right"),
                rl = fp_var("rocker_limit"), bg = fp_var("bogie_limit");
    const SBool ok = mk::suspension_ok<Symbolic>(r, bl, br, rl, bg);
    auto replay = [=](const z3::model& m, std::ostream& out) {
      const bool c = mk::suspension_ok<Concrete>(fp_value(m, r), fp_value(m, bl), fp_value(m, br),
                                                 fp_value(m, rl), fp_value(m, bg));
      return report(out,
                    {{"rocker", show(fp_value(m, r))},
                     {"bogie_left", show(fp_value(m, bl))},
                     {"bogie_right", show(fp_value(m, br))},
                     {"rocker_limit", show(fp_value(m, rl))},
                     {"bogie_limit", show(fp_value(m, bg))}},
                    bool_value(m, ok), c, "suspension_ok");
    };
    run.prove({"suspension_ok.exact",
               "limits finite: ok => rocker, bogies finite, |rocker| <= rocker_limit, |bogie_*| <= "
               "bogie_limit (exact)",
               Expect::holds, Theory::fp, true},
              {Query{"",
                     {is_finite(rl), is_finite(bg), ok.e,
                      !(exactly_within(r, rl) && exactly_within(bl, bg) && exactly_within(br, bg))},
                     replay},
               Query{"rocker_limit_nan", {ok.e, rl.e.mk_is_nan()}, replay},
               Query{"bogie_limit_nan", {ok.e, bg.e.mk_is_nan()}, replay}});
  }
  {
    const SReal i = fp_var("current"), l = fp_var("limit");
    const SBool ok = mk::current_ok<Symbolic>(i, l);
    auto replay = [=](const z3::model& m, std::ostream& out) {
      const bool c = mk::current_ok<Concrete>(fp_value(m, i), fp_value(m, l));
      return report(out, {{"current", show(fp_value(m, i))}, {"limit", show(fp_value(m, l))}},
                    bool_value(m, ok), c, "current_ok");
    };
    run.prove({"current_ok.exact", "limit finite: ok => current finite, |current| <= limit (exact)",
               Expect::holds, Theory::fp, true},
              {Query{"", {is_finite(l), ok.e, !exactly_within(i, l)}, replay},
               Query{"limit_nan", {ok.e, l.e.mk_is_nan()}, replay}});
    const SBool naive = naive_current_ok<Symbolic>(i, l);
    auto naive_replay = [=](const z3::model& m, std::ostream& out) {
      const double ci = fp_value(m, i), cl = fp_value(m, l);
      out << "      the real guard current_ok<Concrete> says "
          << (mk::current_ok<Concrete>(ci, cl) ? "true" : "false") << "\n";
      return report(out, {{"current", show(ci)}, {"limit", show(cl)}}, bool_value(m, naive),
                    naive_current_ok<Concrete>(ci, cl), "naive !(|current| > limit)");
    };
    run.prove({"current_ok.naive_refuted", "the naive `!(|current| > limit)` meets the same claim",
               Expect::refuted, Theory::fp, true},
              {Query{"", {is_finite(l), naive.e, !exactly_within(i, l)}, naive_replay}});
  }
  {
    const SReal k = fp_var("curvature"), len = fp_var("length"), mk_ = fp_var("max_curvature"),
                ml = fp_var("max_length");
    const SBool ok = mk::arc_in_envelope<Symbolic>(k, len, mk_, ml);
    auto replay = [=](const z3::model& m, std::ostream& out) {
      const bool c = mk::arc_in_envelope<Concrete>(fp_value(m, k), fp_value(m, len),
                                                   fp_value(m, mk_), fp_value(m, ml));
      return report(out,
                    {{"curvature", show(fp_value(m, k))},
                     {"length", show(fp_value(m, len))},
                     {"max_curvature", show(fp_value(m, mk_))},
                     {"max_length", show(fp_value(m, ml))}},
                    bool_value(m, ok), c, "arc_in_envelope");
    };
    run.prove({"arc_in_envelope.exact",
               "limits finite: ok => curvature, length finite, |k| <= max_k, |len| <= max_len "
               "(exact)",
               Expect::holds, Theory::fp, true},
              {Query{"",
                     {is_finite(mk_), is_finite(ml), ok.e,
                      !(exactly_within(k, mk_) && exactly_within(len, ml))},
                     replay},
               Query{"max_curvature_nan", {ok.e, mk_.e.mk_is_nan()}, replay},
               Query{"max_length_nan", {ok.e, ml.e.mk_is_nan()}, replay}});
  }
  {
    const SReal t = fp_var("turn"), mt = fp_var("max_turn");
    const SBool ok = mk::turn_in_envelope<Symbolic>(t, mt);
    auto replay = [=](const z3::model& m, std::ostream& out) {
      const bool c = mk::turn_in_envelope<Concrete>(fp_value(m, t), fp_value(m, mt));
      return report(out, {{"turn", show(fp_value(m, t))}, {"max_turn", show(fp_value(m, mt))}},
                    bool_value(m, ok), c, "turn_in_envelope");
    };
    run.prove(
        {"turn_in_envelope.exact", "limit finite: ok => turn finite, |turn| <= max_turn (exact)",
         Expect::holds, Theory::fp, true},
        {Query{"", {is_finite(mt), ok.e, !exactly_within(t, mt)}, replay},
         Query{"max_turn_nan", {ok.e, mt.e.mk_is_nan()}, replay}});
  }
  {
    const SReal x = fp_var("x");
    const SBool f = mk::finite<Symbolic>(x);
    auto replay = [=](const z3::model& m, std::ostream& out) {
      const double v = fp_value(m, x);
      return report(out, {{"x", show(v)}}, bool_value(m, f), mk::finite<Concrete>(v), "finite");
    };
    run.prove({"finite.iff", "for all binary64 x: finite(x) <=> x is neither NaN nor ±inf",
               Expect::holds, Theory::fp, true},
              {Query{"", {f.e != is_finite(x)}, replay}});
  }
}

// ---- time ---------------------------------------------------------------------------------------

void prove_time(Runner& run) {
  z3::context& c = ctx();
  // Real time: a 64-bit millisecond counter that does not wrap; the kernel sees its low 32 bits.
  const z3::expr t_now = c.bv_const("T_now", 64), t_start = c.bv_const("T_start", 64);
  const SWord timeout = word_var("timeout");
  const SWord now{t_now.extract(31, 0)}, start{t_start.extract(31, 0)};
  const z3::expr elapsed = t_now - t_start;
  const z3::expr in_range = z3::uge(t_now, t_start) && z3::ult(elapsed, c.bv_val(kTwo32, 64));
  const z3::expr spec = z3::uge(elapsed, z3::zext(timeout.e, 32));
  const SBool got = mk::timed_out<Symbolic>(now, start, timeout);
  const SBool naive = naive_timed_out<Symbolic>(now, start, timeout);
  auto replay_with = [&](SBool guard, bool naive_guard) {
    return [=](const z3::model& m, std::ostream& out) {
      const std::uint64_t tn = bv_value(m, t_now), ts = bv_value(m, t_start);
      const std::uint32_t n32 = static_cast<std::uint32_t>(tn),
                          s32 = static_cast<std::uint32_t>(ts), to = word_value(m, timeout);
      const bool con = naive_guard ? naive_timed_out<Concrete>(n32, s32, to)
                                   : mk::timed_out<Concrete>(n32, s32, to);
      out << "      T_start = " << ts << ", T_now = " << tn << " (true elapsed " << tn - ts
          << " ms), timeout = " << to << " ms: spec says "
          << (tn - ts >= to ? "timed out" : "not timed out") << "\n";
      out << "      kernel sees start = " << s32 << ", now = " << n32
          << "; the real guard timed_out<Concrete> says "
          << (mk::timed_out<Concrete>(n32, s32, to) ? "true" : "false") << "\n";
      return report(out, {}, bool_value(m, guard), con,
                    naive_guard ? "naive now >= start + timeout" : "timed_out");
    };
  };
  run.prove(
      {"timed_out.wrap_safe",
       "0 <= T_now-T_start < 2^32: timed_out(low32 now, low32 start, t) <=> T_now-T_start >= t",
       Expect::holds, Theory::bv, true},
      {Query{"", {in_range, got.e != spec}, replay_with(got, false)}});
  run.prove({"timed_out.naive_refuted", "the naive `now >= start + timeout` meets the same spec",
             Expect::refuted, Theory::bv, true},
            {Query{"", {in_range, naive.e != spec}, replay_with(naive, true)}});
  // A clock stepping back by d ms (T_now = T_start - d), 0 < d <= 2^32 - timeout: times out.
  {
    const z3::expr d = t_start - t_now;
    const z3::expr back =
        z3::ugt(t_start, t_now) && z3::ule(d, c.bv_val(kTwo32, 64) - z3::zext(timeout.e, 32));
    run.prove({"timed_out.clock_back",
               "clock stepped back by d, 0 < d <= 2^32 - timeout: timed_out is true (safe side)",
               Expect::holds, Theory::bv, true},
              {Query{"", {back, !got.e}, replay_with(got, false)}});
  }

  // Time of day: all of now, start, limit in [0, sol). Forward (mod-sol) distance, in 64 bits.
  const SWord tnow = word_var("tod_now"), tstart = word_var("tod_start"),
              tlimit = word_var("tod_limit");
  const z3::expr sol32 = c.bv_val(mk::kSolLengthMs, 32), sol64 = c.bv_val(mk::kSolLengthMs, 64);
  auto fwd = [&](const SWord& a, const SWord& b) {  // distance from a forward to b, mod sol
    return z3::zext(b.e, 32) + z3::ite(z3::uge(b.e, a.e), c.bv_val(0, 64), sol64) -
           z3::zext(a.e, 32);
  };
  const z3::expr tod_range =
      z3::ult(tnow.e, sol32) && z3::ult(tstart.e, sol32) && z3::ult(tlimit.e, sol32);
  const z3::expr tod_spec = z3::ult(fwd(tstart, tnow), fwd(tstart, tlimit));
  auto tod_replay = [=](SBool guard, bool naive_guard) {
    return [=](const z3::model& m, std::ostream& out) {
      const std::uint32_t n = word_value(m, tnow), s = word_value(m, tstart),
                          l = word_value(m, tlimit);
      const bool con = naive_guard ? naive_tod_in_window<Concrete>(n, s, l)
                                   : mk::tod_in_window<Concrete>(n, s, l);
      out << "      now = " << n << ", start = " << s << ", limit = " << l
          << " (ms of sol): spec says " << (m.eval(tod_spec, true).is_true() ? "in" : "out")
          << "; the real guard says " << (mk::tod_in_window<Concrete>(n, s, l) ? "in" : "out")
          << "\n";
      return report(out, {}, bool_value(m, guard), con,
                    naive_guard ? "naive start <= now < limit" : "tod_in_window");
    };
  };
  const SBool in_window = mk::tod_in_window<Symbolic>(tnow, tstart, tlimit);
  const SBool naive_window = naive_tod_in_window<Symbolic>(tnow, tstart, tlimit);
  run.prove({"tod_in_window.forward_distance",
             "now, start, limit in [0, sol): in_window <=> fwd(start->now) < fwd(start->limit)",
             Expect::holds, Theory::bv, true},
            {Query{"", {tod_range, in_window.e != tod_spec}, tod_replay(in_window, false)}});
  run.prove({"tod_in_window.naive_refuted", "the naive `start <= now < limit` meets the same spec",
             Expect::refuted, Theory::bv, true},
            {Query{"", {tod_range, naive_window.e != tod_spec}, tod_replay(naive_window, true)}});
}

// Which requirement of specs/requirements.md each property is evidence for (printed per line).
const std::vector<std::pair<std::string, std::string>> kRequirements = {
    {"timed_out.", "KRN-LIM-001, KRN-LIM-002"},
    {"tod_in_window.", "KRN-LIM-003"},
    {"suspension_ok.", "KRN-REA-001, KRN-REA-002, KRN-ADM-002"},
    {"current_ok.", "KRN-REA-001, KRN-ADM-002"},
    {"arc_in_envelope.", "KRN-LIM-007, KRN-ADM-002"},
    {"turn_in_envelope.", "KRN-LIM-007, KRN-ADM-002"},
    {"finite.", "KRN-ADM-002"},
    {"attitude_trusted.", "KRN-REA-002, KRN-ADM-002"},
    {"tilt", "KRN-REA-001, KRN-REA-002, KRN-ADM-002"},
    {"north", "KRN-REA-001, KRN-REA-002, KRN-ADM-002"},
};

void usage() {
  std::cerr << "usage: guard_proofs [--dump-dir DIR] [--cvc5 PATH] [--timeout-ms N] "
               "[--only SUBSTRING] [--tilt-k K] [--north-k K]\n";
}

}  // namespace

int main(int argc, char** argv) {
  mp::Options o;
  o.requirements = kRequirements;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--dump-dir") {
      o.dump_dir = value();
    } else if (a == "--cvc5") {
      o.cvc5 = value();
    } else if (a == "--timeout-ms") {
      o.timeout_ms = static_cast<unsigned>(std::stoul(value()));
    } else if (a == "--only") {
      o.only = value();
    } else if (a == "--tilt-k") {
      o.tilt_k = static_cast<unsigned>(std::stoul(value()));
    } else if (a == "--north-k") {
      o.north_k = static_cast<unsigned>(std::stoul(value()));
    } else {
      usage();
      return 2;
    }
  }
  try {
    Runner run(o);
    std::cout << "guard_proofs: kernel guards (guards.hpp) over binary64 RNE / bv32, z3 "
              << Z3_get_full_version() << "; per-query timeout " << o.timeout_ms << " ms\n";
    prove_time(run);
    prove_exact_bounds(run);
    prove_lemmas(run);
    prove_ieee_tables(run);
    prove_attitude_finiteness(run);
    prove_attitude_bounds(run);
    unguarded_tilt_demo(run);
    tilt_alone_witness(run);
    return run.finish();
  } catch (const z3::exception& e) {
    std::cerr << "guard_proofs: z3 error: " << e.msg() << "\n";
    return 2;
  }
}
