// kernel_to_promela — writes the kernel's reachable abstract transition relation as a Promela
// model (proofs/spin/README.md). Nothing is edited by hand between the code and SPIN:
//
//   1. explore: the exhaustive explorer (tests/kernel/exhaustive) steps the real
//      mer::kernel::step over every reachable abstract state × every representative event;
//   2. project: each transition keeps its event class (which environment process may send it) and
//      its observable labels (admit, stop, fault type and class, completion outcomes, veto, NaN in
//      the event, delivered at a deadline); events of one class that lead to the same successor
//      with the same labels are one Promela transition;
//   3. quotient: states are merged by strong bisimulation over (mode, resources OK) and the
//      labelled transitions — which preserves every LTL/CTL* property over those labels, so SPIN
//      checks the same properties on a smaller graph;
//   4. write: numbered states, per (state, class) a range of (successor, labels) in C lookup
//      tables (c_decl), a KSTEP(class) macro that takes one transition, then the environment
//      (env.pml) and the LTL properties (specs/kernel.ltl), verbatim.
//
//   kernel_to_promela --env env.pml --ltl kernel.ltl --out kernel.pml --tables kernel_tables.h
//                     [--states states.txt] [--no-quotient]
// (pan.c includes kernel_tables.h: compile it with -I<the directory holding it>.)
// Exit status: 0 written (even when the explorer found violations: SPIN must see them too),
// 2 bad arguments or unreadable input, 1 internal error.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "explorer.hpp"

namespace {

using mer::kernel::ModeId;
using namespace mer::kernel::exhaustive;

struct Args {
  std::string env, ltl, out, tables, states;
  bool quotient = true;
};

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    if (k == "--env") {
      if (!value(a.env)) return false;
    } else if (k == "--ltl") {
      if (!value(a.ltl)) return false;
    } else if (k == "--out") {
      if (!value(a.out)) return false;
    } else if (k == "--tables") {
      if (!value(a.tables)) return false;
    } else if (k == "--states") {
      if (!value(a.states)) return false;
    } else if (k == "--no-quotient") {
      a.quotient = false;
    } else {
      return false;
    }
  }
  return !a.env.empty() && !a.ltl.empty() && !a.out.empty() && !a.tables.empty();
}

bool slurp(const std::string& path, std::string& text) {
  std::ifstream in(path);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

// ---- the labelled graph and its bisimulation quotient ---------------------------------------

struct StateLabel {
  std::uint8_t mode;
  bool res_ok;
};

StateLabel state_label(AbstractKey k) {
  const KeyFields f = decode(k);
  const bool ok = f.sw_enabled && f.arb_granted && f.acm_ok_to_drive && f.idd_stowed &&
                  (!f.tables_enabled || f.tables_ok);
  return {static_cast<std::uint8_t>(f.mode), ok};
}

struct Graph {
  std::vector<StateLabel> label;              // per state
  std::vector<std::vector<Edge>> out;         // per state, sorted, unique
  std::vector<std::uint32_t> representative;  // per state: an explored state it stands for
};

// Coarsest stable partition by signature refinement: block(s) := (block(s), {(class, labels,
// block(t)) : s → t}) until the number of blocks stops growing. Blocks are numbered by their
// smallest member, so the initial state (0) is block 0 and the output is deterministic.
Graph quotient(const Result& r) {
  const std::size_t n = r.states;
  std::vector<std::uint32_t> block(n);
  {
    std::map<std::pair<std::uint8_t, bool>, std::uint32_t> ids;
    for (std::size_t s = 0; s < n; ++s) {
      const StateLabel l = state_label(r.keys[s]);
      block[s] =
          ids.emplace(std::make_pair(l.mode, l.res_ok), static_cast<std::uint32_t>(ids.size()))
              .first->second;
    }
  }
  std::size_t blocks = 0;
  std::vector<std::uint64_t> sig;
  for (;;) {
    std::map<std::vector<std::uint64_t>, std::uint32_t> ids;
    std::vector<std::uint32_t> next(n);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> first_member;
    for (std::size_t s = 0; s < n; ++s) {
      sig.clear();
      sig.push_back(block[s]);
      for (const Edge& e : r.out[s]) {
        sig.push_back((static_cast<std::uint64_t>(e.cls) << 56U) |
                      (static_cast<std::uint64_t>(e.labels) << 28U) | block[e.to]);
      }
      std::sort(sig.begin() + 1, sig.end());
      sig.erase(std::unique(sig.begin() + 1, sig.end()), sig.end());
      next[s] = ids.emplace(sig, static_cast<std::uint32_t>(ids.size())).first->second;
    }
    const bool stable = ids.size() == blocks;
    blocks = ids.size();
    block = std::move(next);
    if (stable) break;
  }
  // Renumber by smallest member.
  std::vector<std::uint32_t> renum(blocks, UINT32_MAX);
  std::uint32_t count = 0;
  Graph g;
  for (std::size_t s = 0; s < n; ++s) {
    if (renum[block[s]] == UINT32_MAX) {
      renum[block[s]] = count++;
      g.representative.push_back(static_cast<std::uint32_t>(s));
      g.label.push_back(state_label(r.keys[s]));
    }
  }
  g.out.resize(count);
  for (std::uint32_t b = 0; b < count; ++b) {
    std::vector<Edge> edges;
    for (const Edge& e : r.out[g.representative[b]])
      edges.push_back(Edge{renum[block[e.to]], e.labels, e.cls});
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    g.out[b] = std::move(edges);
  }
  return g;
}

Graph identity(const Result& r) {
  Graph g;
  for (std::size_t s = 0; s < r.states; ++s) {
    g.label.push_back(state_label(r.keys[s]));
    g.representative.push_back(static_cast<std::uint32_t>(s));
  }
  g.out = r.out;
  return g;
}

// ---- writing --------------------------------------------------------------------------------

template <class T>
void table(std::ostream& os, const char* type, const char* name, const std::vector<T>& v) {
  os << "static const " << type << " " << name << "[" << std::max<std::size_t>(v.size(), 1U)
     << "] = {";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i % 16U == 0U) os << "\n    ";
    os << static_cast<unsigned long long>(v[i]) << (i + 1U < v.size() ? "," : "");
  }
  if (v.empty()) os << "0";
  os << "\n};\n";
}

std::string basename(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1U);
}

void write_model(std::ostream& os, std::ostream& tables, const Result& r, const Graph& g,
                 const std::string& env, const std::string& ltl, const Args& a) {
  const std::size_t nstates = g.out.size();
  std::vector<std::uint32_t> off;
  std::vector<std::uint32_t> to;
  std::vector<std::uint32_t> lab;
  std::size_t max_branch = 1;
  off.push_back(0);
  for (std::size_t s = 0; s < nstates; ++s) {
    for (std::size_t c = 0; c < kEventClassCount; ++c) {
      std::size_t here = 0;
      for (const Edge& e : g.out[s]) {
        if (static_cast<std::size_t>(e.cls) != c) continue;
        to.push_back(e.to);
        lab.push_back(e.labels);
        ++here;
      }
      max_branch = std::max(max_branch, here);
      off.push_back(static_cast<std::uint32_t>(to.size()));
    }
  }
  std::vector<std::uint8_t> mode;
  std::vector<std::uint8_t> resok;
  for (const StateLabel& l : g.label) {
    mode.push_back(l.mode);
    resok.push_back(l.res_ok ? 1U : 0U);
  }

  os << "/* kernel.pml — GENERATED by kernel_to_promela (proofs/spin) from mer::kernel::step.\n"
     << " * Do not edit: it is rebuilt whenever the kernel, env.pml or specs/kernel.ltl changes.\n"
     << " *\n"
     << " * explored:  " << r.states << " abstract states, " << r.transitions
     << " transitions stepped, " << r.alphabet << " events in the alphabet, " << r.violation_count
     << " invariant violations\n"
     << " * projected: " << r.edges << " (state, class, successor, labels) edges\n"
     << " * model:     " << nstates << " states"
     << (a.quotient ? " (strong-bisimulation quotient)" : "") << ", " << to.size()
     << " transitions, at most " << max_branch << " per (state, class)\n"
     << " */\n\n";
  os << "/* ---- constants ---- */\n"
     << "#define KS_STATES " << nstates << "\n"
     << "#define KS_CLASSES " << kEventClassCount << "\n";
  for (std::size_t c = 0; c < kEventClassCount; ++c) {
    std::string n(name(static_cast<EventClass>(c)));
    std::transform(n.begin(), n.end(), n.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
    os << "#define C_" << n << " " << c << "\n";
  }
  os << "#define C_NONE " << kEventClassCount << "   /* before the first event */\n"
     << "#define M_IDLE 0\n#define M_LATCHED 1\n#define M_STATIONARY 2\n#define M_MOVING 3\n"
     << "#define O_NONE 0\n#define O_SUCCESS 1\n#define O_GOAL 2\n#define O_MOTION 3\n#define "
        "O_VETOED 4\n"
     << "#define FC_NONE 0\n#define FC_GOAL 1\n#define FC_MOTION 2\n#define F_NONE 0\n";
  for (std::size_t f = 0; f < mer::kernel::kFaultTypeCount; ++f) {
    os << "#define F_" << mer::kernel::name(static_cast<mer::kernel::FaultType>(f)) << " " << f + 1U
       << "\n";
  }
  os << "\n/* ---- the transition relation: state s, class c -> entries ks_off[s*KS_CLASSES+c] ..\n"
     << " *      ks_off[s*KS_CLASSES+c+1]-1 of (ks_to, ks_lab); ks_lab packs the labels:\n"
     << " *      bit 0 admit, 1 stop, 2 veto, 3 nonfinite, 4 progress, 5-9 fault, 10-11 fclass,\n"
     << " *      12-14 cmp_new, 15-17 cmp_act, 18 zone_ahead, 19 breach, 20 due ---- */\n"
     << "c_decl {\n  \\#include \"" << basename(a.tables) << "\"\n}\n\n";
  tables << "/* " << basename(a.tables) << " — GENERATED by kernel_to_promela with "
         << basename(a.out)
         << ": the kernel's transition relation as C lookup tables (SPIN bounds inline c_decl "
            "text). */\n";
  table(tables, "unsigned int", "ks_off", off);
  table(tables, "unsigned int", "ks_to", to);
  table(tables, "unsigned int", "ks_lab", lab);
  table(tables, "unsigned char", "ks_mode", mode);
  table(tables, "unsigned char", "ks_resok", resok);
  const char* kstype = nstates <= 32767U ? "short" : "int";
  os << "/* ---- the kernel's observable state, set by every KSTEP ---- */\n"
     << kstype << " ks = 0;              /* kernel state number (0: the initial state) */\n"
     << "byte kmode = " << static_cast<int>(g.label[0].mode)
     << ";            /* mode after the last step */\n"
     << "byte pmode = " << static_cast<int>(g.label[0].mode)
     << ";            /* mode before it */\n"
     << "bool res_ok = " << (g.label[0].res_ok ? "true" : "false")
     << ";         /* every resource OK after it */\n"
     << "bool pre_res_ok = " << (g.label[0].res_ok ? "true" : "false")
     << ";     /* ... before it */\n"
     << "byte cls = C_NONE;        /* class of the last event */\n"
     << "bool admit;               /* AdmitMotion */\n"
     << "bool stop_all;            /* StopAllMotors */\n"
     << "bool vetoed;              /* a Veto action */\n"
     << "bool nonfinite;           /* the event carried a NaN/inf */\n"
     << "bool progress;            /* delivered at or past a deadline of the active command */\n"
     << "byte fault;               /* F_*: the FaultRaised type */\n"
     << "byte fclass;              /* FC_* */\n"
     << "byte cmp_new;             /* O_*: completion of the arriving ground command */\n"
     << "byte cmp_act;             /* O_*: completion of the command active before the step */\n"
     << "bool zone_ahead;          /* a real-time zone on the rest of the primitive that ran */\n"
     << "bool breach;              /* a sample breaching an enabled reactive limit (command ran) */\n"
     << "bool due;                 /* a deadline of the command that ran was due at the event */\n"
     << "byte ks_nb;               /* scratch: transitions available (0 between steps) */\n"
     << "byte ks_br;               /* scratch: the one taken (0 between steps) */\n\n";
  os << "#define KS_BASE(c) (now.ks * KS_CLASSES + (c))\n";
  os << "/* KSTEP(c): one kernel transition on an event of class c, chosen nondeterministically "
        "among\n"
     << " * the (successor, labels) the class offers here; not executable when it offers none. "
        "*/\n";
  os << "#define KSTEP(c) \\\n"
     << "  c_expr { ks_off[KS_BASE(c) + 1] > ks_off[KS_BASE(c)] } -> \\\n"
     << "  c_code { now.ks_nb = (unsigned char) (ks_off[KS_BASE(c) + 1] - ks_off[KS_BASE(c)]); }; "
        "\\\n"
     << "  if \\\n"
     << "  :: ks_br = 0 \\\n";
  for (std::size_t b = 1; b < max_branch; ++b)
    os << "  :: (ks_nb > " << b << ") -> ks_br = " << b << " \\\n";
  os << "  fi; \\\n"
     << "  c_code { unsigned int i_ = ks_off[KS_BASE(c)] + now.ks_br; unsigned int l_ = "
        "ks_lab[i_]; \\\n"
     << "    now.pmode = now.kmode; now.pre_res_ok = now.res_ok; now.cls = (c); \\\n"
     << "    now.ks = ks_to[i_]; now.kmode = ks_mode[now.ks]; now.res_ok = ks_resok[now.ks]; \\\n"
     << "    now.admit = l_ & 1u; now.stop_all = (l_ >> 1) & 1u; now.vetoed = (l_ >> 2) & 1u; \\\n"
     << "    now.nonfinite = (l_ >> 3) & 1u; now.progress = (l_ >> 4) & 1u; \\\n"
     << "    now.fault = (l_ >> 5) & 31u; now.fclass = (l_ >> 10) & 3u; \\\n"
     << "    now.cmp_new = (l_ >> 12) & 7u; now.cmp_act = (l_ >> 15) & 7u; \\\n"
     << "    now.zone_ahead = (l_ >> 18) & 1u; now.breach = (l_ >> 19) & 1u; now.due = (l_ >> 20) & 1u; \\\n"
     << "    now.ks_nb = 0; now.ks_br = 0; }\n\n";
  os << "/* ==== the environment: proofs/spin/env.pml, verbatim ==== */\n" << env << "\n";
  os << "/* ==== the properties: specs/kernel.ltl, verbatim ==== */\n" << ltl << "\n";
}

void write_states(std::ostream& os, const Result& r, const Graph& g) {
  os << "# kernel model states: number, the explored abstract state it stands for, and the\n"
     << "# shortest event sequence from the initial state that reaches it.\n";
  for (std::size_t b = 0; b < g.out.size(); ++b) {
    const std::uint32_t s = g.representative[b];
    os << b << "\t" << describe(r.keys[s]) << "\n\t";
    for (const std::string& e : r.trace_to(s)) os << " " << e << ";";
    os << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse(argc, argv, a)) {
    std::cerr << "usage: kernel_to_promela --env env.pml --ltl kernel.ltl --out kernel.pml "
                 "--tables kernel_tables.h [--states states.txt] [--no-quotient]\n";
    return 2;
  }
  std::string env;
  std::string ltl;
  if (!slurp(a.env, env)) {
    std::cerr << "kernel_to_promela: cannot read " << a.env << "\n";
    return 2;
  }
  if (!slurp(a.ltl, ltl)) {
    std::cerr << "kernel_to_promela: cannot read " << a.ltl << "\n";
    return 2;
  }
  const Result r = explore(Options{});
  if (r.states == 0U) {
    std::cerr << "kernel_to_promela: exploration failed\n";
    return 1;
  }
  if (r.violation_count > 0U) {
    std::cerr << "kernel_to_promela: warning: the explorer found " << r.violation_count
              << " invariant violations (tests/kernel/exhaustive reports them); writing the model "
                 "anyway\n";
  }
  const Graph g = a.quotient ? quotient(r) : identity(r);
  {
    std::ofstream out(a.out);
    std::ofstream tables(a.tables);
    write_model(out, tables, r, g, env, ltl, a);
    if (!out || !tables) {
      std::cerr << "kernel_to_promela: cannot write " << a.out << " or " << a.tables << "\n";
      return 2;
    }
  }
  if (!a.states.empty()) {
    std::ofstream out(a.states);
    write_states(out, r, g);
  }
  std::size_t transitions = 0;
  for (const auto& e : g.out) transitions += e.size();
  std::cout << "kernel_to_promela: explored " << r.states << " states, " << r.transitions
            << " transitions (" << r.seconds << " s); model " << g.out.size() << " states, "
            << transitions << " transitions -> " << a.out << "\n";
  return 0;
}
