// report_html_test.cpp — report.html (outputs/report_html.hpp): self-contained, escaped, the
// four plots, the tables; the page without a map byte for byte (golden); the SVG plot pieces
// (outputs/svg_plot.hpp) alone.
#include "mer/sim/outputs/report_html.hpp"

#include "fixture.hpp"
#include "mer/sim/outputs/map_png.hpp"
#include "mer/sim/outputs/text.hpp"
#include "outputs/step_figure.hpp"
#include "outputs/svg_plot.hpp"

namespace mer::sim::test {
namespace {

TEST_F(OutputsTest, ReportHtmlIsSelfContainedAndEscaped) {
  const auto png = map_png(run, terrain);
  ASSERT_TRUE(png.has_value());
  const std::string html = report_html(run, *png);
  EXPECT_EQ(html, report_html(run, *png));
  EXPECT_NE(html.find("data:image/png;base64," + base64_encode(*png) + "\""), std::string::npos);
  std::size_t svgs = 0;
  for (std::size_t pos = html.find("<svg"); pos != std::string::npos;
       pos = html.find("<svg", pos + 1)) {
    ++svgs;
  }
  EXPECT_EQ(svgs, 4U);
  EXPECT_NE(html.find("Tilt"), std::string::npos);
  EXPECT_NE(html.find("Distance per step"), std::string::npos);
  EXPECT_NE(html.find("Path in the plane"), std::string::npos);
  EXPECT_NE(html.find("Motor currents"), std::string::npos);
  // No scripts, no external references; user text escaped.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_NE(html.find("vl1 &lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;q&quot;"),
            std::string::npos);
  EXPECT_NE(html.find("&lt;/li&gt;&lt;script&gt;x&lt;/script&gt;"), std::string::npos);
  // Summary and tables carry the numbers and the faults/vetoes with times.
  EXPECT_NE(html.find("motion_error"), std::string::npos);
  EXPECT_NE(html.find("NO_PATH"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"n\">9.25</td><td>TILT</td>"), std::string::npos);
  EXPECT_NE(html.find("vetoed: envelope"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"n\">10.00</td><td class=\"n\">5</td><td>envelope</td>"),
            std::string::npos);  // the vetoed step, at t = 10 s
  EXPECT_NE(html.find("11.880"), std::string::npos);
  // Bars: 5 admitted steps, 3 of them autonav (green), 2 directed (red).
  std::size_t green = 0;
  for (std::size_t pos = html.find("fill=\"#2e9e44\"><title>step"); pos != std::string::npos;
       pos = html.find("fill=\"#2e9e44\"><title>step", pos + 1)) {
    ++green;
  }
  EXPECT_EQ(green, 3U);
  // Without a map the page says so and carries no data URI.
  const std::string no_map = report_html(run, {});
  EXPECT_EQ(no_map.find("data:image/png"), std::string::npos);
}

// Without the map (whose PNG bytes depend on the OpenCV and zlib versions) the page is a pure
// function of the record: byte for byte its golden file.
TEST_F(OutputsTest, ReportHtmlWithoutTheMapMatchesItsGoldenFile) {
  expect_golden("report_nomap.html", report_html(run, {}));
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

// Figure 3 per plan: every candidate drawn, the chosen one magenta, a vetoed one dashed with a
// cross, a blocked one dotted; the map embedded when given; beyond kMaxStepFigures plans, that
// many (evenly spaced, the first and the last among them).
TEST_F(OutputsTest, ReportHtmlDrawsThePlansAsFigure3AndCapsTheirNumber) {
  StepFigure f;
  f.t_s = 3.0;
  f.step = 0;
  f.map = *run.map;
  f.drawing.pose = kernel::Pose2{2.0, 0.0, 0.3};
  f.drawing.candidates = {
      platform::CandidateVote{kernel::Primitive::arc(-0.5, 1.0), 0.9, 0.2, 0.18, false},
      platform::CandidateVote{kernel::Primitive::arc(0.0, 1.0), 0.9, 0.9, 0.0, true},   // vetoed
      platform::CandidateVote{kernel::Primitive::arc(0.5, 1.0), 0.0, 0.5, 0.0, false},  // blocked
      platform::CandidateVote{kernel::Primitive::turn(1.0), 0.8, 0.6, 0.48, false}};
  f.drawing.chosen = 3;
  RunRecord one = run;
  one.figures = {f};
  const auto png = goodness_png(f.map);
  ASSERT_TRUE(png.has_value());
  const std::vector<std::vector<std::uint8_t>> maps = {*png};
  const std::string html = report_html(one, {}, maps);
  EXPECT_EQ(count_of(html, "<figure class=\"step\""), 1U);
  EXPECT_EQ(count_of(html, "<polyline"), 4U);
  EXPECT_EQ(count_of(html, "<polyline points=\""), 4U);
  EXPECT_NE(html.find("stroke=\"#e000e0\" stroke-width=\"4\"><title>#3 point turn 57°"), std::string::npos);
  EXPECT_NE(html.find("stroke-dasharray=\"5 3\"><title>#1 arc κ 0.000 /m, 1.00 m: obstacle 0.900, waypoint 0.900, "
                      "merged 0.000, vetoed by the kernel"),
            std::string::npos);
  EXPECT_NE(html.find("l8,8m0,-8l-8,8"), std::string::npos);  // the vetoed path's cross
  EXPECT_NE(html.find("stroke-dasharray=\"1 3\"><title>#2"), std::string::npos);
  EXPECT_NE(html.find("NO_PATH"), std::string::npos);  // linked to no step
  EXPECT_NE(html.find("data:image/png;base64," + base64_encode(*png)), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  // The cap.
  RunRecord many = run;
  many.figures.assign(150, f);
  const std::string capped = report_html(many, {});
  EXPECT_EQ(count_of(capped, "<figure class=\"step\""), svg::kMaxStepFigures);
  EXPECT_NE(capped.find("id=\"plan-1\""), std::string::npos);
  EXPECT_NE(capped.find("id=\"plan-150\""), std::string::npos);
  const auto kept = svg::figures_to_draw(150, 60);
  ASSERT_EQ(kept.size(), 60U);
  EXPECT_EQ(kept.front(), 0U);
  EXPECT_EQ(kept.back(), 149U);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_EQ(std::adjacent_find(kept.begin(), kept.end()), kept.end());  // no repeats
  EXPECT_EQ(svg::figures_to_draw(5, 60).size(), 5U);
}

TEST(OutputsSvgPlot, TicksAreOneTwoFiveSteps) {
  EXPECT_DOUBLE_EQ(svg::tick_step(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(svg::tick_step(7.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(svg::tick_step(0.3, 5), 0.1);
  EXPECT_DOUBLE_EQ(svg::tick_step(220.0, 5), 50.0);
  EXPECT_EQ(svg::decimals_for(0.05), 2);
  EXPECT_EQ(svg::decimals_for(5.0), 0);
  const svg::Range r = svg::nice_range({0.13, 9.2});
  EXPECT_DOUBLE_EQ(r.lo, 0.0);
  EXPECT_DOUBLE_EQ(r.hi, 10.0);
  EXPECT_DOUBLE_EQ(r.step, 2.0);
}

TEST(OutputsSvgPlot, DataRangeIgnoresNonFinitePointsAndPadsAFlatOne) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<svg::Series> series = {{{{0.0, 1.0}, {nan, 5.0}, {2.0, 1.0}}, "#000", "a", false}};
  const svg::Range x = svg::data_range(series, 0);
  EXPECT_DOUBLE_EQ(x.lo, 0.0);
  EXPECT_DOUBLE_EQ(x.hi, 2.0);
  const svg::Range y = svg::data_range(series, 1);  // flat: padded by max(1, 10 %)
  EXPECT_DOUBLE_EQ(y.lo, 0.0);
  EXPECT_DOUBLE_EQ(y.hi, 2.0);
}

TEST(OutputsSvgPlot, DecimateKeepsEachColumnsExtremesInOrder) {
  std::vector<std::array<double, 2>> pts;
  for (int i = 0; i < 1000; ++i) pts.push_back({i / 1000.0, (i % 10 == 3) ? 5.0 : (i % 10 == 7 ? -5.0 : 0.0)});
  const auto out = svg::decimate(pts, {0.0, 1.0}, 10);  // 100 points per column
  EXPECT_EQ(out.size(), 20U);
  for (std::size_t c = 0; c < 10; ++c) {  // min then max, in their original order
    EXPECT_DOUBLE_EQ(out[2 * c][1], 5.0);
    EXPECT_DOUBLE_EQ(out[2 * c + 1][1], -5.0);
  }
}

TEST(OutputsSvgPlot, PathBreaksAtNaNAndLegendWraps) {
  svg::Axes a;
  a.x = {0.0, 1.0};
  a.y = {0.0, 1.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string d = svg::svg_path(a, {{0.0, 0.0}, {0.5, 0.5}, {nan, 0.0}, {1.0, 1.0}}, "#f00", false);
  EXPECT_EQ(std::count(d.begin(), d.end(), 'M'), 2);  // two pen-down runs
  std::vector<svg::Series> many;
  for (int i = 0; i < 10; ++i) many.push_back({{}, "#000", "current_wheel_lf", false});
  EXPECT_GE(svg::place_legend(many).rows, 2);
  const std::string plot = svg::line_plot("T", "x", "y", many, false);
  EXPECT_EQ(plot.rfind("<svg", 0), 0U);
  EXPECT_NE(plot.find("</svg>"), std::string::npos);
}

}  // namespace
}  // namespace mer::sim::test
