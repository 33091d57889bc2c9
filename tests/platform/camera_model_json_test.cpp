// The camera-model JSON format (mer/platform/camera_model_json.hpp): every kind round-trips bit
// for bit; every malformed file is refused with its line and the key that is wrong.
#include "mer/platform/camera_model_json.hpp"

#include <gtest/gtest.h>

#include "mer/platform/camera_rig.hpp"

namespace mer::platform {
namespace {

bool same(const CameraModel& a, const CameraModel& b) {
  return camera_model_json(a) == camera_model_json(b) && a.kind() == b.kind() && a.width_px == b.width_px &&
         a.c() == b.c() && a.a() == b.a() && a.h() == b.h() && a.v() == b.v();
}

TEST(CameraModelJson, EveryKindRoundTripsExactly) {
  const ParamSet params = ParamSet::for_profile(Profile::spirit);
  const auto navcam = rover_stereo_rig(CameraId::navcam, params);
  const auto hazcam = rover_stereo_rig(CameraId::front_hazcam, params);
  ASSERT_TRUE(navcam && hazcam);
  const Cahvor& r = std::get<Cahvor>(navcam->left.geometry);
  const CameraModel cahv{Cahv{r.c, r.a, r.h, r.v}, 1024, 1024};
  for (const CameraModel* m : {&cahv, &navcam->left, &hazcam->right}) {
    const std::string text = camera_model_json(*m);
    const auto back = parse_camera_model(text, "round-trip.json");
    ASSERT_TRUE(back) << back.error() << "\n" << text;
    EXPECT_TRUE(same(*m, *back)) << text;
    if (const auto* e = std::get_if<Cahvore>(&m->geometry)) {
      const auto& f = std::get<Cahvore>(back->geometry);
      EXPECT_EQ(e->o, f.o);
      EXPECT_EQ(e->r, f.r);
      EXPECT_EQ(e->e, f.e);
      EXPECT_EQ(e->linearity, f.linearity);
    }
  }
}

std::string error_of(const std::string& text) {
  const auto m = parse_camera_model(text, "m.json");
  return m ? std::string("(parsed)") : m.error();
}

TEST(CameraModelJson, MalformedFilesNameTheLineAndTheProblem) {
  const std::string cahv = R"({"model": "CAHV", "width": 64, "height": 48,
 "C": [0, 0, 0], "A": [0, 0, 1],
 "H": [100, 0, 31.5], "V": [0, 100, 23.5]})";
  ASSERT_EQ(error_of(cahv), "(parsed)");
  EXPECT_EQ(error_of(R"({"model": "CAHV", "width": 64, "height": 48,
 "C": [0, 0, 0], "A": [0, 0, 1], "O": [0, 0, 1],
 "H": [100, 0, 31.5], "V": [0, 100, 23.5]})"),
            "m.json:2: unknown key 'O' for a CAHV model");
  EXPECT_EQ(error_of(R"({"model": "CAHVOR", "width": 64, "height": 48,
 "C": [0, 0, 0], "A": [0, 0, 1],
 "H": [100, 0, 31.5], "V": [0, 100, 23.5]})"),
            "m.json:1: missing key 'O' for a CAHVOR model");
  EXPECT_EQ(error_of(R"({"model": "PINHOLE"})"), "m.json:1: unknown model 'PINHOLE' (known: CAHV, CAHVOR, CAHVORE)");
  EXPECT_EQ(error_of(R"({"model": "CAHV", "width": 64, "height": 48,
 "C": [0, 0, "x"], "A": [0, 0, 1],
 "H": [100, 0, 31.5], "V": [0, 100, 23.5]})"),
            "m.json:2: 'C' must be a number");
  EXPECT_EQ(error_of(R"({"model": "CAHV", "width": 64, "height": 48,
 "C": [0, 0], "A": [0, 0, 1],
 "H": [100, 0, 31.5], "V": [0, 100, 23.5]})"),
            "m.json:2: 'C' must be a list of 3 numbers");
  EXPECT_EQ(error_of(R"({"model": "CAHV", "width": 64.5, "height": 48,
 "C": [0, 0, 0], "A": [0, 0, 1],
 "H": [100, 0, 31.5], "V": [0, 100, 23.5]})"),
            "m.json:1: 'width' must be a whole number of pixels, 1 to 32767");
  EXPECT_EQ(error_of(R"({"model": "CAHV", "width": 64, "height": 48,
 "C": [0, 0, 0], "A": [0, 0, 1],
 "H": [0, 0, 3], "V": [0, 100, 23.5]})"),
            "m.json:1: not a usable camera model: degenerate model (|A| or |O| not 1, or H, V, A parallel)");
  EXPECT_EQ(error_of(R"({"model": "CAHV", "width": 64, "height": 48,
 "C": [0, 0, .nan], "A": [0, 0, 1],
 "H": [100, 0, 31.5], "V": [0, 100, 23.5]})"),
            "m.json:2: 'C' must be a number, not '.nan'");
  EXPECT_NE(error_of("{\"model\": [").find("m.json:1: not valid JSON"), std::string::npos);
  EXPECT_EQ(error_of("[1, 2]"), "m.json:1: a camera model must be a JSON object");
  EXPECT_EQ(load_camera_model("/nonexistent/x.json").error(), "/nonexistent/x.json: cannot open the camera model file");
}

}  // namespace
}  // namespace mer::platform
