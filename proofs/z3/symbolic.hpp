// proofs/z3/symbolic.hpp — the two proof domains the kernel's guard templates are instantiated
// with.
//
// kernel/include/mer/kernel/guards.hpp writes every numeric predicate once, as a template over a
// domain D (D::Real, D::Word, D::Bool and a handful of named operations). Flight code uses
// `Concrete` (double, std::uint32_t, bool). This file supplies:
//
//   Symbolic  the bit-exact twin of Concrete: Real is a Z3 IEEE-754 binary64 term (fpa sort 11/53,
//             every operation rounded to nearest, ties to even), Word a 32-bit bit-vector with
//             unsigned, modular semantics, Bool a Z3 Boolean. Instantiating a guard with it yields
//             the formula of exactly what the compiled double/uint32 code computes.
//   Rounded   the textbook error model of binary64 over the reals: Real is a Z3 real, and every
//             +, -, * returns a fresh real v constrained by |v - e| <= u|e| + eta (e the exact
//             result, u = 2^-53, eta = 2^-1075), which every RNE result satisfies whenever
//             |e| <= DBL_MAX (Higham, "Accuracy and Stability of Numerical Algorithms", Thm 2.2,
//             plus the subnormal term). It lets Z3 bound the rounding error of the *same* guard
//             source against the exact real-valued requirement.
//
// Why wrappers and not raw z3::expr: z3::expr's own operators do not all mean what the C++
// operators mean on double/uint32 — `==` on two FP terms is structural equality (NaN == NaN,
// +0 != -0) and `<` on bit-vectors is *signed*. The wrappers below define each operator a guard
// may use as the IEEE-754 / unsigned-modular operation the Concrete instantiation performs, and
// leave everything else undefined, so a guard using something unmirrored does not compile.
//
//   mer::proofs::SReal w = mer::proofs::fp_var("w");
//   mer::proofs::SBool ok = mer::kernel::tilt_ok<mer::proofs::Symbolic>(w, x, y, z, c);
//   solver.add(ok.e);
#pragma once

#include <z3++.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mer::proofs {

// The one Z3 context of the program, rounding mode RNE (set explicitly, not relied on).
z3::context& ctx();

// ---- Booleans -------------------------------------------------------------------------------

struct SBool {
  z3::expr e;
};
inline SBool operator&&(const SBool& a, const SBool& b) { return {a.e && b.e}; }
inline SBool operator||(const SBool& a, const SBool& b) { return {a.e || b.e}; }
inline SBool operator!(const SBool& a) { return {!a.e}; }
inline SBool operator==(const SBool& a, const SBool& b) { return {a.e == b.e}; }
inline SBool operator!=(const SBool& a, const SBool& b) { return {a.e != b.e}; }

// ---- binary64, bit-exact ---------------------------------------------------------------------

struct SReal {
  z3::expr e;  // sort (_ FloatingPoint 11 53)
};
// + - * / use the context rounding mode (RNE); comparisons are the IEEE predicates (false when
// either side is NaN); == is IEEE equality (fp.eq: NaN != NaN, +0 == -0), not structural.
inline SReal operator+(const SReal& a, const SReal& b) { return {a.e + b.e}; }
inline SReal operator-(const SReal& a, const SReal& b) { return {a.e - b.e}; }
inline SReal operator*(const SReal& a, const SReal& b) { return {a.e * b.e}; }
inline SReal operator/(const SReal& a, const SReal& b) { return {a.e / b.e}; }
inline SReal operator-(const SReal& a) { return {-a.e}; }
inline SBool operator<(const SReal& a, const SReal& b) { return {a.e < b.e}; }
inline SBool operator<=(const SReal& a, const SReal& b) { return {a.e <= b.e}; }
inline SBool operator>(const SReal& a, const SReal& b) { return {a.e > b.e}; }
inline SBool operator>=(const SReal& a, const SReal& b) { return {a.e >= b.e}; }
inline SBool operator==(const SReal& a, const SReal& b) { return {z3::fp_eq(a.e, b.e)}; }
inline SBool operator!=(const SReal& a, const SReal& b) { return {!z3::fp_eq(a.e, b.e)}; }

// ---- uint32, modular --------------------------------------------------------------------------

struct SWord {
  z3::expr e;  // sort (_ BitVec 32)
};
inline SWord operator+(const SWord& a, const SWord& b) { return {a.e + b.e}; }  // bvadd
inline SWord operator-(const SWord& a, const SWord& b) { return {a.e - b.e}; }  // bvsub
inline SBool operator<(const SWord& a, const SWord& b) { return {z3::ult(a.e, b.e)}; }
inline SBool operator<=(const SWord& a, const SWord& b) { return {z3::ule(a.e, b.e)}; }
inline SBool operator>(const SWord& a, const SWord& b) { return {z3::ugt(a.e, b.e)}; }
inline SBool operator>=(const SWord& a, const SWord& b) { return {z3::uge(a.e, b.e)}; }
inline SBool operator==(const SWord& a, const SWord& b) { return {a.e == b.e}; }
inline SBool operator!=(const SWord& a, const SWord& b) { return {a.e != b.e}; }

// The bit-exact domain: one entry per member of mer::kernel::Concrete, same names, same meaning.
struct Symbolic {
  using Real = SReal;
  using Word = SWord;
  using Bool = SBool;
  static Real lit(double v) { return {ctx().fpa_val(v)}; }
  static Word word(std::uint32_t v) { return {ctx().bv_val(v, 32)}; }
  static Real abs(const Real& v) { return {z3::abs(v.e)}; }  // fp.abs, as std::fabs
  static Bool uge(const Word& a, const Word& b) { return {z3::uge(a.e, b.e)}; }
  static Bool ult(const Word& a, const Word& b) { return {z3::ult(a.e, b.e)}; }
  static Bool ule(const Word& a, const Word& b) { return {z3::ule(a.e, b.e)}; }
  static Bool ite(const Bool& c, const Bool& a, const Bool& b) { return {z3::ite(c.e, a.e, b.e)}; }
  static Word sub(const Word& a, const Word& b) { return {a.e - b.e}; }
};

// Fresh symbolic inputs.
SReal fp_var(const std::string& name);
SWord word_var(const std::string& name);

// Helpers for stating requirements independently of the guard source.
z3::expr is_finite(const SReal& x);                    // not NaN, not ±inf
z3::expr to_real(const SReal& x);                      // fp.to_real (x finite)
z3::expr fp_in(const SReal& x, double lo, double hi);  // lo <= x <= hi (so also not NaN)

// ---- the rounding-error model over the reals ---------------------------------------------------

struct RReal {
  z3::expr e;  // sort Real: the value a (finite) binary64 variable holds
};

// Side conditions produced while a guard is instantiated with Rounded. One model is active at a
// time (RoundingModel::Scope). Each rounded operation o with exact result e gets a fresh real v_o
// and the constraint |v_o - e| <= u|e| + eta, which the binary64 RNE result satisfies whenever it
// is finite (normal range: |fl(e) - e| <= ulp/2 <= u|e|; subnormal range: <= 2^-1075; between
// DBL_MAX and the overflow threshold fl(e) = ±DBL_MAX, off by < 2^970 <= u|e|).
//
// To keep every query linear, the exact product of two non-constant terms is a fresh *product
// variable* (a·b is never written). What the proof needs to know about a product it gets from
// separately proved lemmas (guard_proofs.cpp: lemma.*) instantiated on the product variables;
// replacing a·b by a variable and adding only true facts about it over-approximates the set of
// executions, so an unsat answer stays sound.
class RoundingModel {
 public:
  class Scope {
   public:
    explicit Scope(RoundingModel& m);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    RoundingModel* previous_;
  };
  struct Op {
    std::string name;
    z3::expr exact;  // the exact real result of the operation on its (rounded) operands
    z3::expr value;  // the binary64 result, as a real
  };
  struct Product {
    z3::expr a, b, p;  // p stands for a·b
  };

  static RoundingModel& active();
  // The rounded value of `exact`. The same operation on the same operands yields the same binary64
  // result, so a repeated term (w*w in both n and r33n) maps to the same variable.
  RReal round(const z3::expr& exact, const char* op);
  // The exact product a·b: folded when a or b is a numeral, else the product variable of {a, b}.
  z3::expr product(const z3::expr& a, const z3::expr& b);
  // |v| as a fresh variable with a polynomial (ite-free) definition.
  RReal abs(const z3::expr& v);

  // Conjunction of the rounding constraints (and abs definitions) of every operation so far.
  z3::expr hypotheses() const;
  // |exact| <= DBL_MAX for every operation whose value is not in `known_finite`.
  z3::expr no_overflow(const std::vector<z3::expr>& known_finite) const;
  const std::vector<Op>& ops() const { return ops_; }
  const std::vector<Product>& products() const { return products_; }

 private:
  std::vector<z3::expr> hyps_;
  std::vector<Op> ops_;
  std::vector<Product> products_;
  unsigned next_ = 0;
};

z3::expr real_abs(const z3::expr& r);
z3::expr exact_real(double v);  // the exact rational value of a finite double
// u = 2^-53 (unit roundoff of binary64 under RNE) times k, as an exact rational.
z3::expr unit_roundoff(unsigned k = 1);
z3::expr dbl_max();  // DBL_MAX, exactly

inline RReal operator+(const RReal& a, const RReal& b) {
  return RoundingModel::active().round(a.e + b.e, "add");
}
inline RReal operator-(const RReal& a, const RReal& b) {
  return RoundingModel::active().round(a.e - b.e, "sub");
}
inline RReal operator*(const RReal& a, const RReal& b) {
  RoundingModel& m = RoundingModel::active();
  return m.round(m.product(a.e, b.e), "mul");
}
inline RReal operator-(const RReal& a) { return {-a.e}; }  // exact
// No operator/: no guard divides, and an unmodelled operation must not compile.
// Comparisons of finite doubles are exact: the real comparison is the IEEE one.
inline SBool operator<(const RReal& a, const RReal& b) { return {a.e < b.e}; }
inline SBool operator<=(const RReal& a, const RReal& b) { return {a.e <= b.e}; }
inline SBool operator>(const RReal& a, const RReal& b) { return {a.e > b.e}; }
inline SBool operator>=(const RReal& a, const RReal& b) { return {a.e >= b.e}; }
inline SBool operator==(const RReal& a, const RReal& b) { return {a.e == b.e}; }
inline SBool operator!=(const RReal& a, const RReal& b) { return {a.e != b.e}; }

// The error-model domain (finite inputs only; Words are the bit-exact ones, unused here).
struct Rounded {
  using Real = RReal;
  using Word = SWord;
  using Bool = SBool;
  static Real lit(double v) { return {exact_real(v)}; }  // literals are exact doubles
  static Word word(std::uint32_t v) { return Symbolic::word(v); }
  static Real abs(const Real& v) { return RoundingModel::active().abs(v.e); }  // fabs is exact
  static Bool uge(const Word& a, const Word& b) { return Symbolic::uge(a, b); }
  static Bool ult(const Word& a, const Word& b) { return Symbolic::ult(a, b); }
  static Bool ule(const Word& a, const Word& b) { return Symbolic::ule(a, b); }
  static Bool ite(const Bool& c, const Bool& a, const Bool& b) { return Symbolic::ite(c, a, b); }
  static Word sub(const Word& a, const Word& b) { return Symbolic::sub(a, b); }
};

RReal real_var(const std::string& name);

// ---- the IEEE class abstraction ----------------------------------------------------------------
//
// A third domain for the special-value facts (NaN in => not ok; ok => inputs finite): each
// binary64 value is abstracted to its class, and each operation to a table saying which result
// classes it can produce from given operand classes. The tables are exact wherever an operand is
// NaN, ±inf or ±0, and say nothing (any class) when both operands of +, -, * are finite and
// nonzero: that is where overflow, underflow and cancellation live, and no claim here needs it.
// Every table is itself proved for all binary64 operands, bit-exactly, by guard_proofs (the
// ieee.* lines); the guard queries over classes are then tiny bit-vector problems. The same
// operation on the same term has its own, sharper table: x - x is +0 for every finite x.

enum class FpClass : unsigned { nan = 0, pinf = 1, ninf = 2, zero = 3, pos = 4, neg = 5 };
inline constexpr unsigned kFpClasses = 6;
const char* name(FpClass c);
const char* short_name(FpClass c);  // nan pinf ninf zero pos neg
FpClass class_of(double v);
z3::expr class_of(const SReal& x);  // the class of a binary64 term, as a 3-bit code
z3::expr class_code(FpClass c);
z3::expr is_finite_class(const z3::expr& code);  // zero, pos or neg

enum class ClassOp { add, sub, mul, sub_self, mul_self, abs };
enum class ClassCmp { lt, le, gt, ge, eq };
// The possible result classes of `op` on operands of classes a and b (b ignored for unary ops).
std::vector<FpClass> class_table(ClassOp op, FpClass a, FpClass b);
// The possible truth values (index 0: false, 1: true) of `cmp` on operands of classes a and b.
std::array<bool, 2> compare_table(ClassCmp cmp, FpClass a, FpClass b);

struct CReal {
  z3::expr c;   // 3-bit class code
  z3::expr id;  // identity of the term (a - a needs to know both sides are the same value)
};

class ClassModel {
 public:
  class Scope {
   public:
    explicit Scope(ClassModel& m);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    ClassModel* previous_;
  };
  static ClassModel& active();
  CReal input(const std::string& name);  // any binary64: a free class
  CReal apply(ClassOp op, const CReal& a, const CReal& b);
  SBool compare(ClassCmp cmp, const CReal& a, const CReal& b);
  z3::expr hypotheses() const;
  std::size_t operations() const { return memo_.size(); }

 private:
  struct Memo {
    unsigned kind;
    z3::expr a, b, result;
  };
  std::vector<z3::expr> hyps_;
  std::vector<Memo> memo_;
  unsigned next_ = 0;
};

inline CReal operator+(const CReal& a, const CReal& b) {
  return ClassModel::active().apply(ClassOp::add, a, b);
}
inline CReal operator-(const CReal& a, const CReal& b) {
  return ClassModel::active().apply(z3::eq(a.id, b.id) ? ClassOp::sub_self : ClassOp::sub, a, b);
}
inline CReal operator*(const CReal& a, const CReal& b) {
  return ClassModel::active().apply(z3::eq(a.id, b.id) ? ClassOp::mul_self : ClassOp::mul, a, b);
}
inline SBool operator<(const CReal& a, const CReal& b) {
  return ClassModel::active().compare(ClassCmp::lt, a, b);
}
inline SBool operator<=(const CReal& a, const CReal& b) {
  return ClassModel::active().compare(ClassCmp::le, a, b);
}
inline SBool operator>(const CReal& a, const CReal& b) {
  return ClassModel::active().compare(ClassCmp::gt, a, b);
}
inline SBool operator>=(const CReal& a, const CReal& b) {
  return ClassModel::active().compare(ClassCmp::ge, a, b);
}
inline SBool operator==(const CReal& a, const CReal& b) {
  return ClassModel::active().compare(ClassCmp::eq, a, b);
}
inline SBool operator!=(const CReal& a, const CReal& b) { return !(a == b); }
// No unary minus, no division: no guard uses them (add a table and its ieee.* proof first).

struct Classes {
  using Real = CReal;
  using Word = SWord;
  using Bool = SBool;
  static Real lit(double v);
  static Word word(std::uint32_t v) { return Symbolic::word(v); }
  static Real abs(const Real& v) { return ClassModel::active().apply(ClassOp::abs, v, v); }
  static Bool uge(const Word& a, const Word& b) { return Symbolic::uge(a, b); }
  static Bool ult(const Word& a, const Word& b) { return Symbolic::ult(a, b); }
  static Bool ule(const Word& a, const Word& b) { return Symbolic::ule(a, b); }
  static Bool ite(const Bool& c, const Bool& a, const Bool& b) { return Symbolic::ite(c, a, b); }
  static Word sub(const Word& a, const Word& b) { return Symbolic::sub(a, b); }
};

}  // namespace mer::proofs
