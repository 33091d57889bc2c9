// tests/scenario/fuzz/scenario_fuzz.cpp — fuzzing the whole scenario path a user's file takes
// before a sol runs: the strict loader (parse_scenario), then the start-up `rover check` and
// `rover drive` share (check_start: parameters, faults, terrain, the Bullet rover placed and
// settled, the world index, the FCL ground truth, the flight software, one 8 Hz cycle).
//
// The property (what a user may rely on, SPEC.md "Exit status"): every input ends as loaded-and-
// startable or as bad input (exit 2); never a crash, a sanitizer report, a hang, an internal error
// (exit 1), or more memory than the cap — a bounded file must cost bounded resources.
//
// Two entry points, one target function:
//   * LLVMFuzzerTestOneInput, for libFuzzer (a clang build with -fsanitize=fuzzer; not built by
//     the default g++ build);
//   * main() (the default build, ctest `scenario_fuzz_smoke`, label fuzz): a seeded mutation fuzzer
//     over a seed corpus of valid scenarios. Each input runs in a forked child under an address
//     space cap (setrlimit RLIMIT_AS, --memory-mb) and a wall-clock limit (alarm, --timeout-s);
//     the parent classifies the child's end. Mutations are structure-aware: a number replaced by
//     an awkward value (huge, tiny, negative zero, just past a bound, NaN/inf spellings), a line
//     duplicated, dropped or moved, an alias fan-out appended to a list, a byte flipped, the text
//     cut short. Deterministic for a --seed; a failing input is saved under --artifacts and its
//     replay command printed. Not coverage-guided: it finds what its mutations reach.
//
//   scenario_fuzz --seconds 50 --seed 2006 --memory-mb 1536 --artifacts DIR
//   scenario_fuzz --replay FILE          # one input, in this process, exit 0 / 1
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace {

// 0: refused as bad input; 5: loaded and started; 1: an internal error (a RunError that is not
// bad input) — a failure of the property.
constexpr int kStarted = 5;
int run_one(std::string_view text) {
  const auto scenario = mer::sim::parse_scenario(text, "fuzz.yaml");
  if (!scenario) return 0;
  mer::sim::RunOptions options;
  options.max_sol_s = 0.0;
  const auto started = mer::sim::check_start(*scenario, options);
  if (!started && !started.error().bad_input()) {
    std::fprintf(stderr, "internal error: %s\n", started.error().text().c_str());
    return 1;
  }
  return started ? kStarted : 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (run_one(std::string_view(reinterpret_cast<const char*>(data), size)) != 0) std::abort();
  return 0;
}

#ifndef MER_LIBFUZZER
namespace {

namespace fs = std::filesystem;

// Small, quick to start: seed scenarios that reach every block of the schema.
const std::vector<std::string> kSeeds = {
    "name: seed-arcs\nseed: 7\nterrain:\n  size_m: [12, 8]\n  slope_deg: 5\n"
    "  hills:\n    - {x: 4, y: 1, radius_m: 2, height_m: 0.3}\n"
    "  rock_list:\n    - {x: 3, y: -2, diameter_m: 0.4, height_m: 0.2, shape: block}\n"
    "  soils:\n    - {x: 2, y: 2, radius_m: 1, slip: 0.4}\n"
    "rover: {x: 0, y: 0, heading_deg: 10}\n"
    "sequence:\n  - {cmd: ARC, length_m: 1, radius_m: 3, timeout_s: 60}\n"
    "  - {cmd: TURN_IN_PLACE, by_deg: 30}\n  - {cmd: WAIT, duration_s: 2}\n",
    "name: seed-goto\nseed: 3\nprofile: opportunity\nparams: {tilt_limit_deg: 25}\n"
    "terrain:\n  size_m: [14, 10]\n  rocks: {model: golombek-rapp, k: 0.05}\n"
    "rover: {x: 1, y: 0}\nsol: {start: \"11:00\", tod_limit: \"12:00\"}\n"
    "sequence:\n  - {cmd: GO_TO_WAYPOINT, x: 6, y: 1, tolerance_m: 0.5, mode: blind_goto}\n"
    "  - {cmd: KEEPOUT, add: [{x: 3, y: 3, radius_m: 1}]}\n"
    "realtime:\n  - {at_s: 30, cmd: STOP_DRIVING}\n"
    "faults:\n  - {at_s: 5, kind: imu_bias, magnitude: 0.5}\n"
    "  - {at_step: 2, kind: message_delay, magnitude: 2}\n"
    "expect: {hazard_contacts_max: 0}\n",
    "name: seed-faults\nterrain: {size_m: [10, 6], origin: [-3, -3]}\nrover: {x: 0, y: 0}\n"
    "sequence:\n  - {cmd: STEER, angles_deg: [10, 10, -10, -10]}\n  - {cmd: CAL_STEERING}\n"
    "  - {cmd: SET_PARAM, name: tilt_limit_deg, value: 20}\n"
    "faults:\n  - {at_s: 1, kind: motor_stall, target: wheel_rf, duration_s: 3}\n"
    "  - {at_s: 2, kind: pot_bad}\n  - {at_s: 3, kind: imu_spike, magnitude: 30}\n",
};

const std::vector<std::string> kAwkward = {
    "0", "-0", "-0.0", "1e-300", "-1e-300", "5e-324", "1e300", "-1e300", "1.7976931348623157e308",
    "1e309", ".nan", ".inf", "-.inf", "0.0004", "0.125", "0.1249", "4000", "10", "10.000001",
    "1e12", "1e15", "-1e5", "100000.0001", "101", "1000", "1001", "359.9", "361", "1e6", "1000001",
    "99999", "0.5", "2", "-1", "7", "18446744073709551615", "18446744073709551616", "0x10",
    "\"3\"", "[1, 2]", "{}", "~", "true", "1.5", "0.99", "1.01",
};

struct Mutator {
  std::mt19937_64 rng;
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); }

  static std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  static std::string join(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
  }

  // Offsets and lengths of the numbers in text.
  static std::vector<std::pair<std::size_t, std::size_t>> numbers(const std::string& t) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (std::size_t i = 0; i < t.size();) {
      const bool start = (std::isdigit(static_cast<unsigned char>(t[i])) != 0 || t[i] == '-') &&
                         (i == 0 || t[i - 1] == ' ' || t[i - 1] == '[' || t[i - 1] == ',');
      if (!start) {
        ++i;
        continue;
      }
      std::size_t j = i + 1;
      while (j < t.size() && (std::isalnum(static_cast<unsigned char>(t[j])) != 0 || t[j] == '.' ||
                              t[j] == '-' || t[j] == '+')) {
        ++j;
      }
      out.emplace_back(i, j - i);
      i = j;
    }
    return out;
  }

  std::string mutate(std::string text) {
    const std::size_t rounds = 1 + pick(3);
    for (std::size_t r = 0; r < rounds; ++r) {
      switch (pick(8)) {
        case 0:
        case 1:
        case 2: {  // a number becomes an awkward value
          const auto nums = numbers(text);
          if (nums.empty()) break;
          const auto [at, len] = nums[pick(nums.size())];
          text.replace(at, len, kAwkward[pick(kAwkward.size())]);
          break;
        }
        case 3: {  // a line duplicated (a duplicate key, or one more list item)
          auto lines = lines_of(text);
          if (lines.empty()) break;
          const std::size_t i = pick(lines.size());
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
          text = join(lines);
          break;
        }
        case 4: {  // a line dropped or moved
          auto lines = lines_of(text);
          if (lines.size() < 2) break;
          const std::size_t i = pick(lines.size());
          const std::string l = lines[i];
          lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
          if ((rng() & 1U) != 0U) lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())), l);
          text = join(lines);
          break;
        }
        case 5: {  // an alias fan-out: one anchored item repeated many times in a list
          auto lines = lines_of(text);
          for (std::size_t i = 0; i < lines.size(); ++i) {
            if (lines[i].rfind("    - {", 0) != 0 || lines[i].find('&') != std::string::npos) continue;
            lines[i] = "    - &a" + lines[i].substr(5);
            const std::size_t copies = std::size_t{1} << (3 + pick(12));  // 8 .. 16384
            lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i + 1), copies, "    - *a");
            break;
          }
          text = join(lines);
          break;
        }
        case 6:  // a byte flipped
          if (!text.empty()) text[pick(text.size())] = static_cast<char>(rng() & 0xFFU);
          break;
        case 7:  // cut short
          if (!text.empty()) text.resize(pick(text.size()));
          break;
        default: break;
      }
    }
    return text;
  }
};

struct Options {
  double seconds = 50.0;
  std::uint64_t seed = 2006;
  std::uint64_t memory_mb = 1536;
  unsigned timeout_s = 30;
  fs::path artifacts = "scenario_fuzz_artifacts";
  std::string replay;
};

enum class End { refused, started, internal_error, crash, hang, out_of_memory };

const char* name(End e) {
  switch (e) {
    case End::refused: return "refused as bad input";
    case End::started: return "started";
    case End::internal_error: return "internal error (exit 1)";
    case End::crash: return "crash";
    case End::hang: return "hang (timeout)";
    case End::out_of_memory: return "out of memory (std::bad_alloc under the cap)";
  }
  return "?";
}

End run_in_child(const std::string& text, const Options& o) {
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child < 0) {
    std::perror("fork");
    std::exit(2);
  }
  if (child == 0) {
    const rlimit cap{o.memory_mb << 20U, o.memory_mb << 20U};
    ::setrlimit(RLIMIT_AS, &cap);
    ::alarm(o.timeout_s);
    try {
      ::_exit(run_one(text));
    } catch (const std::bad_alloc&) {
      ::_exit(3);
    }
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  if (WIFEXITED(status)) {
    switch (WEXITSTATUS(status)) {
      case 0: return End::refused;
      case kStarted: return End::started;
      case 1: return End::internal_error;
      case 3: return End::out_of_memory;
      default: return End::crash;
    }
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM) return End::hang;
  return End::crash;
}

int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "scenario_fuzz: %s needs a value\n", argv[i]);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--seconds") {
      o.seconds = std::stod(value());
    } else if (a == "--seed") {
      o.seed = std::stoull(value());
    } else if (a == "--memory-mb") {
      o.memory_mb = std::stoull(value());
    } else if (a == "--timeout-s") {
      o.timeout_s = static_cast<unsigned>(std::stoul(value()));
    } else if (a == "--artifacts") {
      o.artifacts = value();
    } else if (a == "--replay") {
      o.replay = value();
    } else {
      std::fprintf(stderr, "scenario_fuzz: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int rc = parse(argc, argv, o); rc != 0) return rc;
  if (!o.replay.empty()) {
    std::ifstream in(o.replay, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return run_one(text);
  }
  Mutator m{std::mt19937_64(o.seed)};
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::size_t runs = 0;
  std::size_t startable = 0;
  for (std::size_t i = 0; elapsed() < o.seconds; ++i) {
    // The seeds themselves first, then mutants of a seed.
    const std::string text = i < kSeeds.size() ? kSeeds[i] : m.mutate(kSeeds[m.pick(kSeeds.size())]);
    const End end = run_in_child(text, o);
    ++runs;
    if (end == End::started) ++startable;
    if (end != End::started && end != End::refused) {
      fs::create_directories(o.artifacts);
      const fs::path file = o.artifacts / ("scenario-" + std::to_string(o.seed) + "-" + std::to_string(i) + ".yaml");
      std::ofstream(file, std::ios::binary) << text;
      std::printf("scenario_fuzz: FAILED (%s) on input %zu (seed %llu): saved %s\n"
                  "replay: %s --replay %s\n",
                  name(end), i, static_cast<unsigned long long>(o.seed), file.c_str(), argv[0], file.c_str());
      return 1;
    }
    if (i < kSeeds.size() && end != End::started) {  // the seeds must reach the start-up
      const auto s = mer::sim::parse_scenario(text, "seed.yaml");
      std::printf("scenario_fuzz: seed %zu does not start: %s\n", i,
                  s ? mer::sim::check_start(*s, {}).error().text().c_str() : s.error().text().c_str());
      return 1;
    }
  }
  std::printf("scenario_fuzz: %zu inputs (%zu started, %zu refused as bad input) in %.1f s (%.1f per s), "
              "seed %llu, memory cap %llu MB, timeout %u s: no crash, hang, internal error or out-of-memory\n",
              runs, startable, runs - startable, elapsed(), static_cast<double>(runs) / elapsed(), static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(o.memory_mb), o.timeout_s);
  return 0;
}
#endif
