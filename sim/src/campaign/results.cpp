// results.cpp — runs.jsonl lines, summary.json, the printed table and campaign.html
// (campaign/results.hpp). nlohmann-json stays in this file.
#include "mer/sim/campaign/results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "mer/platform/math.hpp"
#include "mer/sim/outputs/text.hpp"
#include "outputs/svg_plot.hpp"

namespace mer::sim::campaign {

namespace {

using Json = nlohmann::ordered_json;

Json fault_json(const FaultSpec& f) {
  Json j;
  if (f.at_s) j["at_s"] = *f.at_s;
  if (f.at_step) j["at_step"] = *f.at_step;
  j["kind"] = std::string(name(f.kind));
  if (!f.target.empty()) j["target"] = f.target;
  if (f.duration_s) j["duration_s"] = *f.duration_s;
  if (f.magnitude) j["magnitude"] = *f.magnitude;
  return j;
}

Json row_json(const TelemetryRow& r) {
  return Json::array({r.t_s, r.true_pose.x_m, r.true_pose.y_m, math::rad_to_deg(r.true_pose.heading_rad), r.tilt_deg,
                      r.north_tilt_deg, r.rocker_deg, r.bogie_left_deg, r.bogie_right_deg, r.steer_deg[0],
                      r.steer_deg[1], r.steer_deg[2], r.steer_deg[3], r.motors_powered,
                      std::string(kernel::name(r.kernel_mode))});
}

RunResultClass classify(const RunFacts& f) {
  if (f.record == nullptr) return RunResultClass::error;
  if (!f.violations.empty()) return RunResultClass::violation;
  const std::size_t n = f.scenario->sequence.size();
  for (std::size_t i = 0; i < n && i < f.record->commands.size(); ++i) {
    if (f.record->commands[i].outcome != CommandOutcome::success) return RunResultClass::fault;
  }
  return RunResultClass::pass;
}

std::string first_outcome(const RunFacts& f) {
  if (f.record == nullptr) return "not_run";
  const std::size_t n = f.scenario->sequence.size();
  for (std::size_t i = 0; i < n && i < f.record->commands.size(); ++i) {
    if (f.record->commands[i].outcome != CommandOutcome::success) return std::string(name(f.record->commands[i].outcome));
  }
  return "success";
}

struct ParsedRun {
  Json j;
  RunKey key;
  std::string text;
};

std::string jstr(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}
double jnum(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : 0.0;
}

double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

const char* result_colour(const std::string& r) {
  if (r == "pass") return "#2e8b57";
  if (r == "fault") return "#e0a020";
  if (r == "violation") return "#c8372d";
  return "#777777";
}

// campaign.html's four figures, each an inline SVG (no scripts, no outside files).
std::string success_grid(const std::vector<ParsedRun>& runs) {
  std::map<std::string, std::vector<const ParsedRun*>> by_file;
  for (const ParsedRun& r : runs) by_file[r.key.file].push_back(&r);
  constexpr int kCell = 10;
  constexpr int kPerRow = 70;
  int rows = 0;
  for (const auto& [file, list] : by_file) rows += 1 + static_cast<int>((list.size() + kPerRow - 1) / kPerRow);
  const int h = 30 + rows * (kCell + 4) + 10;
  std::string s = svg::svg_open(svg::kPlotW, h, "Success by seed");
  s += R"(<text x="8" y="18" font-size="13" font-weight="bold">Success by seed: a cell a run in run order )"
       "(green pass, amber fault, red violation, grey error)</text>\n";
  int y = 30;
  for (const auto& [file, list] : by_file) {
    s += R"(<text x="8" y=")" + std::to_string(y + kCell) + R"(" font-size="11">)" + html_escape(file) + "</text>\n";
    y += kCell + 4;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const int x = 8 + static_cast<int>(i % kPerRow) * kCell;
      if (i > 0 && i % kPerRow == 0) y += kCell + 4;
      const std::string result = jstr(list[i]->j, "result");
      s += R"(<rect class="run" x=")" + std::to_string(x) + R"(" y=")" + std::to_string(y) + R"(" width=")" +
           std::to_string(kCell - 1) + R"(" height=")" + std::to_string(kCell) + R"(" fill=")" + result_colour(result) +
           R"("><title>run )" + std::to_string(list[i]->key.run) + " seed " + std::to_string(list[i]->key.seed) + ": " +
           result + "</title></rect>\n";
    }
    y += kCell + 4;
  }
  return s + "</svg>\n";
}

std::string histogram(const std::vector<double>& distances) {
  svg::Axes a;
  a.top = 30;
  const double hi = distances.empty() ? 1.0 : std::max(1e-3, *std::max_element(distances.begin(), distances.end()));
  a.x = svg::nice_range({0.0, hi});
  constexpr int kBins = 20;
  std::array<int, kBins> bins{};
  for (const double d : distances) {
    const int b = std::clamp(static_cast<int>((d - a.x.lo) / (a.x.hi - a.x.lo) * kBins), 0, kBins - 1);
    ++bins[static_cast<std::size_t>(b)];
  }
  a.y = svg::nice_range({0.0, static_cast<double>(std::max(1, *std::max_element(bins.begin(), bins.end())))});
  std::string s = svg::svg_open(svg::kPlotW, a.svg_height(), "Distance histogram");
  s += svg::svg_axes(a, "Distance driven (true), runs per bin", "distance (m)", "runs");
  const double w = (a.x.hi - a.x.lo) / kBins;
  for (int b = 0; b < kBins; ++b) {
    if (bins[static_cast<std::size_t>(b)] == 0) continue;
    const double x0 = a.px(a.x.lo + b * w);
    const double x1 = a.px(a.x.lo + (b + 1) * w);
    const double y0 = a.py(bins[static_cast<std::size_t>(b)]);
    s += R"(<rect class="bar" x=")" + svg::num(x0, 1) + R"(" y=")" + svg::num(y0, 1) + R"(" width=")" +
         svg::num(std::max(1.0, x1 - x0 - 1), 1) + R"(" height=")" + svg::num(a.py(0) - y0, 1) + R"(" fill="#4a7ab5"/>)" + "\n";
  }
  return s + "</svg>\n";
}

std::string scatter(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                    const std::vector<std::tuple<double, double, std::string, std::string>>& pts, bool equal_aspect) {
  svg::Series all;
  for (const auto& p : pts) all.points.push_back({std::get<0>(p), std::get<1>(p)});
  svg::Axes a;
  a.top = 30;
  a.x = svg::nice_range(svg::data_range({all}, 0));
  a.y = svg::nice_range(svg::data_range({all}, 1));
  if (equal_aspect) svg::equalise_aspect(a);
  std::string s = svg::svg_open(svg::kPlotW, a.svg_height(), title);
  s += svg::svg_axes(a, title, xlabel, ylabel);
  for (const auto& [x, y, colour, tip] : pts) {
    s += R"(<circle class="pt" cx=")" + svg::num(a.px(x), 1) + R"(" cy=")" + svg::num(a.py(y), 1) + R"(" r="3" fill=")" +
         colour + R"("><title>)" + html_escape(tip) + "</title></circle>\n";
  }
  return s + "</svg>\n";
}

std::string kind_colour(const std::string& kind) {
  static constexpr std::array<const char*, 8> kPalette = {"#c8372d", "#4a7ab5", "#2e8b57", "#e0a020",
                                                          "#8a4fb5", "#1f9bb0", "#b5651d", "#555555"};
  std::size_t h = 0;
  for (const char c : kind) h = h * 31 + static_cast<unsigned char>(c);
  return kPalette[h % kPalette.size()];
}

std::string campaign_html(const std::vector<ParsedRun>& runs, const Json& summary, const std::string& table) {
  std::vector<double> distances;
  std::vector<std::tuple<double, double, std::string, std::string>> ends;
  std::vector<std::tuple<double, double, std::string, std::string>> onsets;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Json& j = runs[i].j;
    const std::string result = jstr(j, "result");
    distances.push_back(jnum(j, "distance_m"));
    if (j.contains("end") && j["end"].is_array() && j["end"].size() == 2) {
      ends.emplace_back(j["end"][0].get<double>(), j["end"][1].get<double>(), result_colour(result),
                        runs[i].key.file + " run " + std::to_string(runs[i].key.run) + ": " + result);
    }
    if (j.contains("faults_injected")) {
      for (const Json& f : j["faults_injected"]) {
        if (!f.contains("at_s")) continue;
        const std::string kind = f.value("kind", "");
        onsets.emplace_back(f["at_s"].get<double>(), static_cast<double>(i), kind_colour(kind),
                            kind + " at " + svg::num(f["at_s"].get<double>(), 1) + " s, run " +
                                std::to_string(runs[i].key.run));
      }
      for (const Json& t : j.value("faults_reported_at", Json::array())) {
        if (t.is_array() && t.size() == 2) {
          onsets.emplace_back(t[1].get<double>(), static_cast<double>(i) + 0.35, "#000000",
                              "reported " + t[0].get<std::string>() + " at " + svg::num(t[1].get<double>(), 1) + " s");
        }
      }
    }
  }
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>rover campaign</title>\n"
                  "<style>body{font-family:sans-serif;margin:1.5em;color:#222;max-width:1100px}"
                  "pre{background:#f6f6f6;padding:8px;font-size:12px;overflow-x:auto}figure{margin:1em 0}</style>\n"
                  "</head>\n<body>\n<h1>rover campaign</h1>\n";
  h += "<p>" + std::to_string(summary["runs"].get<std::uint64_t>()) + " runs, " +
       std::to_string(summary["passed"].get<std::uint64_t>()) + " passed. The table as printed:</p>\n<pre>" +
       html_escape(table) + "</pre>\n";
  h += "<figure id=\"success\">" + success_grid(runs) + "</figure>\n";
  h += "<figure id=\"distance\">" + histogram(distances) + "</figure>\n";
  h += "<figure id=\"ends\">" + scatter("End points (true, site frame)", "x (m)", "y (m)", ends, true) + "</figure>\n";
  std::set<std::string> kinds;
  for (const auto& o : onsets) {
    const std::string& tip = std::get<3>(o);
    if (!tip.starts_with("reported ")) kinds.insert(tip.substr(0, tip.find(' ')));
  }
  h += "<p>fault kinds:";
  for (const std::string& k : kinds) h += " <span style=\"color:" + kind_colour(k) + "\">&#9679; " + html_escape(k) + "</span>";
  h += " <span>&#9679; reported (black)</span></p>\n";
  h += "<figure id=\"faults\">" +
       scatter("Faults over time (coloured: injected, by kind; black: reported by the flight software)",
               "time (s)", "run (in summary order)", onsets, false) +
       "</figure>\n";
  return h + "</body>\n</html>\n";
}

std::string table_text(const Json& s) {
  std::string t;
  std::array<char, 256> b{};
  const auto line = [&](const char* fmt, auto... v) {
    std::snprintf(b.data(), b.size(), fmt, v...);
    t += b.data();
  };
  const auto& w = s["success_wilson95"];
  line("runs %llu: pass %llu, fault %llu, violation %llu, error %llu\n",
       static_cast<unsigned long long>(s["runs"].get<std::uint64_t>()),
       static_cast<unsigned long long>(s["results"]["pass"].get<std::uint64_t>()),
       static_cast<unsigned long long>(s["results"]["fault"].get<std::uint64_t>()),
       static_cast<unsigned long long>(s["results"]["violation"].get<std::uint64_t>()),
       static_cast<unsigned long long>(s["results"]["error"].get<std::uint64_t>()));
  line("success rate %.1f %%  (95 %% Wilson interval %.1f - %.1f %%)\n", 100.0 * s["success_rate"].get<double>(),
       100.0 * w[0].get<double>(), 100.0 * w[1].get<double>());
  const auto& d = s["distance_m"];
  line("distance (m): min %.1f  p10 %.1f  median %.1f  p90 %.1f  max %.1f  mean %.1f\n", d["min"].get<double>(),
       d["p10"].get<double>(), d["median"].get<double>(), d["p90"].get<double>(), d["max"].get<double>(),
       d["mean"].get<double>());
  t += "faults reported:";
  if (s["fault_types"].empty()) t += " none";
  for (const auto& [k, v] : s["fault_types"].items()) line(" %s %llu", k.c_str(), static_cast<unsigned long long>(v.get<std::uint64_t>()));
  t += "\nfaults injected:";
  if (s["injected_faults"].empty()) t += " none";
  for (const auto& [k, v] : s["injected_faults"].items()) line(" %s %llu", k.c_str(), static_cast<unsigned long long>(v.get<std::uint64_t>()));
  t += "\nmonitor violations:";
  for (const auto& [k, v] : s["monitor_violations"].items()) line(" %s %llu", k.c_str(), static_cast<unsigned long long>(v.get<std::uint64_t>()));
  t += "\nslowest runs (wall s):";
  for (const auto& r : s["timing"]["slowest"]) {
    line(" %s#%llu %.2f", r["file"].get<std::string>().c_str(), static_cast<unsigned long long>(r["run"].get<std::uint64_t>()),
         r["wall_s"].get<double>());
  }
  t += "\n";
  return t;
}

}  // namespace

std::string_view name(RunResultClass r) noexcept {
  switch (r) {
    case RunResultClass::pass: return "pass";
    case RunResultClass::fault: return "fault";
    case RunResultClass::violation: return "violation";
    case RunResultClass::error: return "error";
  }
  return "?";
}

std::string run_line(const RunFacts& facts) {
  Json j;
  j["scenario"] = valid_utf8(facts.scenario->name);
  j["file"] = valid_utf8(facts.scenario->file);
  j["run"] = facts.run;
  j["seed"] = facts.seed;
  Json injected = Json::array();
  for (const FaultSpec& s : facts.drawn) injected.push_back(fault_json(s));
  j["faults_injected"] = injected;
  j["result"] = std::string(name(classify(facts)));
  j["outcome"] = first_outcome(facts);
  if (facts.record != nullptr) {
    const RunRecord& r = *facts.record;
    j["distance_m"] = r.drive.true_distance_m;
    j["start"] = Json::array({facts.scenario->rover.x_m, facts.scenario->rover.y_m});
    j["end"] = Json::array({r.drive.final_pose_true.x_m, r.drive.final_pose_true.y_m});
    Json reported = Json::array();
    Json reported_at = Json::array();
    for (const FaultRecord& fr : r.kernel.faults) {
      reported.push_back(std::string(kernel::name(fr.type)));
      reported_at.push_back(Json::array({std::string(kernel::name(fr.type)), fr.t_s}));
    }
    j["faults_reported"] = reported;
    j["faults_reported_at"] = reported_at;
    j["hazard_contacts"] = r.safety.hazard_contacts;
    j["keepout_entries"] = r.safety.keepout_entries;
    Json monitors = Json::object();
    for (const MonitorId m : kMonitors) {
      const bool bad = std::any_of(facts.violations.begin(), facts.violations.end(), [&](const Violation& v) { return v.monitor == m; });
      monitors[std::string(name(m))] = bad ? "violated" : "ok";
    }
    j["monitors"] = monitors;
    Json violations = Json::array();
    for (const Violation& v : facts.violations) {
      Json rows = Json::array();
      for (const TelemetryRow& row : telemetry_slice(r, v.t_s)) rows.push_back(row_json(row));
      violations.push_back(Json{{"monitor", std::string(name(v.monitor))},
                                {"requirements", std::string(requirements(v.monitor))},
                                {"t_s", v.t_s},
                                {"what", v.what},
                                {"telemetry_columns",
                                 "t_s,x_m,y_m,heading_deg,tilt_deg,north_tilt_deg,rocker_deg,bogie_left_deg,"
                                 "bogie_right_deg,steer_lf_deg,steer_lr_deg,steer_rf_deg,steer_rr_deg,motors_powered,"
                                 "kernel_mode"},
                                {"telemetry", rows}});
    }
    j["violations"] = violations;
    j["sim_s"] = r.timing.sim_time_s;
  } else {
    j["error"] = valid_utf8(facts.error);
  }
  j["wall_s"] = facts.wall_s;
  j["replay"] = facts.replay;
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

tl::expected<RunKey, std::string> key_of(const std::string& line) {
  const Json j = Json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return tl::unexpected(std::string("not a JSON object"));
  const auto file = j.find("file");
  const auto run = j.find("run");
  const auto seed = j.find("seed");
  if (file == j.end() || !file->is_string() || run == j.end() || !run->is_number_unsigned() || seed == j.end() ||
      !seed->is_number_unsigned() || !j.contains("result")) {
    return tl::unexpected(std::string("not a run line (file, run, seed, result)"));
  }
  return RunKey{file->get<std::string>(), run->get<std::uint64_t>(), seed->get<std::uint64_t>()};
}

std::array<double, 2> wilson95(std::uint64_t k, std::uint64_t n) noexcept {
  if (n == 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;
  const auto nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double denom = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

// The lines parsed, sorted by (file, run), each run once; an error for a bad line or a run that
// appears with two seeds.
tl::expected<std::vector<ParsedRun>, std::string> unique_runs(const std::vector<std::string>& lines) {
  std::vector<ParsedRun> runs;
  runs.reserve(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto key = key_of(lines[i]);
    if (!key) return tl::unexpected("line " + std::to_string(i + 1) + ": " + key.error());
    runs.push_back({Json::parse(lines[i]), *key, lines[i]});
  }
  std::stable_sort(runs.begin(), runs.end(), [](const ParsedRun& a, const ParsedRun& b) {
    return std::tie(a.key.file, a.key.run) < std::tie(b.key.file, b.key.run);
  });
  std::vector<ParsedRun> unique;
  for (ParsedRun& r : runs) {
    if (!unique.empty() && unique.back().key.file == r.key.file && unique.back().key.run == r.key.run) {
      if (unique.back().key.seed != r.key.seed) {
        return tl::unexpected("run " + std::to_string(r.key.run) + " of " + r.key.file + " appears with seeds " +
                              std::to_string(unique.back().key.seed) + " and " + std::to_string(r.key.seed) +
                              " (two different campaigns)");
      }
      continue;  // the same run twice (a shard merged twice, or rerun after a kill): once
    }
    unique.push_back(std::move(r));
  }
  return unique;
}

Json distance_json(std::vector<double> distances) {
  std::sort(distances.begin(), distances.end());
  double mean = 0.0;
  for (const double d : distances) mean += d;
  if (!distances.empty()) mean /= static_cast<double>(distances.size());
  return Json{{"min", distances.empty() ? 0.0 : distances.front()},
              {"p10", percentile(distances, 0.1)},
              {"median", percentile(distances, 0.5)},
              {"p90", percentile(distances, 0.9)},
              {"max", distances.empty() ? 0.0 : distances.back()},
              {"mean", mean}};
}

// Wall-clock figures differ between any two runs of the same campaign: kept apart (as
// report.json's timing), so that everything else compares equal.
Json timing_json(const std::vector<ParsedRun>& runs) {
  double wall_total = 0.0;
  double sim_total = 0.0;
  std::vector<const ParsedRun*> by_wall;
  by_wall.reserve(runs.size());
  for (const ParsedRun& r : runs) {
    wall_total += jnum(r.j, "wall_s");
    sim_total += jnum(r.j, "sim_s");
    by_wall.push_back(&r);
  }
  std::stable_sort(by_wall.begin(), by_wall.end(),
                   [](const ParsedRun* a, const ParsedRun* b) { return jnum(a->j, "wall_s") > jnum(b->j, "wall_s"); });
  Json slowest = Json::array();
  for (std::size_t i = 0; i < by_wall.size() && i < 5; ++i) {
    slowest.push_back(Json{{"file", by_wall[i]->key.file}, {"run", by_wall[i]->key.run}, {"seed", by_wall[i]->key.seed},
                           {"wall_s", jnum(by_wall[i]->j, "wall_s")}});
  }
  return Json{{"wall_s_total", wall_total}, {"sim_s_total", sim_total}, {"slowest", slowest}};
}

}  // namespace

tl::expected<CampaignOutputs, std::string> summarize(const std::vector<std::string>& lines) {
  auto parsed = unique_runs(lines);
  if (!parsed) return tl::unexpected(parsed.error());
  const std::vector<ParsedRun>& unique = *parsed;
  std::map<std::string, std::uint64_t> results{{"pass", 0}, {"fault", 0}, {"violation", 0}, {"error", 0}};
  std::map<std::string, std::uint64_t> fault_types;
  std::map<std::string, std::uint64_t> injected;
  std::map<std::string, std::uint64_t> violations;
  for (const MonitorId m : kMonitors) violations[std::string(name(m))] = 0;
  std::vector<double> distances;
  Json failed = Json::array();
  CampaignOutputs out;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> per_file;  // runs, passed
  std::map<std::string, std::string> file_name;
  for (const ParsedRun& r : unique) {
    const std::string result = jstr(r.j, "result");
    ++results[result];
    auto& pf = per_file[r.key.file];
    ++pf.first;
    if (result == "pass") ++pf.second;
    file_name[r.key.file] = jstr(r.j, "scenario");
    if (r.j.contains("distance_m")) distances.push_back(jnum(r.j, "distance_m"));
    for (const Json& t : r.j.value("faults_reported", Json::array())) ++fault_types[t.get<std::string>()];
    for (const Json& f : r.j.value("faults_injected", Json::array())) ++injected[f.value("kind", "")];
    for (const Json& v : r.j.value("violations", Json::array())) ++violations[v.value("monitor", "")];
    if (result != "pass") {
      failed.push_back(Json{{"file", r.key.file}, {"run", r.key.run}, {"seed", r.key.seed}, {"result", result},
                            {"outcome", jstr(r.j, "outcome")}, {"replay", jstr(r.j, "replay")}});
      out.failed.push_back(result + " " + r.key.file + " run " + std::to_string(r.key.run) + " seed " +
                           std::to_string(r.key.seed) + ": " + jstr(r.j, "replay"));
    }
    out.lines.push_back(r.text);
  }
  Json s;
  const std::uint64_t n = unique.size();
  const std::uint64_t k = results["pass"];
  s["runs"] = n;
  s["passed"] = k;
  s["success_rate"] = n == 0 ? 0.0 : static_cast<double>(k) / static_cast<double>(n);
  const auto w = wilson95(k, n);
  s["success_wilson95"] = Json::array({w[0], w[1]});
  s["results"] = results;
  s["distance_m"] = distance_json(std::move(distances));
  s["fault_types"] = fault_types;
  s["injected_faults"] = injected;
  s["monitor_violations"] = violations;
  Json scenarios = Json::array();
  for (const auto& [file, counts] : per_file) {
    scenarios.push_back(Json{{"file", file}, {"scenario", file_name[file]}, {"runs", counts.first}, {"passed", counts.second}});
  }
  s["scenarios"] = scenarios;
  s["failed_runs"] = failed;
  s["timing"] = timing_json(unique);
  out.table = table_text(s);
  out.summary_json = s.dump(2) + "\n";
  out.html = campaign_html(unique, s, out.table);
  return out;
}

}  // namespace mer::sim::campaign
