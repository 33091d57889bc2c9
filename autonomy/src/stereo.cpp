// The MER stereo pipeline (stereo.hpp): configuration and validation, the image stages
// (downsample, rectify, photometric, prefilter), the correlator driver with the per-pixel filters
// and sub-pixel refinement, and the image-level filters (overhang, blob) and triangulation with
// the moving vehicle mask.
#include "mer/autonomy/stereo.hpp"

#include <algorithm>
#include <bit>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "mer/platform/camera_rig.hpp"
#include "stereo_correlate.hpp"

namespace mer::autonomy {

namespace {

using platform::GrayImage;
using platform::GrayView;

constexpr int kMaxInputSide = 16384;
constexpr std::uint16_t kNoCost = 0xFFFF;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

tl::unexpected<StereoFailure> failure(StereoError code, std::string message) {
  return tl::unexpected(StereoFailure{code, std::move(message)});
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The calling thread's CPU time (not wall time: on a shared machine the stage split stays
// meaningful when the process waits for a core).
double thread_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Adds the CPU time since the last lap to `times[stage]` (when timing).
class StageTimer {
 public:
  explicit StageTimer(StageTimes* times) : times_(times) {
    if (times_ != nullptr) {
      times_->seconds.fill(0.0);
      start_ = thread_cpu_seconds();
    }
  }
  void lap(StereoStage stage) {
    if (times_ == nullptr) return;
    const double now = thread_cpu_seconds();
    times_->seconds[static_cast<std::size_t>(stage)] += now - start_;
    start_ = now;
  }

 private:
  StageTimes* times_;
  double start_ = 0.0;
};

tl::expected<void, StereoFailure> validate_params(const StereoParams& p) {
  const auto bad = [](const std::string& what) { return failure(StereoError::bad_params, what); };
  if (p.downsample < 1 || p.downsample > 8) return bad("downsample must be 1..8");
  if (p.window < 3 || p.window > 15 || p.window % 2 == 0) return bad("window must be odd, 3..15");
  if (p.prefilter_size < 5 || p.prefilter_size > 31 || p.prefilter_size % 2 == 0) {
    return bad("prefilter size must be odd, 5..31");
  }
  if (p.prefilter_cap < 1 || p.prefilter_cap > 127) return bad("prefilter cap must be 1..127");
  if (!std::isfinite(p.gamma) || p.gamma < 0.2 || p.gamma > 5.0) return bad("gamma must be 0.2..5");
  if (p.min_curvature < 0) return bad("minimum curvature must be >= 0");
  if (!std::isfinite(p.uniqueness_pct) || p.uniqueness_pct < 0.0 || p.uniqueness_pct > 100.0) {
    return bad("uniqueness margin must be 0..100 %");
  }
  if (p.lrlos_tolerance_px < 0) return bad("LRLOS tolerance must be >= 0");
  if (!std::isfinite(p.overhang_fraction) || p.overhang_fraction < 0.0 || p.overhang_fraction > 0.9) {
    return bad("overhang fraction must be 0..0.9");
  }
  if (p.overhang_support_px < 1 || p.overhang_support_px > 32) return bad("overhang support must be 1..32");
  if (p.blob_min_px < 1) return bad("blob size must be >= 1");
  if (!std::isfinite(p.blob_step_px) || p.blob_step_px < 0.0) return bad("blob step must be >= 0");
  if (!std::isfinite(p.moving_mask_margin_m) || p.moving_mask_margin_m < 0.0) {
    return bad("moving mask margin must be >= 0");
  }
  if (!std::isfinite(p.min_range_m) || !std::isfinite(p.max_range_m) || !(p.min_range_m > 0.0) ||
      !(p.max_range_m > p.min_range_m)) {
    return bad("the stereo search range must satisfy 0 < min < max");
  }
  return {};
}

// Two CAHV models already epipolar-aligned (same A, H, V; baseline along H'): usable unrectified.
tl::expected<platform::LinearPair, StereoFailure> aligned_pair(const StereoCameras& cams) {
  const auto* l = std::get_if<platform::Cahv>(&cams.left.geometry);
  const auto* r = std::get_if<platform::Cahv>(&cams.right.geometry);
  const auto bad = failure(StereoError::bad_model,
                           "rectification is off but the models are not an epipolar-aligned CAHV pair");
  if (l == nullptr || r == nullptr) return bad;
  const auto plane = platform::image_plane(cams.left);
  if (!plane || !platform::validate(cams.right)) return bad;
  const double tol = 1e-9 * std::max(1.0, l->h.norm() + l->v.norm());
  if ((l->a - r->a).norm() > 1e-9 || (l->h - r->h).norm() > tol || (l->v - r->v).norm() > tol) return bad;
  const math::Vec3 b = r->c - l->c;
  if (!(b.norm() > 1e-9) || b.normalized().dot(plane->h_unit) < 1.0 - 1e-9) return bad;
  if (std::abs(plane->hs - plane->vs) > 1e-9 * plane->hs) return bad;
  platform::LinearPair pair;
  pair.left = *l;
  pair.right = *r;
  pair.width_px = cams.left.width_px;
  pair.height_px = cams.left.height_px;
  pair.focal_px = plane->hs;
  pair.baseline_m = b.norm();
  return pair;
}

// ---- image stages ----------------------------------------------------------------------------

// k×k box mean, rounded: (Σ + k²/2) / k². The k rows are summed into a uint16 row first (≤ 64 ×
// 255 fits), then groups of k columns; for k = 2, 4, 8 the division is a shift.
template <int K>
void box_downsample_fixed(GrayView in, GrayImage& out, std::vector<std::uint16_t>& acc) {
  const int w = in.width / K;
  const int h = in.height / K;
  constexpr int kShift = K == 2 ? 2 : (K == 4 ? 4 : 6);
  constexpr unsigned kHalf = (K * K) / 2;
  std::uint16_t* __restrict sum = acc.data();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* __restrict r0 = in.row(y * K);
    for (int x = 0; x < w * K; ++x) sum[x] = r0[x];
    for (int dy = 1; dy < K; ++dy) {
      const std::uint8_t* __restrict r = in.row(y * K + dy);
      for (int x = 0; x < w * K; ++x) sum[x] = static_cast<std::uint16_t>(sum[x] + r[x]);
    }
    std::uint8_t* __restrict o = out.row(y);
    for (int x = 0; x < w; ++x) {
      unsigned s = 0;
      for (int dx = 0; dx < K; ++dx) s += sum[x * K + dx];
      o[x] = static_cast<std::uint8_t>((s + kHalf) >> kShift);
    }
  }
}

void box_downsample(GrayView in, int k, GrayImage& out, std::vector<std::uint16_t>& acc) {
  const int w = in.width / k;
  const int h = in.height / k;
  out.resize(w, h);
  acc.assign(static_cast<std::size_t>(in.width), 0);
  switch (k) {
    case 2: box_downsample_fixed<2>(in, out, acc); return;
    case 4: box_downsample_fixed<4>(in, out, acc); return;
    case 8: box_downsample_fixed<8>(in, out, acc); return;
    default: break;
  }
  const auto kk = static_cast<unsigned>(k * k);
  for (int y = 0; y < h; ++y) {
    std::fill(acc.begin(), acc.end(), std::uint16_t{0});
    for (int dy = 0; dy < k; ++dy) {
      const std::uint8_t* row = in.row(y * k + dy);
      for (int x = 0; x < in.width; ++x) {
        acc[static_cast<std::size_t>(x)] = static_cast<std::uint16_t>(acc[static_cast<std::size_t>(x)] + row[x]);
      }
    }
    std::uint8_t* o = out.row(y);
    for (int x = 0; x < w; ++x) {
      unsigned s = 0;
      const std::uint16_t* const group = acc.data() + static_cast<std::ptrdiff_t>(x) * k;
      for (int dx = 0; dx < k; ++dx) s += group[dx];
      o[x] = static_cast<std::uint8_t>((s + kk / 2) / kk);
    }
  }
}

void copy_view(GrayView in, GrayImage& out) {
  out.resize(in.width, in.height);
  for (int y = 0; y < in.height; ++y) std::copy(in.row(y), in.row(y) + in.width, out.row(y));
}

struct Moments {
  double mean = 0.0;
  double sd = 0.0;
};

Moments moments(const std::array<std::uint32_t, 256>& hist, const std::array<std::uint8_t, 256>& lut) {
  double n = 0.0;
  double s = 0.0;
  double s2 = 0.0;
  for (std::size_t v = 0; v < 256; ++v) {
    const double c = hist[v];
    const double g = lut[v];
    n += c;
    s += c * g;
    s2 += c * g * g;
  }
  if (n == 0.0) return {};
  const double mean = s / n;
  return Moments{mean, std::sqrt(std::max(0.0, s2 / n - mean * mean))};
}

// The histogram of every other pixel of every other row (the brightness statistics need no
// more), into two interleaved sub-histograms so equal neighbours do not wait on each other.
void histogram(const GrayImage& img, const std::vector<std::uint8_t>* sourced,
               std::array<std::uint32_t, 256>& hist) {
  std::array<std::array<std::uint32_t, 256>, 2> sub{};
  const int w = img.width();
  for (int y = 0; y < img.height(); y += 2) {
    const std::uint8_t* p = img.row(y);
    const std::uint8_t* m = sourced == nullptr ? nullptr : sourced->data() + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; x += 2) {
      const unsigned keep = m == nullptr || m[x] != 0 ? 1U : 0U;
      sub[static_cast<std::size_t>((x >> 1) & 1)][p[x]] += keep;
    }
  }
  for (std::size_t v = 0; v < 256; ++v) hist[v] = sub[0][v] + sub[1][v];
}

void apply_lut(GrayImage& img, const std::array<std::uint8_t, 256>& lut) {
  std::uint8_t* p = img.data();
  const std::size_t n = img.size();
  for (std::size_t i = 0; i < n; ++i) p[i] = lut[p[i]];
}

// The x-Sobel band-pass: out = clamp(v(x+1) − v(x−1), ±cap) + cap with v = I(y−1) + 2I(y) +
// I(y+1); borders replicate. Every loop vectorises.
void prefilter_xsobel(const GrayImage& in, int cap, GrayImage& out, std::vector<std::int16_t>& v) {
  const int w = in.width();
  const int h = in.height();
  out.resize(w, h);
  v.resize(static_cast<std::size_t>(w));
  std::int16_t* __restrict vv = v.data();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* __restrict up = in.row(std::max(y - 1, 0));
    const std::uint8_t* __restrict mid = in.row(y);
    const std::uint8_t* __restrict down = in.row(std::min(y + 1, h - 1));
    for (int x = 0; x < w; ++x) {
      vv[x] = static_cast<std::int16_t>(up[x] + 2 * mid[x] + down[x]);
    }
    std::uint8_t* __restrict o = out.row(y);
    const auto clamp_cap = [cap](int g) {
      return static_cast<std::uint8_t>((g < -cap ? -cap : (g > cap ? cap : g)) + cap);
    };
    if (w == 1) {
      o[0] = clamp_cap(0);
      continue;
    }
    o[0] = clamp_cap(vv[1] - vv[0]);
    for (int x = 1; x < w - 1; ++x) {
      const int g = vv[x + 1] - vv[x - 1];
      o[x] = static_cast<std::uint8_t>((g < -cap ? -cap : (g > cap ? cap : g)) + cap);
    }
    o[w - 1] = clamp_cap(vv[w - 1] - vv[w - 2]);
  }
}

// 3×3 box minus N×N box, rounded, clamped to ±cap, offset by cap: output in [0, 2·cap].
// Borders replicate. Integer arithmetic (the 1/(9N²) scale is a Q20 reciprocal). The row loops
// are stereo_rows.inc's (compiled for the ISA the pipeline runs: the same bits).
void prefilter_box_difference(const detail::RowLoops& loops, const GrayImage& in, int size, int cap, GrayImage& out,
                              std::vector<std::int32_t>& pad, std::vector<std::int32_t>& col3,
                              std::vector<std::int32_t>& coln, std::vector<std::int32_t>& prefix) {
  const int w = in.width();
  const int h = in.height();
  const int rn = size / 2;
  const int pw = w + 2 * rn;
  const int ph = h + 2 * rn;
  pad.resize(static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph));
  for (int y = 0; y < ph; ++y) {
    const std::uint8_t* src = in.row(std::clamp(y - rn, 0, h - 1));
    std::int32_t* dst = pad.data() + static_cast<std::ptrdiff_t>(y) * pw;
    std::fill(dst, dst + rn, static_cast<std::int32_t>(src[0]));
    std::copy(src, src + w, dst + rn);
    std::fill(dst + rn + w, dst + pw, static_cast<std::int32_t>(src[w - 1]));
  }
  out.resize(w, h);
  col3.assign(static_cast<std::size_t>(pw), 0);
  coln.assign(static_cast<std::size_t>(pw), 0);
  prefix.resize(static_cast<std::size_t>(pw) + 1);
  const std::int64_t n2 = static_cast<std::int64_t>(size) * size;
  detail::BoxDifferenceRow row;
  row.width = w;
  row.padded_width = pw;
  row.size = size;
  row.cap = cap;
  row.recip = ((std::int64_t{1} << 20) + 4 * n2) / (9 * n2);  // round(2^20 / 9N²)
  row.coln = coln.data();
  row.col3 = col3.data();
  row.prefix = prefix.data();
  const auto row_of = [&](int y) { return pad.data() + static_cast<std::ptrdiff_t>(y) * pw; };
  for (int y = 0; y < size; ++y) {  // column sums for output row 0: padded rows 0 … size−1
    const std::int32_t* r = row_of(y);
    for (int x = 0; x < pw; ++x) coln[static_cast<std::size_t>(x)] += r[x];
  }
  for (int y = rn - 1; y <= rn + 1; ++y) {
    const std::int32_t* r = row_of(y);
    for (int x = 0; x < pw; ++x) col3[static_cast<std::size_t>(x)] += r[x];
  }
  for (int y = 0; y < h; ++y) {
    row.add_n = y > 0 ? row_of(y + size - 1) : nullptr;  // the column sums slide down one row
    row.sub_n = y > 0 ? row_of(y - 1) : nullptr;
    row.add_3 = y > 0 ? row_of(y + rn + 1) : nullptr;
    row.sub_3 = y > 0 ? row_of(y + rn - 2) : nullptr;
    row.out = out.row(y);
    loops.box_difference(row);
  }
}

// Erosion of a 0/1 mask by a (2r+1)² box: 1 where the whole window is 1 (outside the image = 0).
void window_ok(const std::vector<std::uint8_t>& mask, int w, int h, int r, std::vector<std::uint8_t>& out,
               std::vector<std::int32_t>& integral) {
  const int iw = w + 1;
  integral.assign(static_cast<std::size_t>(iw) * static_cast<std::size_t>(h + 1), 0);
  for (int y = 0; y < h; ++y) {
    std::int32_t run = 0;
    for (int x = 0; x < w; ++x) {
      run += mask[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] != 0 ? 1 : 0;
      integral[static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(iw) + static_cast<std::size_t>(x + 1)] =
          integral[static_cast<std::size_t>(y) * static_cast<std::size_t>(iw) + static_cast<std::size_t>(x + 1)] + run;
    }
  }
  out.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  const std::int32_t full = (2 * r + 1) * (2 * r + 1);
  const auto at = [&](int x, int y) {
    return integral[static_cast<std::size_t>(y) * static_cast<std::size_t>(iw) + static_cast<std::size_t>(x)];
  };
  for (int y = r; y < h - r; ++y) {
    for (int x = r; x < w - r; ++x) {
      const std::int32_t s = at(x + r + 1, y + r + 1) - at(x - r, y + r + 1) - at(x + r + 1, y - r) + at(x - r, y - r);
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = s == full ? 1 : 0;
    }
  }
}

}  // namespace

// ---- names -----------------------------------------------------------------------------------

std::string_view name(StereoFilter filter) noexcept {
  switch (filter) {
    case StereoFilter::border: return "border";
    case StereoFilter::fixed_mask: return "fixed_mask";
    case StereoFilter::range_edge: return "range_edge";
    case StereoFilter::flat: return "flat";
    case StereoFilter::ambiguity: return "ambiguity";
    case StereoFilter::curvature: return "curvature";
    case StereoFilter::lrlos: return "lrlos";
    case StereoFilter::overhang: return "overhang";
    case StereoFilter::blob: return "blob";
    case StereoFilter::moving_mask: return "moving_mask";
  }
  return "?";
}

std::optional<StereoFilter> parse_stereo_filter(std::string_view text) noexcept {
  for (const StereoFilter f : kStereoFilters) {
    if (text == name(f)) return f;
  }
  return std::nullopt;
}

std::string_view name(PixelReason reason) noexcept {
  switch (reason) {
    case PixelReason::valid: return "valid";
    case PixelReason::border: return "border";
    case PixelReason::fixed_mask: return "fixed_mask";
    case PixelReason::range_edge: return "range_edge";
    case PixelReason::flat: return "flat";
    case PixelReason::ambiguity: return "ambiguity";
    case PixelReason::curvature: return "curvature";
    case PixelReason::lrlos: return "lrlos";
    case PixelReason::overhang: return "overhang";
    case PixelReason::blob: return "blob";
    case PixelReason::moving_mask: return "moving_mask";
  }
  return "?";
}

std::string_view name(StereoStage stage) noexcept {
  switch (stage) {
    case StereoStage::downsample: return "downsample";
    case StereoStage::rectify: return "rectify";
    case StereoStage::photometric: return "photometric";
    case StereoStage::prefilter: return "prefilter";
    case StereoStage::correlate: return "correlate";
    case StereoStage::overhang: return "overhang";
    case StereoStage::blob: return "blob";
    case StereoStage::triangulate: return "triangulate";
  }
  return "?";
}

std::string_view name(PrefilterKind kind) noexcept {
  switch (kind) {
    case PrefilterKind::none: return "none";
    case PrefilterKind::xsobel: return "xsobel";
    case PrefilterKind::box_difference: return "box_difference";
  }
  return "?";
}

std::string_view name(StereoError error) noexcept {
  switch (error) {
    case StereoError::bad_params: return "bad stereo parameters";
    case StereoError::bad_model: return "bad camera model";
    case StereoError::bad_range: return "bad disparity range";
    case StereoError::bad_mask: return "bad fixed mask";
    case StereoError::bad_image: return "bad image";
    case StereoError::size_mismatch: return "image size mismatch";
  }
  return "?";
}

bool avx2_available() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

StereoParams StereoParams::from(const platform::ParamSet& params) {
  StereoParams s;
  const auto count = [&](const char* n) { return static_cast<int>(params.get(n)); };
  const auto flag = [&](const char* n) { return params.get(n) != 0.0; };
  s.downsample = count("nav.stereo_downsample");
  s.rectify = flag("nav.stereo_rectify");
  s.gamma = params.get("nav.stereo_gamma");
  s.brightness_match = flag("nav.stereo_brightness_match");
  switch (count("nav.stereo_prefilter")) {
    case 0: s.prefilter = PrefilterKind::none; break;
    case 2: s.prefilter = PrefilterKind::box_difference; break;
    default: s.prefilter = PrefilterKind::xsobel; break;
  }
  s.prefilter_size = count("nav.stereo_prefilter_size");
  s.prefilter_cap = count("nav.stereo_prefilter_cap");
  s.window = count("nav.stereo_window");
  s.subpixel = flag("nav.stereo_subpixel");
  s.enable(StereoFilter::border, flag("nav.stereo_filter_border"));
  s.enable(StereoFilter::fixed_mask, flag("nav.stereo_filter_fixed_mask"));
  s.enable(StereoFilter::range_edge, flag("nav.stereo_filter_range_edge"));
  s.enable(StereoFilter::flat, flag("nav.stereo_filter_flat"));
  s.enable(StereoFilter::ambiguity, flag("nav.stereo_filter_ambiguity"));
  s.uniqueness_pct = params.get("nav.stereo_uniqueness_pct");
  s.enable(StereoFilter::curvature, flag("nav.stereo_filter_curvature"));
  s.min_curvature = count("nav.stereo_min_curvature");
  s.enable(StereoFilter::lrlos, flag("nav.stereo_filter_lrlos"));
  s.lrlos_tolerance_px = count("nav.stereo_lrlos_tolerance_px");
  s.enable(StereoFilter::overhang, flag("nav.stereo_filter_overhang"));
  s.overhang_fraction = params.get("nav.stereo_overhang_fraction");
  s.overhang_support_px = count("nav.stereo_overhang_support_px");
  s.enable(StereoFilter::blob, flag("nav.stereo_filter_blob"));
  s.blob_min_px = count("nav.stereo_blob_min_px");
  s.blob_step_px = params.get("nav.stereo_blob_step_px");
  s.enable(StereoFilter::moving_mask, flag("nav.stereo_filter_moving_mask"));
  s.min_range_m = params.get("nav.stereo_min_range_m");
  s.max_range_m = params.get("nav.stereo_max_range_m");
  return s;
}

// ---- the pipeline state ----------------------------------------------------------------------

struct StereoPipeline::State {
  StereoParams params;
  SimdPath simd = SimdPath::baseline;
  const detail::RowLoops* loops = &detail::row_loops(false);  // the loops of `simd`
  std::optional<StereoCameras> cameras;         // as given (input resolution)
  std::optional<platform::LinearPair> pair;     // what is correlated in (with cameras)
  std::optional<platform::RemapTable> remap_left, remap_right;
  GrayImage fixed_mask_input;                   // as given, input frame after downsampling
  std::vector<std::uint8_t> fixed_mask;         // correlated frame, 1 = vehicle
  std::optional<DisparityRange> range_request;  // explicit range, else from the search range
  DisparityRange range;
  std::array<platform::WheelSweptVolume, platform::kWheelCount> wheels{};
  int input_width = 0, input_height = 0;        // fixed by the models, else by the first run

  // Per-size derived data (rebuilt when the correlated size changes).
  int width = 0, height = 0;
  std::vector<std::uint8_t> left_sourced, right_sourced;  // rectified pixel has data
  std::vector<std::uint8_t> left_window_ok, right_window_ok;
  std::vector<std::uint8_t> static_border;      // 1: border whatever the images say

  // Work buffers.
  GrayImage down_left, down_right, pre_left, pre_right;
  std::vector<std::uint16_t> acc;
  std::vector<std::int16_t> sobel_row;
  std::vector<std::int32_t> pad, col3, coln, box_prefix, integral;
  std::vector<std::uint8_t> mirror;
  std::vector<std::uint16_t> column_sums, cost_scratch, lane_masks, best_index, best_cost, cost_minus,
      cost_plus, ambiguous, right_cost, right_index, right_scratch;
  std::vector<detail::VectorBlock> vectors;
  struct BlobRun {
    std::int32_t x0, x1;  // pixels [x0, x1) of a row, linked left to right
  };
  std::vector<BlobRun> runs;                    // blob: every row's runs, row after row
  std::vector<std::size_t> row_runs;            // runs of row y: [row_runs[y], row_runs[y + 1])
  std::vector<std::int32_t> parent, region_size;  // per run: union-find parent, region size
  std::vector<std::uint8_t> link_left, link_up;
  std::vector<float> support;                   // overhang: per column, the last kept disparities
  std::vector<float> support_row;
  std::vector<std::int32_t> refine, numerator, denominator, integer_d;  // per row of the correlator
  std::vector<std::uint16_t> right_j;
  std::vector<std::uint8_t> right_ok;
  std::vector<std::uint32_t> push_mask;

  tl::expected<void, StereoFailure> set_up_cameras(const StereoCameras& cams);
  tl::expected<void, StereoFailure> set_fixed_mask(GrayImage mask);
  tl::expected<void, StereoFailure> prepare(int w, int h);
  void sourced_masks();
  // Whether a pixel whose disparity search the left image edge cuts short is searched over the
  // disparities that fit (a minimum at the cut is a range edge) rather than removed as border:
  // only with the left–right check, whose right-eye search is whole, to confirm the match.
  [[nodiscard]] bool searches_cut_short() const noexcept { return params.enabled(StereoFilter::lrlos); }
  void border_mask();
  tl::expected<void, StereoFailure> rectified_fixed_mask();
  [[nodiscard]] tl::expected<void, StereoFailure> check_inputs(GrayView left, GrayView right) const;
  tl::expected<void, StereoFailure> downsample_and_rectify(GrayView left, GrayView right, GrayImage& rl,
                                                           GrayImage& rr, StageTimer& timer);
  void photometric(GrayImage& rl, GrayImage& rr);
  void prefilter(const GrayImage& rl, const GrayImage& rr);
  tl::expected<void, StereoFailure> run(GrayView left, GrayView right, StereoResult& out, StageTimes* times);
  detail::CorrelatorRow correlator_setup(int d_count, int lanes);
  void finish_row(StereoResult& out, detail::ClassifyRow& in, int y);
  void correlate(StereoResult& out);
  void overhang(StereoResult& out);
  void label_row(const float* d, int y);
  void unite_with_row_above(int y);
  void blob(StereoResult& out);
  void triangulate(StereoResult& out);
};

StereoPipeline::StereoPipeline(std::unique_ptr<State> state) noexcept : state_(std::move(state)) {}
StereoPipeline::StereoPipeline(StereoPipeline&&) noexcept = default;
StereoPipeline& StereoPipeline::operator=(StereoPipeline&&) noexcept = default;
StereoPipeline::~StereoPipeline() = default;

const StereoParams& StereoPipeline::params() const noexcept { return state_->params; }
DisparityRange StereoPipeline::disparities() const noexcept { return state_->range; }
const std::optional<platform::LinearPair>& StereoPipeline::linear_pair() const noexcept { return state_->pair; }
SimdPath StereoPipeline::simd_path() const noexcept { return state_->simd; }

namespace {

tl::expected<SimdPath, StereoFailure> resolve_simd(SimdPath requested) {
  switch (requested) {
    case SimdPath::automatic: return avx2_available() ? SimdPath::avx2 : SimdPath::baseline;
    case SimdPath::baseline: return SimdPath::baseline;
    case SimdPath::avx2:
      if (!avx2_available()) return failure(StereoError::bad_params, "the AVX2 kernel needs an AVX2 CPU");
      return SimdPath::avx2;
  }
  return failure(StereoError::bad_params, "unknown SIMD path");
}

tl::expected<void, StereoFailure> check_models(const StereoCameras& cams) {
  for (const auto* m : {&cams.left, &cams.right}) {
    if (auto ok = platform::validate(*m); !ok) {
      return failure(StereoError::bad_model, std::string(m == &cams.left ? "left" : "right") +
                                                 " camera model: " + std::string(platform::name(ok.error())));
    }
  }
  if (cams.left.width_px != cams.right.width_px || cams.left.height_px != cams.right.height_px) {
    return failure(StereoError::bad_model, "the two camera models describe images of different sizes");
  }
  if (cams.left.width_px > kMaxInputSide || cams.left.height_px > kMaxInputSide) {
    return failure(StereoError::bad_model, "camera models larger than 16384 px are not supported");
  }
  return {};
}

tl::expected<DisparityRange, StereoFailure> checked_range(DisparityRange d, bool cameras) {
  if (d.min_px < 0 || d.max_px < d.min_px) {
    return failure(StereoError::bad_range, "disparity range [" + std::to_string(d.min_px) + ", " +
                                               std::to_string(d.max_px) + "] is empty or negative");
  }
  if (cameras && d.min_px < 1) {
    return failure(StereoError::bad_range, "with camera models the least disparity must be >= 1 (0 is infinitely far)");
  }
  return d;
}

// The disparities of the search range [min_range_m, max_range_m] for a pair.
tl::expected<DisparityRange, StereoFailure> search_range(const platform::LinearPair& pair, const StereoParams& p) {
  const double fb = pair.focal_px * pair.baseline_m;
  const double dmax = std::ceil(fb / p.min_range_m);
  const double dmin = std::floor(fb / p.max_range_m);
  if (!(dmax < 1e6)) return failure(StereoError::bad_range, "the search range gives absurd disparities");
  return DisparityRange{std::max(1, static_cast<int>(dmin)), std::max(1, static_cast<int>(dmax))};
}

}  // namespace

// The models at the processed resolution, the pair that is correlated in (linearized and
// rectified through remap tables, or already aligned), and the disparities of the search range
// unless a range was given.
tl::expected<void, StereoFailure> StereoPipeline::State::set_up_cameras(const StereoCameras& cams) {
  if (auto ok = check_models(cams); !ok) return ok;
  const int k = params.downsample;
  input_width = cams.left.width_px;
  input_height = cams.left.height_px;
  const auto l = platform::downsample(cams.left, k);
  const auto r = platform::downsample(cams.right, k);
  if (!l || !r) return failure(StereoError::bad_model, "the models cannot be downsampled by " + std::to_string(k));
  if (params.rectify) {
    const auto linear = platform::linearize_pair(*l, *r);
    if (!linear) {
      return failure(StereoError::bad_model, "cannot linearize the pair: " + std::string(platform::name(linear.error())));
    }
    auto tl = platform::RemapTable::build(*l, linear->left, linear->width_px, linear->height_px);
    auto tr = platform::RemapTable::build(*r, linear->right, linear->width_px, linear->height_px);
    if (!tl || !tr) {
      return failure(StereoError::bad_model, "cannot build the rectification tables: " +
                                                 std::string(platform::name(tl ? tr.error() : tl.error())));
    }
    pair = *linear;
    remap_left = *std::move(tl);
    remap_right = *std::move(tr);
  } else {
    auto aligned = aligned_pair(StereoCameras{*l, *r});
    if (!aligned) return tl::unexpected(aligned.error());
    pair = *aligned;
  }
  cameras = cams;
  if (range_request) return {};
  auto searched = search_range(*pair, params);
  if (!searched) return tl::unexpected(searched.error());
  range = *searched;
  return {};
}

tl::expected<void, StereoFailure> StereoPipeline::State::set_fixed_mask(GrayImage mask) {
  if (mask.empty()) return {};
  if (input_width > 0) {
    const int w = input_width / params.downsample;
    const int h = input_height / params.downsample;
    if (mask.width() != w || mask.height() != h) {
      return failure(StereoError::bad_mask, "the fixed mask is " + size_text(mask.width(), mask.height()) +
                                                " but the downsampled left image is " + size_text(w, h));
    }
  }
  fixed_mask_input = std::move(mask);
  return {};
}

tl::expected<StereoPipeline, StereoFailure> StereoPipeline::create(const StereoParams& params,
                                                                   StereoSetup setup) {
  if (auto ok = validate_params(params); !ok) return tl::unexpected(ok.error());
  auto st = std::make_unique<State>();
  st->params = params;
  const auto simd = resolve_simd(params.simd);
  if (!simd) return tl::unexpected(simd.error());
  st->simd = *simd;
  st->loops = &detail::row_loops(*simd == SimdPath::avx2);
  st->range_request = setup.disparities;
  st->wheels = platform::moving_vehicle_volumes(params.moving_mask_margin_m);
  if (setup.disparities) {
    const auto d = checked_range(*setup.disparities, setup.cameras.has_value());
    if (!d) return tl::unexpected(d.error());
    st->range = *d;
  } else if (!setup.cameras) {
    return failure(StereoError::bad_range, "without camera models a disparity range must be given");
  }
  if (setup.cameras) {
    if (auto ok = st->set_up_cameras(*setup.cameras); !ok) return tl::unexpected(ok.error());
  }
  if (auto ok = st->set_fixed_mask(std::move(setup.fixed_mask)); !ok) return tl::unexpected(ok.error());
  return StereoPipeline(std::move(st));
}

tl::expected<StereoResult, StereoFailure> StereoPipeline::run(GrayView left, GrayView right, StageTimes* times) {
  StereoResult out;
  if (auto ok = state_->run(left, right, out, times); !ok) return tl::unexpected(ok.error());
  return out;
}

tl::expected<void, StereoFailure> StereoPipeline::run(GrayView left, GrayView right, StereoResult& out,
                                                      StageTimes* times) {
  return state_->run(left, right, out, times);
}

// Derived data for a correlated size w × h: sourced masks, window masks, the static border and
// the rectified fixed mask. Cheap next to a run, and only redone when the size changes.
tl::expected<void, StereoFailure> StereoPipeline::State::prepare(int w, int h) {
  if (w == width && h == height && !static_border.empty()) return {};
  width = w;
  height = h;
  const int r = params.window / 2;
  sourced_masks();
  window_ok(left_sourced, w, h, r, left_window_ok, integral);
  window_ok(right_sourced, w, h, r, right_window_ok, integral);
  border_mask();
  return rectified_fixed_mask();
}

// Which rectified pixels have a source pixel in each eye (all of them without rectification).
void StereoPipeline::State::sourced_masks() {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  left_sourced.assign(n, 1);
  right_sourced.assign(n, 1);
  if (!remap_left || !remap_right) return;
  std::size_t i = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x, ++i) {
      left_sourced[i] = remap_left->has_source(x, y) ? 1 : 0;
      right_sourced[i] = remap_right->has_source(x, y) ? 1 : 0;
    }
  }
}

// The static border: the window off the image (or no disparity of the range fits: x < r + d_min),
// or a window over unsourced pixels; and, without LRLOS, a search the left image edge cuts short.
// With LRLOS such a search runs over the disparities that fit (searches_cut_short).
void StereoPipeline::State::border_mask() {
  const int r = params.window / 2;
  static_border.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  std::size_t i = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x, ++i) {
      const bool off = y < r || y >= height - r || x < r + range.min_px || x >= width - r;
      const bool cut_short = !searches_cut_short() && static_cast<long long>(x) - r - range.max_px < 0;
      static_border[i] = (off || cut_short || left_window_ok[i] == 0) ? 1 : 0;
    }
  }
}

// The fixed mask in the correlated frame (through the left remap table when rectifying).
tl::expected<void, StereoFailure> StereoPipeline::State::rectified_fixed_mask() {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  fixed_mask.assign(n, 0);
  if (fixed_mask_input.empty()) return {};
  const std::uint8_t* source = fixed_mask_input.data();
  GrayImage rect;
  if (remap_left) {
    if (!remap_left->apply(fixed_mask_input.view(), rect, 0)) {
      return failure(StereoError::bad_mask, "the fixed mask does not match the left camera");
    }
    source = rect.data();
  } else if (fixed_mask_input.width() != width || fixed_mask_input.height() != height) {
    return failure(StereoError::bad_mask, "the fixed mask is " +
                                              size_text(fixed_mask_input.width(), fixed_mask_input.height()) +
                                              " but the correlated image is " + size_text(width, height));
  }
  for (std::size_t i = 0; i < n; ++i) fixed_mask[i] = source[i] != 0 ? 1 : 0;
  return {};
}

// The checks a run makes before it touches a pixel.
tl::expected<void, StereoFailure> StereoPipeline::State::check_inputs(GrayView left, GrayView right) const {
  if (!left.valid() || !right.valid()) {
    return failure(StereoError::bad_image, std::string(left.valid() ? "right" : "left") + " image is empty");
  }
  if (left.width != right.width || left.height != right.height) {
    return failure(StereoError::size_mismatch, "left image is " + size_text(left.width, left.height) +
                                                   " but right image is " + size_text(right.width, right.height));
  }
  if (left.width > kMaxInputSide || left.height > kMaxInputSide) {
    return failure(StereoError::size_mismatch, "images larger than 16384 px are not supported");
  }
  if (cameras && (left.width != input_width || left.height != input_height)) {
    return failure(StereoError::size_mismatch, "the images are " + size_text(left.width, left.height) +
                                                   " but the camera models are " + size_text(input_width, input_height));
  }
  const int k = params.downsample;
  if (left.width / k < 1 || left.height / k < 1) {
    return failure(StereoError::size_mismatch, "a " + size_text(left.width, left.height) +
                                                   " image cannot be downsampled by " + std::to_string(k));
  }
  if (!cameras && !fixed_mask_input.empty() &&
      (fixed_mask_input.width() != left.width / k || fixed_mask_input.height() != left.height / k)) {
    return failure(StereoError::bad_mask, "the fixed mask is " + size_text(fixed_mask_input.width(), fixed_mask_input.height()) +
                                              " but the downsampled image is " + size_text(left.width / k, left.height / k));
  }
  return {};
}

// Stages 1 and 2: downsampling into down_*, rectification into rl/rr.
tl::expected<void, StereoFailure> StereoPipeline::State::downsample_and_rectify(GrayView left, GrayView right,
                                                                                GrayImage& rl, GrayImage& rr,
                                                                                StageTimer& timer) {
  const int k = params.downsample;
  if (k > 1) {
    box_downsample(left, k, down_left, acc);
    box_downsample(right, k, down_right, acc);
  } else {
    copy_view(left, down_left);
    copy_view(right, down_right);
  }
  timer.lap(StereoStage::downsample);
  if (remap_left && remap_right) {
    if (!remap_left->apply(down_left.view(), rl) || !remap_right->apply(down_right.view(), rr)) {
      return failure(StereoError::size_mismatch, "the downsampled images do not match the rectification tables");
    }
  } else {
    std::swap(rl, down_left);
    std::swap(rr, down_right);
  }
  timer.lap(StereoStage::rectify);
  return {};
}

// Stage 3: gamma on both eyes, then the right eye's mean and spread to the left's.
void StereoPipeline::State::photometric(GrayImage& rl, GrayImage& rr) {
  std::array<std::uint8_t, 256> lut_left{};
  for (std::size_t v = 0; v < 256; ++v) {
    const double g = params.gamma == 1.0 ? static_cast<double>(v)
                                         : 255.0 * std::pow(static_cast<double>(v) / 255.0, params.gamma);
    lut_left[v] = static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L));
  }
  std::array<std::uint8_t, 256> lut_right = lut_left;
  std::array<std::uint32_t, 256> hl{};
  std::array<std::uint32_t, 256> hr{};
  const bool masked = remap_left.has_value();
  histogram(rl, masked ? &left_sourced : nullptr, hl);
  histogram(rr, masked ? &right_sourced : nullptr, hr);
  const Moments ml = moments(hl, lut_left);
  const Moments mr = moments(hr, lut_left);
  if (params.brightness_match) {
    const double gain = mr.sd > 0.5 && ml.sd > 0.5 ? ml.sd / mr.sd : 1.0;
    for (std::size_t v = 0; v < 256; ++v) {
      const double m = (static_cast<double>(lut_left[v]) - mr.mean) * gain + ml.mean;
      lut_right[v] = static_cast<std::uint8_t>(std::clamp(std::lround(m), 0L, 255L));
    }
  }
  apply_lut(rl, lut_left);
  apply_lut(rr, lut_right);
  if (!masked) return;
  // Unsourced pixels to the mean: no false edges for the prefilter.
  const auto fill = static_cast<std::uint8_t>(std::clamp(std::lround(ml.mean), 0L, 255L));
  const std::size_t n = rl.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (left_sourced[i] == 0) rl.data()[i] = fill;
    if (right_sourced[i] == 0) rr.data()[i] = fill;
  }
}

// Stage 4: the band-pass prefilter into pre_left/pre_right.
void StereoPipeline::State::prefilter(const GrayImage& rl, const GrayImage& rr) {
  switch (params.prefilter) {
    case PrefilterKind::none:
      pre_left = rl;
      pre_right = rr;
      return;
    case PrefilterKind::xsobel:
      prefilter_xsobel(rl, params.prefilter_cap, pre_left, sobel_row);
      prefilter_xsobel(rr, params.prefilter_cap, pre_right, sobel_row);
      return;
    case PrefilterKind::box_difference:
      prefilter_box_difference(*loops, rl, params.prefilter_size, params.prefilter_cap, pre_left, pad, col3, coln,
                               box_prefix);
      prefilter_box_difference(*loops, rr, params.prefilter_size, params.prefilter_cap, pre_right, pad, col3, coln,
                               box_prefix);
      return;
  }
}

namespace {

// Every pixel has exactly one reason: what each filter removed is the count of its reason.
void count_reasons(StereoResult& out) {
  std::array<int, kPixelReasonCount> counts{};
  const auto* reasons = reinterpret_cast<const std::uint8_t*>(out.reason.data());  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
  const std::size_t n = out.reason.size();
  for (std::size_t reason = 0; reason < kPixelReasonCount; ++reason) {
    const auto code = static_cast<std::uint8_t>(reason);
    unsigned c = 0;
    for (std::size_t i = 0; i < n; ++i) c += reasons[i] == code ? 1U : 0U;  // vectorises
    counts[reason] = static_cast<int>(c);
  }
  out.valid_count = counts[0];
  for (std::size_t f = 0; f < kStereoFilterCount; ++f) out.removed[f] = counts[f + 1];
}

}  // namespace

tl::expected<void, StereoFailure> StereoPipeline::State::run(GrayView left, GrayView right, StereoResult& out,
                                                             StageTimes* times) {
  if (auto ok = check_inputs(left, right); !ok) return ok;
  StageTimer timer(times);
  GrayImage& rl = out.rectified_left;
  GrayImage& rr = out.rectified_right;
  if (auto ok = downsample_and_rectify(left, right, rl, rr, timer); !ok) return ok;
  const int w = rl.width();
  const int h = rl.height();
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const int d_count_eff = std::max(0, std::min(range.max_px, w - 1) - range.min_px + 1);
  if (d_count_eff > detail::kMaxDisparityLanes) {
    return failure(StereoError::bad_range, "the search covers " + std::to_string(d_count_eff) +
                                               " disparities on this image (at most " +
                                               std::to_string(detail::kMaxDisparityLanes) + ")");
  }
  if (auto ok = prepare(w, h); !ok) return ok;
  photometric(rl, rr);
  timer.lap(StereoStage::photometric);
  prefilter(rl, rr);
  timer.lap(StereoStage::prefilter);
  // 5. correlate (+ the per-pixel filters), then the region filters and the points.
  out.width = w;
  out.height = h;
  out.range = range;
  out.removed.fill(0);
  out.disparity.assign(n, kNaN);
  out.reason.assign(n, PixelReason::border);
  correlate(out);
  timer.lap(StereoStage::correlate);
  if (params.enabled(StereoFilter::overhang)) overhang(out);
  timer.lap(StereoStage::overhang);
  if (params.enabled(StereoFilter::blob)) blob(out);
  timer.lap(StereoStage::blob);
  triangulate(out);
  timer.lap(StereoStage::triangulate);
  count_reasons(out);
  return {};
}

// The correlator's arguments for this image, its buffers sized (the kernel fills them row by
// row) and the right image mirrored per row, padded so every lane's load stays inside the row.
detail::CorrelatorRow StereoPipeline::State::correlator_setup(int d_count, int lanes) {
  const int w = width;
  const int h = height;
  const int r = params.window / 2;
  const int d_min = range.min_px;
  const auto ul = static_cast<std::size_t>(lanes);
  const auto uw = static_cast<std::size_t>(w);
  const int mirror_stride = (w + d_min + lanes + 2 * detail::kCorrelatorLaneMultiple + 15) / 16 * 16;
  mirror.assign(static_cast<std::size_t>(mirror_stride) * static_cast<std::size_t>(h), 0);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = pre_right.row(y);
    std::uint8_t* dst = mirror.data() + static_cast<std::ptrdiff_t>(y) * mirror_stride;
    for (int k = 0; k < w; ++k) dst[k] = src[w - 1 - k];
  }
  column_sums.assign(uw * ul, 0);
  cost_scratch.assign(ul, 0);
  lane_masks.assign((ul + 1) * ul, 0);
  for (auto* v : {&best_index, &best_cost, &cost_minus, &cost_plus, &ambiguous}) v->assign(uw, 0);
  right_cost.assign(uw, kNoCost);
  right_index.assign(uw, 0);
  right_scratch.assign(2 * ul, 0);
  vectors.assign(3 * ul * sizeof(std::uint16_t) / sizeof(detail::VectorBlock), detail::VectorBlock{});
  detail::CorrelatorRow row;
  row.left = pre_left.data();
  row.right_mirror = mirror.data();
  row.mirror_stride = mirror_stride;
  row.width = w;
  row.height = h;
  row.radius = r;
  row.d_min = d_min;
  row.d_count = d_count;
  row.lanes = lanes;
  // With the border filter on, pixels whose search the image edge cuts short are border anyway.
  // Every pixel whose window is on the image is searched, as far as the left image edge allows
  // (x − r − d ≥ 0): a minimum where the edge cuts the search short is a range edge, and the
  // right eye, whose search is whole, must point back (LRLOS). Without LRLOS, a search the edge
  // cuts short is border (border_mask), unless the border filter is off.
  row.analyse_from = searches_cut_short() || !params.enabled(StereoFilter::border) ? r + d_min : r + range.max_px;
  row.right_eye = params.enabled(StereoFilter::lrlos);
  row.uniqueness_q8 =
      params.enabled(StereoFilter::ambiguity) ? static_cast<int>(std::lround(params.uniqueness_pct * 2.56)) : -1;
  row.column_sums = column_sums.data();
  row.cost_scratch = cost_scratch.data();
  row.vectors = vectors.data();
  row.lane_masks = lane_masks.data();
  row.best_index = best_index.data();
  row.best_cost = best_cost.data();
  row.cost_minus = cost_minus.data();
  row.cost_plus = cost_plus.data();
  row.ambiguous = ambiguous.data();
  row.right_cost = right_cost.data();
  row.right_index = right_index.data();
  row.right_scratch = right_scratch.data();
  detail::build_lane_masks(row);
  for (auto* v : {&refine, &numerator, &denominator, &integer_d}) v->assign(uw, 0);
  right_j.assign(uw, 0);
  right_ok.assign(uw, 1);
  return row;
}

// One correlated row y (pixels [in.x_from, in.x_to)) into reasons and disparities.
void StereoPipeline::State::finish_row(StereoResult& out, detail::ClassifyRow& in, int y) {
  const std::size_t base = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
  const bool check_right_window = in.border_on && remap_right.has_value();
  // 1. The right eye's verdicts at x − d (gathers: the one scalar loop).
  for (std::size_t x = in.x_from; x < in.x_to; ++x) {
    const unsigned j = best_index[x];
    const std::size_t d = j == 0xFFFF ? 0U : static_cast<std::size_t>(in.d_min) + j;
    right_j[x] = right_index[x - d];
    right_ok[x] = check_right_window ? right_window_ok[base + x - d] : std::uint8_t{1};
  }
  // 2. Every filter's verdict as a bit, in filter order; the first set bit names the reason.
  //    3. The disparities: d + clamp(δ, ±½) where refinable, NaN where rejected.
  in.static_border = static_border.data() + base;
  in.fixed_mask = fixed_mask.data() + base;
  in.why = reinterpret_cast<std::uint8_t*>(out.reason.data()) + base;  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
  in.disparity = out.disparity.data() + base;
  loops->classify(in);
}

void StereoPipeline::State::correlate(StereoResult& out) {
  const int w = width;
  const int h = height;
  const int r = params.window / 2;
  const int d_min = range.min_px;
  const int d_count = std::min(range.max_px, w - 1) - d_min + 1;
  // Every pixel starts as border (run() counts the reasons at the end): those the correlator
  // never reaches stay border whether or not the filter is on (there is no disparity to keep),
  // the rest of the static border only with it.
  if (d_count <= 0 || w < 2 * r + 1 + d_min || h < 2 * r + 1) return;
  constexpr int kMultiple = detail::kCorrelatorLaneMultiple;
  const int lanes = (d_count + kMultiple - 1) / kMultiple * kMultiple;
  detail::CorrelatorRow row = correlator_setup(d_count, lanes);
  // Each filter's verdict is a bit, in filter order; the lowest set bit names the reason. Bits
  // of disabled filters are masked off, so the per-pixel work has no data-dependent branch.
  static_assert(index(StereoFilter::border) == 0 && index(StereoFilter::lrlos) == 6,
                "the per-pixel filters are the first seven, border first (stereo_rows.inc)");
  unsigned enabled_bits = 0;
  for (const StereoFilter f : {StereoFilter::border, StereoFilter::fixed_mask, StereoFilter::range_edge,
                               StereoFilter::flat, StereoFilter::ambiguity, StereoFilter::curvature,
                               StereoFilter::lrlos}) {
    if (params.enabled(f)) enabled_bits |= 1U << index(f);
  }
  detail::ClassifyRow in;
  in.x_from = static_cast<std::size_t>(std::max(r + d_min, row.analyse_from));
  in.x_to = static_cast<std::size_t>(w - r);
  in.d_min = d_min;
  in.last = d_count - 1;
  in.radius = r;
  in.min_curv = params.min_curvature;
  in.tol = params.lrlos_tolerance_px;
  in.enabled_bits = enabled_bits;
  in.border_on = params.enabled(StereoFilter::border);
  in.subpixel = params.subpixel;
  in.best_index = best_index.data();
  in.best_cost = best_cost.data();
  in.cost_minus = cost_minus.data();
  in.cost_plus = cost_plus.data();
  in.ambiguous = ambiguous.data();
  in.right_j = right_j.data();
  in.right_ok = right_ok.data();
  in.refine = refine.data();
  in.numerator = numerator.data();
  in.denominator = denominator.data();
  in.integer_d = integer_d.data();
  for (int y = r; y < h - r; ++y) {
    row.y = y;
    row.first = y == r;
    loops->correlate(row);
    finish_row(out, in, y);
  }
}

namespace {

}  // namespace

// Bottom-up, all columns at once: a pixel whose disparity exceeds every one of the nearest
// overhang_support_px kept disparities below it in its column by the overhang fraction
// (range r < (1 − f)·r_ref, with r ∝ 1/d) looms back toward the cameras and is removed; a kept
// pixel pushes its disparity into its column's support (a shift register, −1 = empty).
void StereoPipeline::State::overhang(StereoResult& out) {
  const auto uw = static_cast<std::size_t>(width);
  const auto k = static_cast<std::size_t>(params.overhang_support_px);
  support.assign(uw * k, -1.0F);
  support_row.resize(uw);
  push_mask.resize(uw);
  detail::OverhangRow row;
  row.support = support.data();
  row.support_row = support_row.data();
  row.push = push_mask.data();
  row.k = k;
  row.width = uw;
  row.factor = static_cast<float>(1.0 / (1.0 - params.overhang_fraction));
  for (int y = height - 1; y >= 0; --y) {
    const std::size_t base = static_cast<std::size_t>(y) * uw;
    row.disparity = out.disparity.data() + base;
    if (loops->overhang(row)) {
      for (std::size_t x = 0; x < uw; ++x) {
        if (std::isnan(row.disparity[x]) && out.reason[base + x] == PixelReason::valid) {
          out.reason[base + x] = PixelReason::overhang;
        }
      }
    }
  }
}

// The runs of linked pixels of row y (each a new region, parent = itself), then united with the
// runs above them they link to (parents always point to smaller labels). A run is its own label.
void StereoPipeline::State::label_row(const float* d, int y) {
  const auto uw = static_cast<std::int32_t>(width);
  for (std::int32_t x = 0; x < uw;) {
    if (std::isnan(d[x])) {
      ++x;
      continue;
    }
    const std::int32_t x0 = x++;
    while (x < uw && link_left[static_cast<std::size_t>(x)] != 0) ++x;
    runs.push_back(BlobRun{x0, x});
    parent.push_back(static_cast<std::int32_t>(parent.size()));
  }
  row_runs[static_cast<std::size_t>(y) + 1] = runs.size();
  if (y > 0) unite_with_row_above(y);
}

// The runs of row y united with the overlapping runs of row y − 1 (both sorted by x) where some
// pixel of the overlap links up.
void StereoPipeline::State::unite_with_row_above(int y) {
  const auto root = [&](std::int32_t l) {
    while (parent[static_cast<std::size_t>(l)] != l) l = parent[static_cast<std::size_t>(l)];
    return l;
  };
  const std::size_t first = row_runs[static_cast<std::size_t>(y)];
  std::size_t a = row_runs[static_cast<std::size_t>(y) - 1];
  const std::size_t a_end = first;
  for (std::size_t c = first; c < runs.size() && a < a_end; ++c) {
    const BlobRun cur = runs[c];
    while (a < a_end && runs[a].x1 <= cur.x0) ++a;
    for (std::size_t k = a; k < a_end && runs[k].x0 < cur.x1; ++k) {
      const std::int32_t lo = std::max(cur.x0, runs[k].x0);
      const std::int32_t hi = std::min(cur.x1, runs[k].x1);
      const auto* up = link_up.data();
      if (std::none_of(up + lo, up + hi, [](std::uint8_t l) { return l != 0; })) continue;
      const std::int32_t ra = root(static_cast<std::int32_t>(c));
      const std::int32_t rb = root(static_cast<std::int32_t>(k));
      if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    }
  }
}

// Connected regions of valid pixels (4-neighbours whose disparities differ by ≤ blob_step_px);
// regions smaller than blob_min_px are removed. Per row, the horizontal and vertical links are
// computed first (loops that vectorise); then each run of linked pixels becomes a region of its
// own, united with the runs above it that it links to through an equivalence table whose parents
// always point to smaller labels, and one pass resolves every run to its root. Which pixels are
// removed depends on the connectivity alone, not on the order of the labels.
void StereoPipeline::State::blob(StereoResult& out) {
  const auto uw = static_cast<std::size_t>(width);
  runs.clear();
  parent.clear();
  row_runs.assign(static_cast<std::size_t>(height) + 1, 0);
  link_left.resize(uw);
  link_up.resize(uw);
  const auto step = static_cast<float>(params.blob_step_px);
  const float* disp = out.disparity.data();
  for (int y = 0; y < height; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * uw;
    loops->links(disp + base, y == 0 ? nullptr : disp + base - uw, uw, step, link_left.data(), link_up.data());
    label_row(disp + base, y);
  }
  // Parents point to smaller labels, so one ascending pass resolves every run to its root.
  for (std::int32_t& p : parent) p = parent[static_cast<std::size_t>(p)];
  region_size.assign(parent.size(), 0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    region_size[static_cast<std::size_t>(parent[i])] += runs[i].x1 - runs[i].x0;
  }
  for (int y = 0; y < height; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * uw;
    for (std::size_t i = row_runs[static_cast<std::size_t>(y)]; i < row_runs[static_cast<std::size_t>(y) + 1]; ++i) {
      if (region_size[static_cast<std::size_t>(parent[i])] >= params.blob_min_px) continue;
      const auto x0 = static_cast<std::ptrdiff_t>(base) + runs[i].x0;
      const auto x1 = static_cast<std::ptrdiff_t>(base) + runs[i].x1;
      std::fill(out.reason.begin() + x0, out.reason.begin() + x1, PixelReason::blob);
      std::fill(out.disparity.begin() + x0, out.disparity.begin() + x1, kNaN);
    }
  }
}

// Each valid disparity to a rover-frame point through the linearized left model, and the moving
// vehicle mask on the points.
void StereoPipeline::State::triangulate(StereoResult& out) {
  if (!pair) {
    out.xyz_R.clear();
    return;
  }
  const int w = width;
  const int h = height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  constexpr std::array<float, 3> kNone{kNaN, kNaN, kNaN};
  out.xyz_R.assign(n, kNone);
  const platform::Cahv& m = pair->left;
  const double f = pair->focal_px;
  const double hc = m.h.dot(m.a);
  const double vc = m.v.dot(m.a);
  // The ray of pixel (x, y) with unit depth along A: A + (x − hc)/f·H' + (y − vc)/f·V', and
  // H − hc·A = f·H', so the per-pixel steps are (H − hc·A)/f².
  const math::Vec3 h_step = (m.h - hc * m.a) / (f * f);
  const math::Vec3 v_step = (m.v - vc * m.a) / (f * f);
  const double fb = f * pair->baseline_m;
  const bool mask_on = params.enabled(StereoFilter::moving_mask);
  // The box around all the wheels' volumes: a point outside it needs no cylinder test.
  math::Vec3 box_lo = math::Vec3::Constant(1e300);
  math::Vec3 box_hi = math::Vec3::Constant(-1e300);
  for (const platform::WheelSweptVolume& v : wheels) {
    box_lo = box_lo.cwiseMin(math::Vec3{v.x_m - v.radius_m, v.y_m - v.radius_m, v.z_min_m});
    box_hi = box_hi.cwiseMax(math::Vec3{v.x_m + v.radius_m, v.y_m + v.radius_m, v.z_max_m});
  }
  for (int y = 0; y < h; ++y) {
    const math::Vec3 row_dir = m.a + (static_cast<double>(y) - vc) * v_step;
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      if (out.reason[i] != PixelReason::valid) continue;
      const auto d = static_cast<double>(out.disparity[i]);
      const double z = fb / d;
      const math::Vec3 p = m.c + z * (row_dir + (static_cast<double>(x) - hc) * h_step);
      const bool near_wheels = (p.array() >= box_lo.array()).all() && (p.array() <= box_hi.array()).all();
      if (mask_on && near_wheels) {
        bool inside = false;
        for (const platform::WheelSweptVolume& v : wheels) {
          const double dx = p.x() - v.x_m;
          const double dy = p.y() - v.y_m;
          inside = inside || (dx * dx + dy * dy <= v.radius_m * v.radius_m && p.z() >= v.z_min_m && p.z() <= v.z_max_m);
        }
        if (inside) {
          out.reason[i] = PixelReason::moving_mask;
          out.disparity[i] = kNaN;
          continue;
        }
      }
      out.xyz_R[i] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    }
  }
}

}  // namespace mer::autonomy
