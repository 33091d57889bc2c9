// proofs/z3/runner.cpp — see runner.hpp.
#include "runner.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <utility>

#include "symbolic.hpp"

namespace mer::proofs {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::proved: return "PROVED";
    case Verdict::refuted: return "REFUTED";
    case Verdict::unknown: return "UNKNOWN";
  }
  return "?";
}

const char* answer(z3::check_result r) {
  switch (r) {
    case z3::unsat: return "unsat";
    case z3::sat: return "sat";
    case z3::unknown: return "unknown";
  }
  return "unknown";
}

// The solver each theory is checked with. FP goes to Z3's SMT core through the `smt` tactic: on
// these problems it is 2-10x faster than the default QF_FP strategy (which bit-blasts everything
// up front and then struggles with the multiplier circuits) and than the incremental `simple`
// solver (which skips the tactic's preprocessing).
z3::solver make_solver(Theory t, unsigned timeout_ms) {
  switch (t) {
    case Theory::fp: return z3::try_for(z3::tactic(ctx(), "smt"), timeout_ms).mk_solver();
    case Theory::bv:
    case Theory::lra:
    case Theory::nra: return z3::solver(ctx());
  }
  return z3::solver(ctx());
}

const char* logic(Theory t) {
  switch (t) {
    case Theory::bv: return "QF_BV";
    case Theory::fp: return "QF_BVFP";
    case Theory::lra: return "QF_LRA";
    case Theory::nra: return "QF_NRA";
  }
  return "ALL";
}

std::string file_name(const std::string& property, const std::string& tag) {
  std::string s = property + (tag.empty() ? "" : "." + tag);
  for (char& ch : s) {
    if (ch == '/' || ch == ' ') ch = '_';
  }
  return s + ".smt2";
}

// Runs cvc5 on `file`; returns sat / unsat / unknown, or "error: ..." when it said something else.
std::string run_cvc5(const std::string& cvc5, const std::string& file, unsigned timeout_ms) {
  const std::string cmd = "'" + cvc5 + "' --lang smt2 --tlimit-per=" + std::to_string(timeout_ms) +
                          " '" + file + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return "error: popen failed";
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int rc = pclose(p);
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line == "sat" || line == "unsat" || line == "unknown") return line;
  }
  std::string first = out.substr(0, out.find('\n'));
  return "error (rc " + std::to_string(rc) + "): " + first;
}

}  // namespace

Runner::Runner(Options options) : options_(std::move(options)) {
  std::filesystem::create_directories(options_.dump_dir);
  if (!options_.cvc5.empty()) thread_ = std::thread([this] { worker(); });
}

Runner::~Runner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::string Runner::requirements_of(const std::string& property) const {
  for (const auto& [prefix, ids] : options_.requirements) {
    if (property.rfind(prefix, 0) == 0) return "  {" + ids + "}";
  }
  return "";
}

bool Runner::selected(const std::string& name) const {
  return options_.only.empty() || name.find(options_.only) != std::string::npos;
}

void Runner::enqueue(CrossCheck job) {
  if (options_.cvc5.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    checks_.push_back(std::move(job));
    pending_.push(checks_.size() - 1);
  }
  cv_.notify_all();
}

void Runner::worker() {
  for (;;) {
    std::string file;
    std::size_t index = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return done_ || !pending_.empty(); });
      if (pending_.empty()) return;
      index = pending_.front();
      pending_.pop();
      file = checks_[index].file;
    }
    const Clock::time_point t0 = Clock::now();
    std::string result = run_cvc5(options_.cvc5, file, options_.timeout_ms);
    const double dt = seconds_since(t0);
    std::lock_guard<std::mutex> lock(mutex_);
    checks_[index].cvc5 = std::move(result);
    checks_[index].seconds = dt;
  }
}

void Runner::prove(const Spec& spec, std::vector<Query> queries) {
  if (!selected(spec.name)) return;
  Verdict verdict = Verdict::proved;
  double total = 0.0;
  std::ostringstream details;
  bool replay_ok = true;
  for (const Query& q : queries) {
    z3::solver s = make_solver(spec.theory, options_.timeout_ms);
    z3::params p(ctx());
    p.set("timeout", options_.timeout_ms);
    s.set(p);
    for (const z3::expr& f : q.facts) s.add(f);
    const std::string file = options_.dump_dir + "/" + file_name(spec.name, q.tag);
    {
      std::ofstream out(file);
      out << "(set-logic " << logic(spec.theory) << ")\n" << s.to_smt2();
    }
    const Clock::time_point t0 = Clock::now();
    const z3::check_result r = s.check();
    const double dt = seconds_since(t0);
    total += dt;
    enqueue(CrossCheck{spec.name + (q.tag.empty() ? "" : "." + q.tag), file, answer(r),
                       spec.cvc5_required, "", 0.0});
    if (queries.size() > 1) {
      details << "    case " << std::left << std::setw(22) << q.tag << answer(r) << "  "
              << std::fixed << std::setprecision(2) << dt << " s\n";
    }
    if (r == z3::sat) {
      verdict = Verdict::refuted;
      details << "    counterexample" << (q.tag.empty() ? "" : " (" + q.tag + ")") << ":\n";
      if (q.replay) {
        const bool agree = q.replay(s.get_model(), details);
        if (!agree) {
          details << "    !! Symbolic and Concrete instantiations DISAGREE on this input\n";
          replay_ok = false;
        }
      }
      break;  // one counterexample is enough
    }
    if (r == z3::unknown) {
      verdict = Verdict::unknown;
      details << "    z3: unknown (" << s.reason_unknown() << ")\n";
    }
    if (r == z3::unsat && q.facts.size() + q.witness.size() >= 2) {
      z3::solver w = make_solver(spec.theory, options_.timeout_ms);
      w.set(p);
      for (std::size_t i = 0; i + 1 < q.facts.size(); ++i) w.add(q.facts[i]);
      for (const z3::expr& f : q.witness) w.add(f);
      const Clock::time_point w0 = Clock::now();
      const z3::check_result wr = w.check();
      total += seconds_since(w0);
      ++vacuity_checks_;
      if (wr == z3::unsat) {
        verdict = Verdict::unknown;
        details << "    VACUOUS" << (q.tag.empty() ? "" : " (" + q.tag + ")")
                << ": the hypotheses are unsatisfiable, the proof says nothing\n";
      } else if (wr == z3::unknown) {
        details << "    non-vacuity check" << (q.tag.empty() ? "" : " (" + q.tag + ")")
                << ": unknown (" << w.reason_unknown() << ")\n";
      }
    }
  }
  z3_seconds_ += total;

  const bool as_expected =
      (spec.expect == Expect::holds) ? verdict == Verdict::proved : verdict == Verdict::refuted;
  std::cout << std::left << std::setw(8) << verdict_name(verdict) << std::setw(36) << spec.name
            << std::right << std::fixed << std::setprecision(2) << std::setw(7) << total << " s  "
            << spec.claim;
  if (spec.expect == Expect::refuted) std::cout << "  [expected: refuted]";
  std::cout << requirements_of(spec.name) << "\n" << details.str() << std::flush;

  if (spec.expect == Expect::holds) {
    if (verdict == Verdict::proved) ++proved_;
    if (verdict == Verdict::refuted) ++refuted_;
    if (verdict == Verdict::unknown) ++unknown_;
  } else if (as_expected) {
    ++demos_ok_;
  }
  if (!as_expected || !replay_ok) {
    ++failures_;
    failed_.push_back(spec.name);
  }
}

void Runner::note(const Spec& spec, Verdict verdict, const std::string& details) {
  if (!selected(spec.name)) return;
  const bool as_expected =
      (spec.expect == Expect::holds) ? verdict == Verdict::proved : verdict == Verdict::refuted;
  std::cout << std::left << std::setw(8) << verdict_name(verdict) << std::setw(36) << spec.name
            << std::right << std::setw(7) << "-"
            << "    " << spec.claim;
  if (spec.expect == Expect::refuted) std::cout << "  [expected: refuted]";
  std::cout << requirements_of(spec.name) << "\n" << details << std::flush;
  if (spec.expect == Expect::holds) {
    if (verdict == Verdict::proved) ++proved_;
    if (verdict == Verdict::refuted) ++refuted_;
    if (verdict == Verdict::unknown) ++unknown_;
  } else if (as_expected) {
    ++demos_ok_;
  }
  if (!as_expected) {
    ++failures_;
    failed_.push_back(spec.name);
  }
}

void Runner::internal_error(const std::string& what) {
  std::cout << "INTERNAL ERROR: " << what << "\n";
  ++failures_;
  failed_.push_back("internal: " + what);
}

int Runner::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  cv_.notify_all();
  const Clock::time_point wait0 = Clock::now();
  if (thread_.joinable()) thread_.join();
  const double waited = seconds_since(wait0);

  int agree = 0, disagree = 0, cvc5_unknown = 0, cvc5_unknown_required = 0;
  double cvc5_total = 0.0;
  if (!options_.cvc5.empty()) {
    std::cout << "\ncvc5 cross-check (" << options_.cvc5 << ", --tlimit-per=" << options_.timeout_ms
              << " ms) of the SMT-LIB2 dumps in " << options_.dump_dir << ":\n";
    for (const CrossCheck& c : checks_) {
      cvc5_total += c.seconds;
      std::string status;
      const bool decided = c.cvc5 == "sat" || c.cvc5 == "unsat";
      if (decided && c.z3 != "unknown" && c.cvc5 != c.z3) {
        status = "DISAGREE";
        ++disagree;
        failed_.push_back("cvc5 disagrees: " + c.property);
      } else if (decided && c.cvc5 == c.z3) {
        status = "agree";
        ++agree;
      } else if (decided) {
        status = "cvc5 decided, z3 unknown";
        ++agree;
      } else {
        status = c.required ? "cvc5: unknown/timeout (REQUIRED)" : "cvc5: unknown/timeout";
        ++cvc5_unknown;
        if (c.required) {
          ++cvc5_unknown_required;
          failed_.push_back("cvc5 unknown on required: " + c.property);
        }
      }
      std::cout << "  " << std::left << std::setw(44) << c.property << " z3 " << std::setw(8)
                << c.z3 << " cvc5 " << std::setw(8) << c.cvc5 << std::right << std::fixed
                << std::setprecision(2) << std::setw(7) << c.seconds << " s  " << status << "\n";
    }
    std::cout << "cvc5 cross-check: " << agree << " agree, " << disagree << " disagree, "
              << cvc5_unknown << " unknown/timeout (" << cvc5_unknown_required
              << " of them required), cvc5 time " << std::setprecision(1) << cvc5_total
              << " s (in parallel; waited " << waited << " s after z3)\n";
  } else {
    std::cout << "\ncvc5 cross-check: skipped (no --cvc5)\n";
  }

  std::cout << "z3 proofs: " << proved_ << " proved, " << refuted_ << " refuted, time "
            << std::fixed << std::setprecision(1) << z3_seconds_ << " s";
  std::cout << " (" << unknown_ << " unknown; " << demos_ok_
            << " expected refutations demonstrated; " << vacuity_checks_
            << " hypothesis sets checked satisfiable)\n";
  const bool ok = failures_ == 0 && disagree == 0 && cvc5_unknown_required == 0;
  if (!ok) {
    std::cout << "FAILED:";
    for (const std::string& f : failed_) std::cout << " [" << f << "]";
    std::cout << "\n";
  }
  return ok ? 0 : 1;
}

}  // namespace mer::proofs
