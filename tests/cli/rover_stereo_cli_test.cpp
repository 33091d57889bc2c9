// `rover stereo` against its contract (SPEC.md, `rover stereo --help`): outputs on a pair with a
// known disparity, points with camera models, the timing and filter tables, and every kind of
// bad input refused with exit 2, one line naming the file or flag, and nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <iterator>
#include <sstream>

#include "../autonomy/stereo_scenes.hpp"
#include "cli_support.hpp"
#include "mer/platform/camera_model_json.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mer::test::cli;

// A scratch directory per test, removed afterwards.
class RoverStereoCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mer-stereo-cli-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A 160 × 120 pair at disparity 9 written as PGM (left) and colour PPM (right).
  void write_pair() {
    const mer::test::Pair pair = mer::test::shifted_pair(160, 120, 7, [](int, int) { return 9.0; });
    write_pgm(path("left.pgm"), pair.left);
    cv::Mat right(120, 160, CV_8UC3);
    for (int y = 0; y < 120; ++y) {
      for (int x = 0; x < 160; ++x) right.at<cv::Vec3b>(y, x) = cv::Vec3b::all(pair.right.at(x, y));
    }
    ASSERT_TRUE(cv::imwrite(path("right.ppm"), right));
  }
  static void write_pgm(const std::string& file, const mer::platform::GrayImage& img) {
    std::ofstream out(file, std::ios::binary);
    out << "P5\n" << img.width() << " " << img.height() << "\n255\n";
    out.write(reinterpret_cast<const char*>(img.data()), static_cast<std::streamsize>(img.size()));
  }

  fs::path dir_;
};

// Reads a PFM written by rover stereo (little-endian, bottom row first).
std::vector<float> read_pfm(const std::string& file, int& w, int& h) {
  std::ifstream in(file, std::ios::binary);
  std::string magic;
  double scale = 0.0;
  in >> magic >> w >> h >> scale;
  in.get();
  EXPECT_EQ(magic, "Pf");
  EXPECT_LT(scale, 0.0);  // little-endian
  std::vector<float> rows(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  in.read(reinterpret_cast<char*>(rows.data()), static_cast<std::streamsize>(rows.size() * sizeof(float)));
  std::vector<float> top_down(rows.size());
  for (int y = 0; y < h; ++y) {
    std::memcpy(&top_down[static_cast<std::size_t>(y) * static_cast<std::size_t>(w)],
                &rows[static_cast<std::size_t>(h - 1 - y) * static_cast<std::size_t>(w)], static_cast<std::size_t>(w) * sizeof(float));
  }
  return top_down;
}

TEST_F(RoverStereoCli, WritesTheDisparityOfAKnownPairInEveryFormat) {
  write_pair();
  // The x-Sobel prefilter: Spirit's default box band-pass (nav.stereo_prefilter 2) puts this
  // synthetic pair's sub-pixel disparity about 0.5 px low (8.45-8.5 of 9), beyond the check below.
  const RoverResult r = rover("stereo " + path("left.pgm") + " " + path("right.ppm") +
                              " --max-disp 20 --repeat 2 --param nav.stereo_prefilter=1 --out " + path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  int w = 0, h = 0;
  const std::vector<float> d = read_pfm(path("out/disparity.pfm"), w, h);
  ASSERT_EQ(w, 160);
  ASSERT_EQ(h, 120);
  const cv::Mat png = cv::imread(path("out/disparity.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_16UC1);
  const cv::Mat reasons = cv::imread(path("out/reasons.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(reasons.type(), CV_8UC3);
  int valid = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float v = d[static_cast<std::size_t>(y) * 160 + static_cast<std::size_t>(x)];
      const std::uint16_t p = png.at<std::uint16_t>(y, x);
      const bool white = reasons.at<cv::Vec3b>(y, x) == cv::Vec3b(255, 255, 255);
      if (std::isnan(v)) {
        EXPECT_EQ(p, 0);
        EXPECT_FALSE(white);
        continue;
      }
      ++valid;
      EXPECT_NEAR(v, 9.0F, 0.5F) << x << "," << y;
      EXPECT_EQ(p, static_cast<std::uint16_t>(std::lround(16.0 * static_cast<double>(v))));
      EXPECT_TRUE(white);  // valid pixels are white in reasons.png
    }
  }
  EXPECT_GT(valid, 160 * 120 / 2);
  EXPECT_TRUE(fs::exists(path("out/rectified_left.png")));
  EXPECT_FALSE(fs::exists(path("out/points.ply")));  // no models, no points
  // The report: a time per stage and a count per filter that add up to the image.
  const std::string stages = r.out.substr(0, r.out.find("\nfilter"));
  const std::string filters = r.out.substr(r.out.find("\nfilter"));
  long total = 0;
  for (const char* name : {"border", "fixed_mask", "flat", "range_edge", "ambiguity", "curvature", "lrlos",
                                  "overhang", "blob", "moving_mask", "valid"}) {
    const std::vector<std::string> row = param_row(filters, name);
    ASSERT_GE(row.size(), 3U) << name << "\n" << r.out;
    total += std::stol(row[1]);
  }
  EXPECT_EQ(total, 160 * 120);
  EXPECT_EQ(std::stol(param_row(filters, "valid").at(1)), valid);
  for (const char* stage : {"downsample", "rectify", "photometric", "prefilter", "correlate", "overhang",
                                   "blob", "triangulate", "total"}) {
    EXPECT_FALSE(param_row(stages, stage).empty()) << stage;
  }
  EXPECT_TRUE(contains(r.out, "mean CPU time over 2 runs")) << r.out;
}

TEST_F(RoverStereoCli, WithModelsWritesRoverFramePoints) {
  // A rectified CAHV pair 0.9 m above flat ground, looking down; the ground at 0.8 m depth.
  mer::platform::Cahv l;
  l.c = mer::math::Vec3{0.0, 0.05, 0.8};
  l.a = mer::math::Vec3{0.0, 0.0, -1.0};
  const mer::math::Vec3 h_unit{0.0, -1.0, 0.0};
  const mer::math::Vec3 v_unit = l.a.cross(h_unit);
  l.h = 100.0 * h_unit + 79.5 * l.a;
  l.v = 100.0 * v_unit + 59.5 * l.a;
  mer::platform::Cahv rc = l;
  rc.c = l.c + 0.1 * h_unit;
  std::ofstream(path("l.json")) << mer::platform::camera_model_json(mer::platform::as_model(l, 160, 120));
  std::ofstream(path("r.json")) << mer::platform::camera_model_json(mer::platform::as_model(rc, 160, 120));
  const mer::test::Pair pair = mer::test::shifted_pair(160, 120, 8, [](int, int) { return 12.5; });
  write_pgm(path("left.pgm"), pair.left);
  write_pgm(path("right.pgm"), pair.right);
  const RoverResult r = rover("stereo " + path("left.pgm") + " " + path("right.pgm") + " --models " + path("l.json") +
                              " " + path("r.json") + " --downsample 1 --param nav.stereo_filter_overhang=0 --out " +
                              path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream ply(path("out/points.ply"));
  std::string line;
  long vertices = -1;
  while (std::getline(ply, line) && line != "end_header") {
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stol(line.substr(15));
  }
  EXPECT_GT(vertices, 5000);
  long on_ground = 0;
  for (long i = 0; i < vertices && std::getline(ply, line); ++i) {
    std::istringstream in(line);
    double x = 0, y = 0, z = 0;
    in >> x >> y >> z;
    on_ground += std::abs(z) < 0.02 ? 1 : 0;
  }
  EXPECT_GT(on_ground, vertices * 95 / 100);
  EXPECT_EQ(std::stol(param_row(r.out.substr(r.out.find("\nfilter")), "valid").at(1)), vertices);
}

TEST_F(RoverStereoCli, BadInputIsExit2WithOneLineAndNothingWritten) {
  write_pair();
  std::ofstream(path("broken.json")) << "{\"model\": \"CAHV\",\n \"width\": 160, \"height\": 120,\n \"C\": [0, 0],"
                                         " \"A\": [0, 0, 1], \"H\": [100, 0, 80], \"V\": [0, 100, 60]}";
  std::ofstream(path("not-an-image.png")) << "hello";
  const std::string l = path("left.pgm");
  const std::string r = path("right.ppm");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {l + " " + path("missing.png"), "missing.png: no such file"},
      {l + " " + path("not-an-image.png"), "not-an-image.png: not a readable image"},
      {l, "needs exactly two images"},
      {l + " " + r + " --max-disp 0", "--max-disp '0' must be a whole number >= 1"},
      {l + " " + r + " --max-disp 10 --min-disp 11", "--min-disp 11 is above --max-disp 10"},
      {l + " " + r + " --window 8", "window must be odd"},
      {l + " " + r + " --window x", "--window 'x' must be a whole number >= 3"},
      {l + " " + r + " --filters flat,bogus", "unknown filter 'bogus'"},
      {l + " " + r + " --param nav.stereo_gamma=99", "nav.stereo_gamma"},
      {l + " " + r + " --models " + path("broken.json") + " " + path("broken.json"), "broken.json:3: 'C' must be a list of 3 numbers"},
      {l + " " + r + " --models " + path("broken.json"), "--models needs two files"},
      {l + " " + r + " --frobnicate", "unknown option '--frobnicate'"},
      {l + " " + r + " --mask " + path("missing-mask.png"), "missing-mask.png: no such file"},
  };
  for (const auto& [args, message] : cases) {
    const RoverResult res = rover("stereo " + args + " --out " + path("never"));
    EXPECT_EQ(res.exit_code, 2) << args << "\n" << res.err;
    EXPECT_TRUE(contains(res.err, message)) << args << "\n" << res.err;
    EXPECT_EQ(lines(res.err).size(), 1U) << res.err;
    EXPECT_EQ(res.out, "");
    EXPECT_FALSE(fs::exists(path("never"))) << args;
  }
  // A mask of the wrong size, and images of different sizes.
  write_pgm(path("small.pgm"), mer::platform::GrayImage(40, 30, 0));
  for (const std::string& args : {l + " " + r + " --mask " + path("small.pgm"), l + " " + path("small.pgm")}) {
    const RoverResult res = rover("stereo " + args + " --out " + path("never"));
    EXPECT_EQ(res.exit_code, 2) << args;
    EXPECT_TRUE(contains(res.err, "40x30")) << res.err;
    EXPECT_FALSE(fs::exists(path("never")));
  }
}

}  // namespace

namespace mer::test::cli {
namespace {

// `rover drive --save-images`: a directed visodom arc on a VL-I patch images with the NAVCAMs
// before each step; every pair lands under DIR/images/ as two PNGs (the rendered 256² frames)
// and two camera-model files that load back, and report.html links each of them by step.
class RoverDriveImagesCli : public RoverStereoCli {};

TEST_F(RoverDriveImagesCli, SaveImagesWritesEveryPairWithItsModelsAndLinksThem) {
  {
    std::ofstream s(path("visodom.yaml"));
    s << "name: save-images\nseed: 5\nprofile: opportunity\n"
         "terrain:\n  size_m: [16, 10]\n  rocks: {model: golombek-rapp, k: 0.07}\n"
         "rover: {x: 0, y: 0, heading_deg: 0}\nsol: {start: \"11:00\", tod_limit: \"12:00\"}\n"
         "sequence:\n  - {cmd: ARC, length_m: 2.0, mode: visodom}\n";
  }
  const auto r = rover("drive " + path("visodom.yaml") + " --save-images --quiet --out " + path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<fs::path> pngs;
  for (const auto& e : fs::directory_iterator(path("out/images"))) {
    if (e.path().extension() == ".png") pngs.push_back(e.path());
  }
  ASSERT_GE(pngs.size(), 2U);
  std::ifstream html_in(path("out/report.html"));
  const std::string html((std::istreambuf_iterator<char>(html_in)), std::istreambuf_iterator<char>());
  for (const fs::path& png : pngs) {
    const cv::Mat img = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << png;
    EXPECT_EQ(img.cols, 256);
    EXPECT_EQ(img.rows, 256);
    EXPECT_EQ(img.type(), CV_8UC1);
    cv::Scalar mean;
    cv::Scalar sd;
    cv::meanStdDev(img, mean, sd);
    EXPECT_GT(sd[0], 10.0) << png << ": a rendered scene, not a uniform frame";
    fs::path model = png;
    model.replace_extension(".json");
    const auto m = mer::platform::load_camera_model(model.string());
    ASSERT_TRUE(m.has_value()) << model;
    EXPECT_EQ(m->width_px, 256);
    EXPECT_NE(html.find("images/" + png.filename().string()), std::string::npos) << png.filename();
    EXPECT_NE(html.find("images/" + model.filename().string()), std::string::npos) << model.filename();
  }
  // Without the flag nothing is saved.
  const auto plain = rover("drive " + path("visodom.yaml") + " --quiet --out " + path("plain"));
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_FALSE(fs::exists(path("plain/images")));
}

}  // namespace
}  // namespace mer::test::cli
