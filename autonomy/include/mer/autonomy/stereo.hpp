// mer/autonomy/stereo.hpp — the MER stereo pipeline (paper §5, "Robust Stereo Image
// Processing"): from a raw image pair to a disparity image with a reason for every pixel it
// rejects, and XYZ points in the rover frame.
//
// The stages, in order, each switchable (nav.stereo_* parameters) and each filter counting the
// pixels it removes:
//   1. downsample   k×k box (1024² → 256² at k = 4, Table 3)
//   2. rectify      resample both eyes through the linearized epipolar CAHV pair (remap tables
//                   built once, in create())
//   3. photometric  gamma correction of both eyes, then the right eye's brightness mean and
//                   spread matched to the left's (one look-up table per eye)
//   4. prefilter    band-pass, clamped to ±cap: the horizontal derivative of a vertical [1 2 1]
//                   smoothing (x-Sobel, StereoBM's default), or a difference of boxes (3×3 minus
//                   N×N, the DoG/LoG lineage of JPL's correlator)
//   5. correlate    SAD over a w×w window (7×7) at every integer disparity of the search range
//                   (incremental box sums, uint16), the left and the right eye's best match,
//                   parabola sub-pixel refinement
//   6. filters      border, fixed vehicle mask, flat, range edge, ambiguity, curvature threshold,
//                   left–right line of sight, overhang, blob, moving vehicle mask — in that order;
//                   a pixel's reason is the first filter that rejected it
//   7. triangulate  each valid disparity to a point in the rover frame through the linearized
//                   left model (needs camera models)
//
// Untrusted code (DESIGN.md): any input — black, white or noise images, mismatched sizes, a NaN
// or degenerate model, a disparity range wider than the image — gives a result (possibly with no
// valid pixel) or a StereoFailure; never a crash. A pure function of its inputs: no threads, no
// clock in the result (StageTimes is separate), integer arithmetic through the correlator, so
// the SSE2 and AVX2 kernels give bit-identical results (a test checks).
//
//   auto stereo = StereoPipeline::create(StereoParams::from(params),
//                                        StereoSetup{.cameras = StereoCameras{rig.left, rig.right}});
//   if (!stereo) fail(stereo.error().message);
//   auto result = stereo->run(left.view(), right.view());       // 1024² raw images
//   for (std::size_t i = 0; i < result->xyz_R.size(); ++i) { if (result->valid(i)) use(result->xyz_R[i]); }
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <tl/expected.hpp>
#include <vector>

#include "mer/platform/camera_model.hpp"
#include "mer/platform/image.hpp"
#include "mer/platform/registry.hpp"

namespace mer::autonomy {

// The filters, in the order they run.
enum class StereoFilter : std::uint8_t {
  border,       // window off the image or on unrectified pixels, or best match off the right
                // image; a disparity search the left image edge cuts to less than half the
                // range, or (without LRLOS) cuts short at all (with LRLOS a search cut to at
                // least half runs over the disparities that fit)
  fixed_mask,   // the pixel is in the camera's fixed vehicle mask
  flat,         // the minimum is not unique: it shares its value with a neighbour (paper)
  range_edge,   // the SAD minimum is at an end of the search range, or where the left image
                // edge cuts the search short
  ambiguity,    // another minimum, away from the best's neighbours, comes within the uniqueness
                // margin (the paper's "unique minimum" with a margin; StereoBM's uniquenessRatio)
  curvature,    // C(d−1) − 2C(d) + C(d+1) below the threshold
  lrlos,        // the right eye's best match does not point back (left–right line of sight)
  overhang,     // the range looms back toward the rover over the kept ranges below it
  blob,         // part of a small disconnected region
  moving_mask,  // the 3-D point lies inside the wheels' swept volume
};
inline constexpr std::size_t kStereoFilterCount = 10;
inline constexpr std::array<StereoFilter, kStereoFilterCount> kStereoFilters = {
    StereoFilter::border,    StereoFilter::fixed_mask, StereoFilter::flat,
    StereoFilter::range_edge, StereoFilter::ambiguity, StereoFilter::curvature,
    StereoFilter::lrlos,     StereoFilter::overhang,   StereoFilter::blob,
    StereoFilter::moving_mask};
[[nodiscard]] std::string_view name(StereoFilter filter) noexcept;
[[nodiscard]] std::optional<StereoFilter> parse_stereo_filter(std::string_view text) noexcept;
constexpr std::size_t index(StereoFilter f) noexcept { return static_cast<std::size_t>(f); }

// Why a pixel has no disparity: valid, or the filter that removed it (PixelReason k + 1 is
// StereoFilter k).
enum class PixelReason : std::uint8_t {
  valid,
  border,
  fixed_mask,
  flat,
  range_edge,
  ambiguity,
  curvature,
  lrlos,
  overhang,
  blob,
  moving_mask,
};
inline constexpr std::size_t kPixelReasonCount = kStereoFilterCount + 1;
[[nodiscard]] std::string_view name(PixelReason reason) noexcept;
[[nodiscard]] constexpr PixelReason reason_of(StereoFilter f) noexcept {
  return static_cast<PixelReason>(static_cast<std::uint8_t>(f) + 1U);
}

enum class StereoStage : std::uint8_t {
  downsample,
  rectify,
  photometric,
  prefilter,
  correlate,  // SAD, both eyes' minima, and the per-pixel filters (border … lrlos), sub-pixel
  overhang,
  blob,
  triangulate,  // XYZ and the moving vehicle mask
};
inline constexpr std::size_t kStereoStageCount = 8;
[[nodiscard]] std::string_view name(StereoStage stage) noexcept;

enum class PrefilterKind : std::uint8_t { none, xsobel, box_difference };
[[nodiscard]] std::string_view name(PrefilterKind kind) noexcept;

// Which correlator kernel runs. Every path gives bit-identical results.
enum class SimdPath : std::uint8_t { automatic, baseline, avx2 };
[[nodiscard]] bool avx2_available() noexcept;

// The nav.stereo_* parameters (platform/src/camera_params.cpp documents each), plus the search
// range of Table 3 (nav.stereo_min_range_m / nav.stereo_max_range_m).
struct StereoParams {
  int downsample = 4;
  bool rectify = true;
  double gamma = 0.7;
  bool brightness_match = true;
  PrefilterKind prefilter = PrefilterKind::xsobel;
  int prefilter_size = 9;  // box_difference: the large box
  int prefilter_cap = 31;
  int window = 7;
  bool subpixel = true;
  std::array<bool, kStereoFilterCount> filters{true, true, true, true, true,
                                               true, true, true, true, true};
  double uniqueness_pct = 10.0;
  int min_curvature = 16;
  int lrlos_tolerance_px = 1;
  double overhang_fraction = 0.15;
  int overhang_support_px = 4;
  int blob_min_px = 30;
  double blob_step_px = 1.0;
  double moving_mask_margin_m = 0.05;
  double min_range_m = 0.3;
  double max_range_m = 5.0;
  SimdPath simd = SimdPath::automatic;

  [[nodiscard]] static StereoParams from(const platform::ParamSet& params);
  [[nodiscard]] bool enabled(StereoFilter f) const noexcept { return filters[index(f)]; }
  void enable(StereoFilter f, bool on) noexcept { filters[index(f)] = on; }
};

// Inclusive range of integer disparities searched (x_left − x_right, ≥ 0).
struct DisparityRange {
  int min_px = 0;
  int max_px = 0;
};

// The two raw cameras, at the resolution of the images run() is given (rover frame for XYZ).
struct StereoCameras {
  platform::CameraModel left;
  platform::CameraModel right;
};

struct StereoSetup {
  // Without cameras the images are taken as rectified already: nothing is resampled, no XYZ, no
  // moving vehicle mask, and `disparities` must be given.
  std::optional<StereoCameras> cameras;
  // Default (with cameras): the search range min_range_m … max_range_m through the linearized
  // pair, d = f·b/z.
  std::optional<DisparityRange> disparities;
  // The left camera's fixed vehicle mask in its own (downsampled, unrectified) image frame,
  // 0 = usable, anything else = vehicle; empty = no mask. Rectified with the image.
  platform::GrayImage fixed_mask;
};

enum class StereoError : std::uint8_t {
  bad_params,    // a parameter outside its meaning (even window, prefilter size, …)
  bad_model,     // a camera model is invalid or the pair cannot be linearized
  bad_range,     // no disparity range, or an empty or negative one
  bad_mask,      // the fixed mask's size does not match the image
  bad_image,     // an empty or invalid image view
  size_mismatch, // the two images differ in size, or from the models, or too small/large
};
[[nodiscard]] std::string_view name(StereoError error) noexcept;

struct StereoFailure {
  StereoError code = StereoError::bad_params;
  std::string message;  // one line: what is wrong
};

struct StereoResult {
  int width = 0;   // the correlated (downsampled, rectified) image
  int height = 0;
  std::vector<float> disparity;         // px, NaN = none; row-major
  std::vector<PixelReason> reason;      // per pixel
  std::vector<std::array<float, 3>> xyz_R;  // per pixel, rover frame, m; NaN = none; empty without cameras
  std::array<int, kStereoFilterCount> removed{};  // pixels each filter removed
  int valid_count = 0;
  DisparityRange range;                 // what was searched
  platform::GrayImage rectified_left;   // the left image as correlated (after stage 3)
  platform::GrayImage rectified_right;

  [[nodiscard]] std::size_t pixel(int x, int y) const noexcept {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
  [[nodiscard]] bool valid(std::size_t i) const noexcept { return reason[i] == PixelReason::valid; }
};

// CPU seconds of the calling thread per stage of the last run (not part of the result: the
// result is deterministic).
struct StageTimes {
  std::array<double, kStereoStageCount> seconds{};
};

class StereoPipeline {
 public:
  [[nodiscard]] static tl::expected<StereoPipeline, StereoFailure> create(const StereoParams& params,
                                                                          StereoSetup setup);
  StereoPipeline(StereoPipeline&& other) noexcept;
  StereoPipeline& operator=(StereoPipeline&& other) noexcept;
  ~StereoPipeline();

  [[nodiscard]] tl::expected<StereoResult, StereoFailure> run(platform::GrayView left,
                                                              platform::GrayView right,
                                                              StageTimes* times = nullptr);
  // The same, reusing `out`'s buffers (no allocation once warm).
  [[nodiscard]] tl::expected<void, StereoFailure> run(platform::GrayView left,
                                                      platform::GrayView right, StereoResult& out,
                                                      StageTimes* times = nullptr);

  [[nodiscard]] const StereoParams& params() const noexcept;
  [[nodiscard]] DisparityRange disparities() const noexcept;
  // The linearized pair run() correlates in (when rectifying with cameras).
  [[nodiscard]] const std::optional<platform::LinearPair>& linear_pair() const noexcept;
  [[nodiscard]] SimdPath simd_path() const noexcept;  // the kernel actually used

 private:
  struct State;
  explicit StereoPipeline(std::unique_ptr<State> state) noexcept;
  std::unique_ptr<State> state_;
};

}  // namespace mer::autonomy
