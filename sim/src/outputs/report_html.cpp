// outputs/report_html.cpp — report.html (outputs/report_html.hpp): the page, its tables and its
// four SVG plots (outputs/svg_plot.hpp draws the axes and lines).
#include "mer/sim/outputs/report_html.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mer/platform/math.hpp"
#include "mer/sim/outputs/text.hpp"
#include "step_figure.hpp"
#include "svg_plot.hpp"
#include "vetoes.hpp"

namespace mer::sim {

namespace {

using svg::Axes;
using svg::LegendPlacement;
using svg::Series;
using svg::num;

constexpr const char* kAutonavColour = "#2e9e44";
constexpr const char* kBlindColour = "#c8372d";
constexpr const char* kVetoColour = "#8a8a8a";

// Figure 6/9 style: one bar per drive primitive, its true distance; green = chosen by path
// selection, red = directed or blind; the black tick is the odometry distance; grey x = vetoed.
std::string svg_step_bars(const RunRecord& run) {
  const std::vector<Series> keys = {{{}, kAutonavColour, "autonav", false},
                                    {{}, kBlindColour, "directed/blind", false},
                                    {{}, "#000", "odometry", false},
                                    {{}, kVetoColour, "x = vetoed", false}};
  const LegendPlacement legend = svg::place_legend(keys);
  Axes a = svg::axes_below_legend(legend);
  const double n = static_cast<double>(std::max<std::size_t>(run.steps.size(), 1));
  a.x = {0.5, n + 0.5};
  double hi = 0.0;
  for (const StepRecord& st : run.steps) {
    if (std::isfinite(st.true_distance_m)) hi = std::max(hi, st.true_distance_m);
    if (std::isfinite(st.odometry_distance_m)) hi = std::max(hi, st.odometry_distance_m);
  }
  a.y = svg::nice_range({0.0, hi > 0.0 ? hi : 1.0});
  std::string s = svg::svg_open(svg::kPlotW, a.svg_height(), "Distance per step");
  s += svg::svg_axes(a, "Distance per step", "step (drive primitive, in order)", "distance (m)", true,
                1.0);
  const double slot = a.width / n;
  const double bar_w = std::max(1.0, slot * 0.8);
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const StepRecord& st = run.steps[i];
    const double xc = a.px(static_cast<double>(i + 1));
    if (!st.admitted) {
      s += "<text x=\"" + num(xc) + "\" y=\"" + num(a.py(0.0) - 2) +
           R"(" font-size="11" text-anchor="middle" fill=")" + kVetoColour + "\">x<title>step " +
           std::to_string(st.index) + " vetoed: " + html_escape(st.veto ? name(*st.veto) : "") +
           "</title></text>\n";
      continue;
    }
    const double d = std::isfinite(st.true_distance_m) ? std::max(st.true_distance_m, 0.0) : 0.0;
    const double top = a.py(d);
    s += "<rect x=\"" + num(xc - bar_w / 2) + "\" y=\"" + num(top) + "\" width=\"" + num(bar_w) +
         "\" height=\"" + num(a.py(0.0) - top) + "\" fill=\"" +
         (st.autonav ? kAutonavColour : kBlindColour) + "\"><title>step " +
         std::to_string(st.index) + ": " + num(st.true_distance_m, 3) + " m true, " +
         num(st.odometry_distance_m, 3) + " m odometry</title></rect>";
    if (std::isfinite(st.odometry_distance_m)) {
      const std::string y = num(a.py(std::max(st.odometry_distance_m, 0.0)));
      s += "<line x1=\"" + num(xc - bar_w / 2) + "\" x2=\"" + num(xc + bar_w / 2) + "\" y1=\"";
      s.append(y).append("\" y2=\"").append(y).append(R"(" stroke="#000" stroke-width="1.5"/>)");
    }
    s += "\n";
  }
  s += svg::svg_legend(legend, keys);
  s += "</svg>\n";
  return s;
}

constexpr std::array<const char*, kernel::kMotorCount> kMotorColours = {
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string td(std::string_view text) { return "<td>" + html_escape(text) + "</td>"; }
std::string tdn(std::string_view text) { return "<td class=\"n\">" + html_escape(text) + "</td>"; }



// The page head, its style and the title.
void page_head(const RunRecord& run, std::string& h) {
  const std::string title = "rover drive: " + run.scenario + " (seed " + std::to_string(run.seed) +
                            ", " + std::string(name(run.profile)) + ", " + run.version + ")";
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
       html_escape(title) + "</title>\n";
  h += "<style>\nbody{font-family:sans-serif;margin:1.5em;color:#222;max-width:1100px}\n"
       "table{border-collapse:collapse;margin:0.5em 0 1.2em}\n"
       "td,th{border:1px solid #ccc;padding:2px 8px;font-size:13px}\n"
       "th{background:#f0f0f0;text-align:left}\ntd.n{text-align:right;font-variant-numeric:tabular-"
       "nums}\n"
       "tr.veto td{color:#999}\nimg.map{max-width:100%;border:1px solid #888}\n"
       "svg{display:block;margin:0.5em 0 1em;max-width:100%;height:auto}\n"
       ".bad{color:#b00;font-weight:bold}\n"
       "figure.step{display:inline-block;vertical-align:top;margin:0.3em 0.6em 0.8em 0}\n"
       "figure.step svg{margin:0.2em 0}\nimg.pair{width:160px;height:auto;border:1px solid #888}\n</style>\n</head>\n<body>\n";
  h += "<h1>" + html_escape(title) + "</h1>\n";
  if (!run.scenario_file.empty()) {
    h += "<p>Scenario file: <code>" + html_escape(run.scenario_file) + "</code></p>\n";
  }

}

// The summary: one row per command, then the drive's figures.
void summary_section(const RunRecord& run, std::string& h) {
  h += "<h2>Summary</h2>\n<table>\n<tr><th>command</th><th>outcome</th><th>fault</th>"
       "<th>veto</th><th>start (s)</th><th>end (s)</th></tr>\n";
  for (const CommandRecord& c : run.commands) {
    const bool bad = c.outcome != CommandOutcome::success;
    const std::string_view outcome = name(c.outcome);
    h += "<tr>" +
         td(std::to_string(c.index) + " " + std::string(name(c.cmd)) + (c.realtime ? " (realtime)" : "")) +
         (bad ? "<td class=\"bad\">" + html_escape(outcome) + "</td>" : td(outcome)) +
         td(c.fault ? kernel::name(*c.fault) : "") + td(veto_name(c).value_or("")) +
         tdn(num(c.start_s, 2)) +
         tdn(num(c.end_s, 2)) + "</tr>\n";
  }
  h += "</table>\n<table>\n";
  const auto row = [&](std::string_view name, const std::string& value) {
    h += "<tr><th>" + html_escape(name) + "</th>" + tdn(value) + "</tr>\n";
  };
  const DriveRecord& d = run.drive;
  row("true distance (m)", fixed(d.true_distance_m, 3, "n/a"));
  row("odometry distance (m)", fixed(d.odometry_distance_m, 3, "n/a"));
  row("steps (autonav)", std::to_string(d.steps) + " (" + std::to_string(d.autonav_steps) + ")");
  row("final position error (m)", fixed(d.position_error_m, 3, "n/a"));
  row("final pose, true (x, y, heading)",
      fixed(d.final_pose_true.x_m, 2, "n/a") + ", " + fixed(d.final_pose_true.y_m, 2, "n/a") +
          ", " + fixed(math::rad_to_deg(d.final_pose_true.heading_rad), 1, "n/a") + "°");
  row("final pose, estimated", fixed(d.final_pose_estimated.x_m, 2, "n/a") + ", " +
                                   fixed(d.final_pose_estimated.y_m, 2, "n/a") + ", " +
                                   fixed(math::rad_to_deg(d.final_pose_estimated.heading_rad), 1, "n/a") + "°");
  row("hazard contacts", std::to_string(run.safety.hazard_contacts));
  row("keep-out entries", std::to_string(run.safety.keepout_entries));
  row("min clearance (m)", fixed(run.safety.min_clearance_m, 3, "n/a"));
  row("max tilt (°)", fixed(run.safety.max_tilt_deg, 1, "n/a"));
  row("faults", std::to_string(run.kernel.faults.size()));
  row("kernel: admitted / vetoed", std::to_string(run.kernel.admitted) + " / " + std::to_string(total_vetoes(run.kernel)));
  row("visodom: updates / failures / max slip", std::to_string(run.visodom.updates) + " / " +
                                                    std::to_string(run.visodom.failures) + " / " +
                                                    fixed(run.visodom.max_slip, 3, "n/a"));
  row("terrain: area (m²) / rocks",
      fixed(run.terrain.area_m2, 0, "n/a") + " / " + std::to_string(run.terrain.rocks_total));
  row("sim time / wall time (s)",
      fixed(run.timing.sim_time_s, 1, "n/a") + " / " + fixed(run.timing.wall_time_s, 2, "n/a"));
  row("real-time factor", fixed(run.timing.real_time_factor, 1, "n/a"));
  h += "</table>\n";

}

void map_section(std::span<const std::uint8_t> map_png_bytes, std::string& h) {
  h += "<h2>Map</h2>\n";
  if (!map_png_bytes.empty()) {
    h += "<img class=\"map\" alt=\"terrain, goodness map, rocks and path\" "
         "src=\"data:image/png;base64," +
         base64_encode(map_png_bytes) + "\">\n";
  } else {
    h += "<p>(no map)</p>\n";
  }

}

// Tilt vs time, distance per step, the path in the plane, motor currents vs time.
void plots_section(const RunRecord& run, std::string& h) {
  h += "<h2>Plots</h2>\n";
  Series tilt{{}, "#c8372d", "tilt", false};
  Series true_xy{{}, "#0040ff", "true", false};
  Series est_xy{{}, "#d000d0", "estimated", true};
  std::vector<Series> currents;
  currents.reserve(kernel::kMotorCount);
  for (std::size_t m = 0; m < kernel::kMotorCount; ++m) {
    currents.push_back({{}, kMotorColours[m], std::string(kMotorNames[m]), m >= kernel::kDriveMotorCount});
  }
  for (const TelemetryRow& t : run.telemetry) {
    tilt.points.push_back({t.t_s, t.tilt_deg});
    true_xy.points.push_back({t.true_pose.x_m, t.true_pose.y_m});
    est_xy.points.push_back({t.est_pose.x_m, t.est_pose.y_m});
    for (std::size_t m = 0; m < kernel::kMotorCount; ++m) {
      currents[m].points.push_back({t.t_s, t.current_a[m]});
    }
  }
  h += svg::line_plot("Tilt", "time (s)", "tilt (°)", {tilt}, false);
  h += svg_step_bars(run);
  h += svg::line_plot("Path in the plane", "x (m)", "y (m)", {true_xy, est_xy}, true);
  h += svg::line_plot("Motor currents", "time (s)", "current (A)", currents, false);

}

void steps_section(const RunRecord& run, std::string& h) {
  h += "<h2>Steps</h2>\n<table>\n<tr><th>#</th><th>t (s)</th><th>cmd</th><th>kind</th>"
       "<th>curvature (1/m)</th><th>length (m)</th><th>turn (°)</th><th>kernel</th>"
       "<th>true (m)</th><th>odometry (m)</th><th>max tilt (°)</th></tr>\n";
  for (const StepRecord& st : run.steps) {
    const bool turn = st.kind == kernel::PrimitiveKind::turn_in_place;
    const bool arc = st.kind == kernel::PrimitiveKind::arc;
    h += std::string(st.admitted ? "<tr>" : "<tr class=\"veto\">") + tdn(std::to_string(st.index)) +
         tdn(num(st.t_s, 2)) + tdn(std::to_string(st.command_index)) +
         td(std::string(name(st.kind)) + (st.autonav ? " (autonav)" : "")) +
         tdn(arc ? num(st.curvature_per_m, 3) : "") + tdn(arc ? num(st.length_m, 3) : "") +
         tdn(turn ? num(st.turn_deg, 1) : "") +
         td(st.admitted ? "admitted" : "vetoed: " + std::string(st.veto ? name(*st.veto) : "")) +
         tdn(st.admitted ? num(st.true_distance_m, 3) : "") +
         tdn(st.admitted ? num(st.odometry_distance_m, 3) : "") +
         tdn(st.admitted ? num(st.max_tilt_deg, 1) : "") + "</tr>\n";
  }
  h += "</table>\n";

}

// `rover drive --save-images`: each pair with links to its files under images/, by step.
void images_section(const RunRecord& run, std::string& h) {
  if (run.images.empty()) return;
  const auto link = [](const std::string& file, std::string_view text) {
    return "<a href=\"images/" + html_escape(file) + "\">" + html_escape(text) + "</a>";
  };
  h += "<h2>Images</h2>\n<table>\n<tr><th>step</th><th>t (s)</th><th>camera</th><th>left</th>"
       "<th>right</th></tr>\n";
  for (const ImageRecord& im : run.images) {
    h += "<tr>" + tdn(im.step > 0 ? std::to_string(im.step) : "") + tdn(num(im.t_s, 2)) + td(im.camera) +
         "<td>" + link(im.left_png, "image") + " " + link(im.left_model, "model") + "</td><td>" +
         link(im.right_png, "image") + " " + link(im.right_model, "model") + "</td></tr>\n";
  }
  h += "</table>\n";
}

// What became of a plan: the step it proposed and the kernel's answer, or NO_PATH.
std::string figure_caption(const RunRecord& run, const StepFigure& f) {
  const auto step = std::find_if(run.steps.begin(), run.steps.end(), [&](const StepRecord& st) { return st.index == f.step; });
  if (f.step == 0 || step == run.steps.end()) {
    return f.drawing.directed ? "guarded step, not proposed" : "NO_PATH: no candidate was good enough";
  }
  return "step " + std::to_string(step->index) + (f.drawing.directed ? " (guarded)" : "") + ": " +
         (step->admitted ? std::string("admitted") : "vetoed: " + std::string(step->veto ? name(*step->veto) : ""));
}

// The plan's stereo pair when `--save-images` kept it (the images of its step).
void figure_pairs(const RunRecord& run, const StepFigure& f, std::string& h) {
  if (f.step == 0) return;
  for (const ImageRecord& im : run.images) {
    if (im.step != f.step) continue;
    h += "<div class=\"pair\">" + html_escape(im.camera) + R"( pair: <img class="pair" alt="left" src="images/)" +
         html_escape(im.left_png) + R"("> <img class="pair" alt="right" src="images/)" + html_escape(im.right_png) +
         "\"></div>\n";
  }
}

// The paper's Figure 3, per terrain-assessment plan (step_figure.hpp): the map, the candidates and
// their votes, and the step's stereo pair when `--save-images` kept it.
void figures_section(const RunRecord& run, std::span<const std::vector<std::uint8_t>> figure_maps, std::string& h) {
  if (run.figures.empty()) return;
  const std::vector<std::size_t> kept = svg::figures_to_draw(run.figures.size(), svg::kMaxStepFigures);
  h += "<h2>Terrain assessment and path selection, per step</h2>\n<p>As the paper's Figure 3, from NAV's "
       "telemetry: the goodness map each plan was made on (green safe, yellow rough, red obstacle, grey "
       "unknown; 20 cm cells), the rover's footprint, heading and 2.6 m disc at the planned-from pose, every "
       "candidate arc and point turn coloured by its merged vote (obstacle &times; waypoint), the chosen one "
       "in magenta, the ones the kernel vetoed black dashed with a cross, the ones the map blocked dotted "
       "grey; under each map the three votes per candidate (arcs right to left, then point turns, then "
       "back-ups). ";
  if (kept.size() < run.figures.size()) {
    h += std::to_string(kept.size()) + " of the " + std::to_string(run.figures.size()) +
         " plans are drawn (evenly spaced, with the first and the last).";
  } else {
    h += "All " + std::to_string(run.figures.size()) + " plans are drawn.";
  }
  h += "</p>\n";
  for (const std::size_t i : kept) {
    const StepFigure& f = run.figures[i];
    h += R"(<figure class="step" id="plan-)" + std::to_string(i + 1) + "\">\n<figcaption>Plan " +
         std::to_string(i + 1) + ", " + html_escape(figure_caption(run, f)) + "</figcaption>\n";
    h += svg::step_figure(f, i < figure_maps.size() ? std::span<const std::uint8_t>(figure_maps[i])
                                                     : std::span<const std::uint8_t>());
    figure_pairs(run, f, h);
    h += "</figure>\n";
  }
}

void faults_section(const RunRecord& run, std::string& h) {
  h += "<h2>Faults and vetoes</h2>\n";
  if (run.kernel.faults.empty()) {
    h += "<p>No faults.</p>\n";
  } else {
    h += "<table>\n<tr><th>t (s)</th><th>fault</th><th>class</th></tr>\n";
    for (const FaultRecord& f : run.kernel.faults) {
      h += "<tr>" + tdn(num(f.t_s, 2)) + td(kernel::name(f.type)) + td(kernel::name(f.cls)) + "</tr>\n";
    }
    h += "</table>\n";
  }
  if (run.kernel.vetoed.empty()) {
    h += "<p>No vetoes.</p>\n";
  } else {
    h += "<table>\n<tr><th>veto reason</th><th>count</th></tr>\n";
    for (const auto& [reason, count] : vetoes_by_name(run.kernel)) {
      h += "<tr>" + td(reason) + tdn(std::to_string(count)) + "</tr>\n";
    }
    h += "</table>\n<table>\n<tr><th>t (s)</th><th>step</th><th>reason</th></tr>\n";
    for (const StepRecord& st : run.steps) {
      if (!st.admitted) {
        h += "<tr>" + tdn(num(st.t_s, 2)) + tdn(std::to_string(st.index)) + td(st.veto ? name(*st.veto) : "") + "</tr>\n";
      }
    }
    h += "</table>\n";
  }
  if (!run.safety.events.empty()) {
    h += "<table>\n<tr><th>t (s)</th><th>hazard contact</th><th>with</th><th>x (m)</th>"
         "<th>y (m)</th></tr>\n";
    for (const HazardEvent& e : run.safety.events) {
      h += "<tr>" + tdn(num(e.t_s, 2)) + td(name(e.part)) + td(name(e.what)) + tdn(num(e.x_m, 2)) +
           tdn(num(e.y_m, 2)) + "</tr>\n";
    }
    h += "</table>\n";
  }

}

void messages_section(const RunRecord& run, std::string& h) {
  h += "<h2>Messages</h2>\n";
  if (run.messages.empty()) {
    h += "<p>None.</p>\n";
  } else {
    h += "<ol>\n";
    for (const std::string& m : run.messages) h += "<li>" + html_escape(m) + "</li>\n";
    h += "</ol>\n";
  }
}

}  // namespace

std::string report_html(const RunRecord& run, std::span<const std::uint8_t> map_png_bytes,
                        std::span<const std::vector<std::uint8_t>> figure_maps) {
  std::string h;
  page_head(run, h);
  summary_section(run, h);
  map_section(map_png_bytes, h);
  plots_section(run, h);
  steps_section(run, h);
  figures_section(run, figure_maps, h);
  images_section(run, h);
  faults_section(run, h);
  messages_section(run, h);
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace mer::sim
