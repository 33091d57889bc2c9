// proofs/z3/runner.hpp — runs proof obligations: Z3 check, SMT-LIB2 dump, cvc5 cross-check, report.
//
// A property is proved by refutation: each of its queries asserts the hypotheses and the negation
// of the claim, and `unsat` from Z3 on every query means the claim holds for every input. `sat`
// refutes it; the query's replay callback then decodes the model, runs the compiled Concrete
// (double / uint32) guard on the same inputs and reports whether both instantiations agree.
//
//   Runner run(options);
//   run.prove({"current_ok.exact", "ok => finite and |i| <= limit", Expect::holds, Theory::fp},
//             {Query{"", {facts...}, replay}});
//   return run.finish();   // prints the summary; the process exit code
#pragma once

#include <z3++.h>

#include <condition_variable>
#include <functional>
#include <mutex>
#include <ostream>
#include <queue>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace mer::proofs {

enum class Expect { holds, refuted };  // refuted: a demonstration that the method has teeth
enum class Theory { bv, fp, lra, nra };
enum class Verdict { proved, refuted, unknown };

struct Spec {
  std::string name;   // e.g. "tilt_ok.finite"
  std::string claim;  // one line, what unsat establishes
  Expect expect = Expect::holds;
  Theory theory = Theory::fp;
  bool cvc5_required = true;  // a cvc5 unknown/timeout fails the run (a disagreement always does)
};

struct Query {
  std::string tag;              // case name, "" for a single-case property
  std::vector<z3::expr> facts;  // the hypotheses, then (last) the negated claim
  // Called on sat: prints the counterexample (decoded) and the Concrete replay; returns true when
  // the Symbolic and Concrete instantiations agree on it.
  std::function<bool(const z3::model&, std::ostream&)> replay;
  // Non-vacuity: after an unsat, the hypotheses (every fact but the last) plus these must be
  // satisfiable, or the proof would hold for no input at all and is reported VACUOUS.
  std::vector<z3::expr> witness = {};
};

struct Options {
  std::string dump_dir = "smt2";
  std::string cvc5;             // empty: no cross-check
  unsigned timeout_ms = 30000;  // per query, both solvers
  std::string only;             // run only properties whose name contains this
  unsigned tilt_k = 9;          // epsilon of tilt.cos_bound, in units of u = 2^-53
  unsigned north_k = 8;         // epsilon of north.sin_bound
  // Property-name prefix -> the requirement IDs (specs/requirements.md) it is evidence for.
  std::vector<std::pair<std::string, std::string>> requirements;
};

class Runner {
 public:
  explicit Runner(Options options);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  const Options& options() const { return options_; }
  bool selected(const std::string& name) const;
  void prove(const Spec& spec, std::vector<Query> queries);
  // A fact checked outside the solver (a concrete witness); printed and counted like a property.
  void note(const Spec& spec, Verdict verdict, const std::string& details);
  void internal_error(const std::string& what);
  int finish();  // waits for cvc5, prints the cross-check table and the summary; exit code

 private:
  struct CrossCheck {
    std::string property;
    std::string file;
    std::string z3;  // sat / unsat / unknown
    bool required = true;
    std::string cvc5;  // filled by the worker
    double seconds = 0.0;
  };
  void enqueue(CrossCheck job);
  std::string requirements_of(const std::string& property) const;
  void worker();

  Options options_;
  int proved_ = 0, refuted_ = 0, unknown_ = 0, demos_ok_ = 0, failures_ = 0, vacuity_checks_ = 0;
  double z3_seconds_ = 0.0;
  std::vector<std::string> failed_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::queue<std::size_t> pending_;
  std::vector<CrossCheck> checks_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace mer::proofs
