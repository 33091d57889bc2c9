// proofs/z3/symbolic.cpp — the Symbolic and Rounded proof domains (see symbolic.hpp).
#include "symbolic.hpp"

#include <cfloat>
#include <cmath>

namespace mer::proofs {

z3::context& ctx() {
  static z3::context c;
  static const bool rne = [] {
    c.set_rounding_mode(z3::RNE);
    return true;
  }();
  (void)rne;
  return c;
}

SReal fp_var(const std::string& name) { return {ctx().fpa_const(name.c_str(), 11, 53)}; }
SWord word_var(const std::string& name) { return {ctx().bv_const(name.c_str(), 32)}; }

z3::expr is_finite(const SReal& x) { return !x.e.mk_is_nan() && !x.e.mk_is_inf(); }

z3::expr to_real(const SReal& x) { return z3::expr(ctx(), Z3_mk_fpa_to_real(ctx(), x.e)); }

z3::expr fp_in(const SReal& x, double lo, double hi) {
  return Symbolic::lit(lo).e <= x.e && x.e <= Symbolic::lit(hi).e;
}

// ---- rounding model ------------------------------------------------------------------------

namespace {
RoundingModel*& active_model() {
  static RoundingModel* m = nullptr;
  return m;
}
}  // namespace

RoundingModel::Scope::Scope(RoundingModel& m) : previous_(active_model()) { active_model() = &m; }
RoundingModel::Scope::~Scope() { active_model() = previous_; }

RoundingModel& RoundingModel::active() { return *active_model(); }

z3::expr real_abs(const z3::expr& r) { return z3::ite(r >= 0, r, -r); }

z3::expr exact_real(double v) {
  // fp.to_real of a binary64 numeral simplifies to the exact rational it denotes.
  z3::expr r = z3::expr(ctx(), Z3_mk_fpa_to_real(ctx(), ctx().fpa_val(v))).simplify();
  if (!r.is_numeral()) throw z3::exception("exact_real: not a numeral");
  return r;
}

z3::expr unit_roundoff(unsigned k) {
  return ctx().real_val((std::to_string(k) + "/9007199254740992").c_str());  // k * 2^-53
}

z3::expr dbl_max() {
  static const z3::expr max = exact_real(DBL_MAX);
  return max;
}

RReal RoundingModel::round(const z3::expr& exact, const char* op) {
  static const z3::expr eta = (exact_real(std::ldexp(1.0, -1074)) / 2).simplify();  // 2^-1075
  for (const Op& o : ops_) {
    if (z3::eq(o.exact, exact)) return {o.value};  // the very same (hash-consed) term
  }
  const std::string name = std::string("rnd_") + op + "_" + std::to_string(next_++);
  const z3::expr v = ctx().real_const(name.c_str());
  const z3::expr u = unit_roundoff();
  // |v - e| <= u|e| + eta, split on the sign of e so the formula stays linear.
  const z3::expr pos = exact >= 0 && v - exact <= u * exact + eta && exact - v <= u * exact + eta;
  const z3::expr neg = exact < 0 && v - exact <= -u * exact + eta && exact - v <= -u * exact + eta;
  hyps_.push_back(pos || neg);
  ops_.push_back(Op{name, exact, v});
  return {v};
}

z3::expr RoundingModel::product(const z3::expr& a, const z3::expr& b) {
  if (a.is_numeral() || b.is_numeral()) return (a * b).simplify();
  for (const Product& p : products_) {
    if ((z3::eq(p.a, a) && z3::eq(p.b, b)) || (z3::eq(p.a, b) && z3::eq(p.b, a))) return p.p;
  }
  const z3::expr p = ctx().real_const(("prod_" + std::to_string(next_++)).c_str());
  products_.push_back(Product{a, b, p});
  return p;
}

RReal RoundingModel::abs(const z3::expr& x) {
  const z3::expr a = ctx().real_const(("abs_" + std::to_string(next_++)).c_str());
  hyps_.push_back((x >= 0 && a == x) || (x < 0 && a == -x));
  return {a};
}

z3::expr RoundingModel::hypotheses() const {
  z3::expr all = ctx().bool_val(true);
  for (const z3::expr& h : hyps_) all = all && h;
  return all;
}

z3::expr RoundingModel::no_overflow(const std::vector<z3::expr>& known_finite) const {
  z3::expr all = ctx().bool_val(true);
  for (const Op& o : ops_) {
    bool known = false;
    for (const z3::expr& k : known_finite) known = known || z3::eq(k, o.value);
    if (!known) all = all && o.exact <= dbl_max() && -o.exact <= dbl_max();
  }
  return all;
}

RReal real_var(const std::string& name) { return {ctx().real_const(name.c_str())}; }

}  // namespace mer::proofs

// ---- IEEE classes ----------------------------------------------------------------------------

namespace mer::proofs {

namespace {

ClassModel*& active_class_model() {
  static ClassModel* m = nullptr;
  return m;
}

// Order of the non-NaN classes on the real line; pos and neg each span many values.
int rank(FpClass c) {
  switch (c) {
    case FpClass::ninf: return 0;
    case FpClass::neg: return 1;
    case FpClass::zero: return 2;
    case FpClass::pos: return 3;
    case FpClass::pinf: return 4;
    case FpClass::nan: return -1;
  }
  return -1;
}

bool is_inf(FpClass c) { return c == FpClass::pinf || c == FpClass::ninf; }
bool single_valued(FpClass c) { return c == FpClass::zero || is_inf(c); }  // ±0 compare equal

FpClass negate(FpClass c) {
  switch (c) {
    case FpClass::pinf: return FpClass::ninf;
    case FpClass::ninf: return FpClass::pinf;
    case FpClass::pos: return FpClass::neg;
    case FpClass::neg: return FpClass::pos;
    case FpClass::zero:
    case FpClass::nan: return c;
  }
  return c;
}

bool positive(FpClass c) { return c == FpClass::pos || c == FpClass::pinf; }

// Results of +, -, * on two finite nonzero operands are left unconstrained. No claim needs them
// (the special-value proofs only propagate NaN forwards and finiteness backwards), and proving
// that e.g. pos * pos is never NaN costs Z3 ~10-20 s of multiplier reasoning per row.
const std::vector<FpClass> kAnyClass = {FpClass::nan,  FpClass::pinf, FpClass::ninf,
                                        FpClass::zero, FpClass::pos,  FpClass::neg};

std::vector<FpClass> add_table(FpClass a, FpClass b) {
  using C = FpClass;
  if (a == C::nan || b == C::nan) return {C::nan};
  if ((a == C::pinf && b == C::ninf) || (a == C::ninf && b == C::pinf)) return {C::nan};
  if (is_inf(a)) return {a};
  if (is_inf(b)) return {b};
  if (a == C::zero) return {b};  // exact
  if (b == C::zero) return {a};
  return kAnyClass;  // both finite and nonzero: see kAnyClass
}

std::vector<FpClass> mul_table(FpClass a, FpClass b) {
  using C = FpClass;
  if (a == C::nan || b == C::nan) return {C::nan};
  if ((is_inf(a) && b == C::zero) || (a == C::zero && is_inf(b))) return {C::nan};
  if (a == C::zero || b == C::zero) return {C::zero};
  const bool pos = positive(a) == positive(b);
  if (is_inf(a) || is_inf(b)) return {pos ? C::pinf : C::ninf};
  return kAnyClass;  // both finite and nonzero: see kAnyClass
}

}  // namespace

const char* name(FpClass c) {
  switch (c) {
    case FpClass::nan: return "NaN";
    case FpClass::pinf: return "+inf";
    case FpClass::ninf: return "-inf";
    case FpClass::zero: return "±0";
    case FpClass::pos: return "positive finite";
    case FpClass::neg: return "negative finite";
  }
  return "?";
}

const char* short_name(FpClass c) {
  switch (c) {
    case FpClass::nan: return "nan";
    case FpClass::pinf: return "pinf";
    case FpClass::ninf: return "ninf";
    case FpClass::zero: return "zero";
    case FpClass::pos: return "pos";
    case FpClass::neg: return "neg";
  }
  return "?";
}

FpClass class_of(double v) {
  if (std::isnan(v)) return FpClass::nan;
  if (std::isinf(v)) return v > 0.0 ? FpClass::pinf : FpClass::ninf;
  if (v == 0.0) return FpClass::zero;
  return v > 0.0 ? FpClass::pos : FpClass::neg;
}

z3::expr class_code(FpClass c) { return ctx().bv_val(static_cast<unsigned>(c), 3); }

z3::expr class_of(const SReal& x) {
  const z3::expr positive_sign(ctx(), Z3_mk_fpa_is_positive(ctx(), x.e));
  return z3::ite(
      x.e.mk_is_nan(), class_code(FpClass::nan),
      z3::ite(x.e.mk_is_inf(),
              z3::ite(positive_sign, class_code(FpClass::pinf), class_code(FpClass::ninf)),
              z3::ite(x.e.mk_is_zero(), class_code(FpClass::zero),
                      z3::ite(positive_sign, class_code(FpClass::pos), class_code(FpClass::neg)))));
}

z3::expr is_finite_class(const z3::expr& code) {
  return code == class_code(FpClass::zero) || code == class_code(FpClass::pos) ||
         code == class_code(FpClass::neg);
}

std::vector<FpClass> class_table(ClassOp op, FpClass a, FpClass b) {
  using C = FpClass;
  switch (op) {
    case ClassOp::add: return add_table(a, b);
    case ClassOp::sub: return add_table(a, negate(b));  // a - b = a + (-b), exactly
    case ClassOp::mul: return mul_table(a, b);
    case ClassOp::sub_self:
      if (a == C::nan || is_inf(a)) return {C::nan};
      return {C::zero};  // x - x = +0 for every finite x (RNE)
    case ClassOp::mul_self:
      if (a == C::nan) return {C::nan};
      if (is_inf(a)) return {C::pinf};
      if (a == C::zero) return {C::zero};
      return kAnyClass;
    case ClassOp::abs:
      if (a == C::nan) return {C::nan};
      if (is_inf(a)) return {C::pinf};
      if (a == C::zero) return {C::zero};
      return {C::pos};
  }
  return {};
}

std::array<bool, 2> compare_table(ClassCmp cmp, FpClass a, FpClass b) {
  constexpr std::array<bool, 2> only_false{true, false}, only_true{false, true}, either{true, true};
  if (a == FpClass::nan || b == FpClass::nan) return only_false;  // every ordered compare and ==
  const int ra = rank(a), rb = rank(b);
  switch (cmp) {
    case ClassCmp::lt:
      if (ra != rb) return ra < rb ? only_true : only_false;
      return single_valued(a) ? only_false : either;
    case ClassCmp::le:
      if (ra != rb) return ra < rb ? only_true : only_false;
      return single_valued(a) ? only_true : either;
    case ClassCmp::gt: return compare_table(ClassCmp::lt, b, a);
    case ClassCmp::ge: return compare_table(ClassCmp::le, b, a);
    case ClassCmp::eq:
      if (ra != rb) return only_false;
      return single_valued(a) ? only_true : either;
  }
  return either;
}

ClassModel::Scope::Scope(ClassModel& m) : previous_(active_class_model()) {
  active_class_model() = &m;
}
ClassModel::Scope::~Scope() { active_class_model() = previous_; }
ClassModel& ClassModel::active() { return *active_class_model(); }

CReal ClassModel::input(const std::string& name) {
  const z3::expr c = ctx().bv_const(("cls_" + name).c_str(), 3);
  hyps_.push_back(z3::ult(c, ctx().bv_val(kFpClasses, 3)));
  return {c, c};
}

CReal Classes::lit(double v) { return {class_code(class_of(v)), ctx().fpa_val(v)}; }

CReal ClassModel::apply(ClassOp op, const CReal& a, const CReal& b) {
  const unsigned kind = static_cast<unsigned>(op);
  for (const Memo& m : memo_) {
    if (m.kind == kind && z3::eq(m.a, a.id) && z3::eq(m.b, b.id)) return {m.result, m.result};
  }
  const z3::expr r = ctx().bv_const(("cls_op" + std::to_string(next_++)).c_str(), 3);
  for (unsigned i = 0; i < kFpClasses; ++i) {
    for (unsigned j = 0; j < kFpClasses; ++j) {
      z3::expr allowed = ctx().bool_val(false);
      for (FpClass k : class_table(op, static_cast<FpClass>(i), static_cast<FpClass>(j))) {
        allowed = allowed || r == class_code(k);
      }
      hyps_.push_back(z3::implies(
          a.c == class_code(static_cast<FpClass>(i)) && b.c == class_code(static_cast<FpClass>(j)),
          allowed));
    }
  }
  memo_.push_back(Memo{kind, a.id, b.id, r});
  return {r, r};
}

SBool ClassModel::compare(ClassCmp cmp, const CReal& a, const CReal& b) {
  const unsigned kind = 100U + static_cast<unsigned>(cmp);
  for (const Memo& m : memo_) {
    if (m.kind == kind && z3::eq(m.a, a.id) && z3::eq(m.b, b.id)) return {m.result};
  }
  const z3::expr r = ctx().bool_const(("cmp_" + std::to_string(next_++)).c_str());
  for (unsigned i = 0; i < kFpClasses; ++i) {
    for (unsigned j = 0; j < kFpClasses; ++j) {
      const std::array<bool, 2> t =
          compare_table(cmp, static_cast<FpClass>(i), static_cast<FpClass>(j));
      if (t[0] && t[1]) continue;
      hyps_.push_back(z3::implies(
          a.c == class_code(static_cast<FpClass>(i)) && b.c == class_code(static_cast<FpClass>(j)),
          t[1] ? r : !r));
    }
  }
  memo_.push_back(Memo{kind, a.id, b.id, r});
  return {r};
}

z3::expr ClassModel::hypotheses() const {
  z3::expr all = ctx().bool_val(true);
  for (const z3::expr& h : hyps_) all = all && h;
  return all;
}

}  // namespace mer::proofs
