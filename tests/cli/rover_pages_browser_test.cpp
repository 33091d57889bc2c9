// report.html and campaign.html in a real browser (label campaign): each page, as `rover drive`
// and `rover campaign` write it, is opened in headless Chromium (Debian `chromium`). A checker
// script put in front of the page's own content records every error event (scripts, resources
// that fail to load) and console.error call, then measures every <img> (decoded, non-zero size)
// and every <svg> (laid out with a non-zero box, drawing marks: shapes other than its background) and writes the result into the DOM
// that --dump-dom prints; on report.html it also measures each per-step figure (Figure 3: its box,
// candidate paths, the chosen one, its stereo pair, its embedded goodness map decoded). A
// screenshot is taken and decoded: it must not be blank (one colour).
// Skipped with one line where Chromium is not installed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "cli_support.hpp"

namespace mer::test::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kChecker = R"(<script>
window.__merErrors = [];
window.addEventListener('error', function (e) {
  var t = e.target;
  window.__merErrors.push('error: ' + (e.message || (t && (t.src || t.href)) || 'a resource failed'));
}, true);
window.addEventListener('unhandledrejection', function (e) { window.__merErrors.push('rejection: ' + e.reason); });
(function () {
  var original = console.error;
  console.error = function () {
    window.__merErrors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
    return original.apply(console, arguments);
  };
})();
window.addEventListener('load', function () {
  var r = {errors: window.__merErrors, images: [], svgs: []};
  for (var i = 0; i < document.images.length; ++i) {
    var img = document.images[i];
    r.images.push({alt: img.alt, complete: img.complete, w: img.naturalWidth, h: img.naturalHeight});
  }
  var svgs = document.querySelectorAll('svg');
  for (var k = 0; k < svgs.length; ++k) {
    var b = svgs[k].getBoundingClientRect();
    var title = svgs[k].querySelector('title');
    r.svgs.push({title: title ? title.textContent : '', w: b.width, h: b.height,
                 marks: svgs[k].querySelectorAll('path, polyline, polygon, line, circle, rect:not([width="100%"])').length});
  }
  // report.html's per-step figures (Figure 3): each one's box, its candidate paths, the chosen
  // one, and its embedded goodness map decoded as an image of its own.
  r.figures = [];
  var decodes = [];
  var figs = document.querySelectorAll('figure.step');
  for (var f = 0; f < figs.length; ++f) {
    var svg = figs[f].querySelector('svg');
    var box = svg ? svg.getBoundingClientRect() : {width: 0, height: 0};
    var map = figs[f].querySelector('image.goodness');
    var entry = {w: box.width, h: box.height,
                 paths: figs[f].querySelectorAll('polyline').length,
                 chosen: figs[f].querySelectorAll('polyline[stroke="#e000e0"]').length,
                 pairs: figs[f].querySelectorAll('img.pair').length, map_w: 0, map_h: 0,
                 map_box: map ? map.getBoundingClientRect().width : 0};
    r.figures.push(entry);
    if (map) {
      decodes.push((function (e, href) {
        var im = new Image();
        im.src = href;
        return im.decode().then(function () { e.map_w = im.naturalWidth; e.map_h = im.naturalHeight; },
                                function () { window.__merErrors.push('a figure map does not decode'); });
      })(entry, map.getAttribute('href')));
    }
  }
  Promise.all(decodes).then(function () {
    var pre = document.createElement('pre');
    pre.id = 'mer-check';
    pre.textContent = JSON.stringify(r);
    document.body.appendChild(pre);
  });
});
</script>
)";

std::optional<std::string> chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (::access(p, X_OK) == 0) return std::string(p);
  }
  return std::nullopt;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path work_dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("mer_browser_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// The flags that work on this kind of machine (as root, no display, no network) and a fresh profile.
std::string browser_command(const std::string& exe, const std::string& what, const fs::path& page) {
  static int profile = 0;
  const fs::path user_data = work_dir() / ("profile" + std::to_string(++profile));
  return "timeout 90 '" + exe + "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run " +
         "--disable-background-networking --disable-component-update --disable-sync --user-data-dir='" +
         user_data.string() + "' " + what + " 'file://" + page.string() + "'";
}

std::string unescape_html(std::string s) {
  const std::pair<const char*, const char*> entities[] = {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}};
  for (const auto& [from, to] : entities) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + 1)) s.replace(at, std::strlen(from), to);
  }
  return s;
}

// Opens the page (a copy with the checker in front, beside it so that relative links resolve) and
// returns what the checker measured.
json check_in_browser(const std::string& exe, const fs::path& page) {
  std::string html = slurp(page);
  const std::size_t head = html.find("<head>");
  EXPECT_NE(head, std::string::npos) << page;
  html.insert(head == std::string::npos ? 0 : head + 6, kChecker);
  const fs::path copy = page.parent_path() / ("checked-" + page.filename().string());
  std::ofstream(copy, std::ios::binary) << html;
  FILE* p = popen((browser_command(exe, "--virtual-time-budget=10000 --dump-dom", copy) + " 2>/dev/null").c_str(), "r");
  std::string dom;
  std::array<char, 4096> buffer{};
  for (std::size_t n = 0; p != nullptr && (n = std::fread(buffer.data(), 1, buffer.size(), p)) > 0;) dom.append(buffer.data(), n);
  if (p != nullptr) pclose(p);
  const std::string open_tag = "<pre id=\"mer-check\">";
  const std::size_t at = dom.find(open_tag);
  if (at == std::string::npos) {
    ADD_FAILURE() << "the checker did not run in " << page << " (page not loaded?)";
    return json::object();
  }
  const std::size_t end = dom.find("</pre>", at);
  return json::parse(unescape_html(dom.substr(at + open_tag.size(), end - at - open_tag.size())));
}

// A screenshot decoded: not one colour, and a fair share of non-white pixels.
void expect_screenshot_not_blank(const std::string& exe, const fs::path& page) {
  const fs::path shot = work_dir() / (page.stem().string() + ".png");
  const std::string cmd = browser_command(exe, "--window-size=1200,2000 --screenshot='" + shot.string() + "'", page);
  ASSERT_EQ(std::system((cmd + " >/dev/null 2>&1").c_str()), 0) << cmd;
  const cv::Mat image = cv::imread(shot.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty()) << shot;
  EXPECT_EQ(image.cols, 1200);
  double lo = 0.0;
  double hi = 0.0;
  cv::minMaxLoc(image, &lo, &hi);
  EXPECT_GT(hi - lo, 100.0) << "a blank screenshot";
  const double non_white = static_cast<double>(cv::countNonZero(image < 240)) / static_cast<double>(image.total());
  EXPECT_GT(non_white, 0.02) << "almost nothing drawn";
}

void expect_page_complete(const json& r, std::size_t min_images, std::size_t min_svgs) {
  EXPECT_TRUE(r["errors"].empty()) << r["errors"].dump();
  EXPECT_GE(r["images"].size(), min_images);
  for (const json& img : r["images"]) {
    EXPECT_TRUE(img["complete"].get<bool>()) << img.dump();
    EXPECT_GT(img["w"].get<int>(), 0) << img.dump();
    EXPECT_GT(img["h"].get<int>(), 0) << img.dump();
  }
  EXPECT_GE(r["svgs"].size(), min_svgs);
  for (const json& svg : r["svgs"]) {
    EXPECT_GT(svg["w"].get<double>(), 0.0) << svg.dump();
    EXPECT_GT(svg["h"].get<double>(), 0.0) << svg.dump();
    EXPECT_GE(svg["marks"].get<int>(), 1) << svg.dump();
  }
}

TEST(PagesInABrowser, ReportHtmlLoadsCompleteAndDrawn) {
  const auto exe = chromium();
  if (!exe) GTEST_SKIP() << "chromium is not installed (Debian: chromium; scripts/packages.txt lists it)";
  const fs::path out = work_dir() / "drive";
  const auto [code, text] = capture("drive '" + std::string(MER_SCENARIO_DIR) + "/flat-arcs.yaml' --quiet --out '" +
                                        out.string() + "'",
                                    "2>&1");
  ASSERT_EQ(code, 0) << text;
  const json r = check_in_browser(*exe, fs::canonical(out / "report.html"));
  expect_page_complete(r, 1, 4);  // map.png; tilt, distance per step, path, currents
  expect_screenshot_not_blank(*exe, fs::canonical(out / "report.html"));
}

// An autonav drive's page carries the paper's Figure 3 for every step: the rock-ahead scene
// (Opportunity, 9 steps) with --save-images, so each figure has its goodness map, every candidate
// path (25 arcs, 16 point turns, 2 back-ups), the chosen one and the step's stereo pair, all
// laid out, decoded and non-empty.
TEST(PagesInABrowser, ReportHtmlDrawsEveryAutonavStepAsFigure3) {
  const auto exe = chromium();
  if (!exe) GTEST_SKIP() << "chromium is not installed (Debian: chromium; scripts/packages.txt lists it)";
  const fs::path out = work_dir() / "autonav";
  const auto [code, text] = capture("drive '" + std::string(MER_SCENARIO_DIR) +
                                        "/autonav-rock-ahead.yaml' --save-images --quiet --out '" + out.string() + "'",
                                    "2>&1");
  ASSERT_EQ(code, 0) << text;
  const json report = json::parse(slurp(out / "report.json"));
  const auto steps = report["drive"]["autonav_steps"].get<std::size_t>();
  ASSERT_GE(steps, 3U);
  // Opened as a person opens it, DIR/report.html (a link into the committed set): the pairs'
  // images/ links resolve beside it.
  const json r = check_in_browser(*exe, fs::absolute(out / "report.html"));
  expect_page_complete(r, 1 + 2 * steps, 4 + steps);  // map.png and the pairs; the plots and the figures
  ASSERT_EQ(r["figures"].size(), steps) << r["figures"].dump();  // one plan per step, no NO_PATH
  for (const json& f : r["figures"]) {
    EXPECT_GT(f["w"].get<double>(), 100.0) << f.dump();
    EXPECT_GT(f["h"].get<double>(), 100.0) << f.dump();
    EXPECT_EQ(f["paths"].get<int>(), 25 + 16 + 2) << f.dump();
    EXPECT_EQ(f["chosen"].get<int>(), 1) << f.dump();
    EXPECT_EQ(f["pairs"].get<int>(), 2) << f.dump();
    EXPECT_GT(f["map_box"].get<double>(), 100.0) << f.dump();
    EXPECT_EQ(f["map_w"].get<int>(), 60) << f.dump();  // Opportunity's 12 m grid at 20 cm
    EXPECT_EQ(f["map_h"].get<int>(), 60) << f.dump();
  }
}

TEST(PagesInABrowser, CampaignHtmlLoadsCompleteAndDrawn) {
  const auto exe = chromium();
  if (!exe) GTEST_SKIP() << "chromium is not installed (Debian: chromium; scripts/packages.txt lists it)";
  const fs::path out = work_dir() / "campaign";
  const auto [code, text] = capture("campaign '" + std::string(MER_SCENARIO_DIR) + "/campaign-faults.yaml' --runs 4 --jobs 2 --quiet --out '" +
                                        out.string() + "'",
                                    "2>&1");
  ASSERT_TRUE(code == 0 || code == 4) << text;
  const json r = check_in_browser(*exe, fs::canonical(out / "campaign.html"));
  expect_page_complete(r, 0, 4);  // success by seed, distance histogram, end points, faults over time
  expect_screenshot_not_blank(*exe, fs::canonical(out / "campaign.html"));
}

// The checker can fail: a page with a broken image and a script error is caught.
TEST(PagesInABrowser, TheCheckerCatchesABrokenPage) {
  const auto exe = chromium();
  if (!exe) GTEST_SKIP() << "chromium is not installed (Debian: chromium; scripts/packages.txt lists it)";
  const fs::path page = work_dir() / "broken.html";
  std::ofstream(page) << "<!DOCTYPE html><html><head><title>b</title></head><body><img src=\"missing.png\" alt=\"m\">"
                         "<svg width=\"10\" height=\"10\"></svg><script>undefinedFunction();</script></body></html>";
  const json r = check_in_browser(*exe, page);
  EXPECT_GE(r["errors"].size(), 2U) << r.dump();  // the missing image and the ReferenceError
  ASSERT_EQ(r["images"].size(), 1U);
  EXPECT_EQ(r["images"][0]["w"], 0);
  ASSERT_EQ(r["svgs"].size(), 1U);
  EXPECT_EQ(r["svgs"][0]["marks"], 0);
}

}  // namespace
}  // namespace mer::test::cli
