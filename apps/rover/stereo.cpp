// stereo.cpp — `rover stereo LEFT RIGHT [--models L.json R.json] [--max-disp N] …`: the MER
// stereo pipeline (autonomy/stereo.hpp) on any 8-bit image pair. Writes disparity.pfm,
// disparity.png, reasons.png, rectified_left.png and, with camera models, points.ply into DIR
// (atomically: nothing half-written); prints the mean time of each stage over --repeat runs and
// the pixels each filter removed.
//
// Exit: 0 done; 2 bad input (one line naming the file or flag and the problem; nothing written);
// 1 internal error (e.g. the output directory cannot be written).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "mer/autonomy/opencv_image.hpp"
#include "mer/autonomy/stereo.hpp"
#include "mer/autonomy/stereo_files.hpp"
#include "mer/platform/camera_model_json.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/outputs.hpp"

namespace mer::rover {

namespace {

struct StereoArgs {
  std::vector<std::string> images;
  std::optional<std::string> left_model, right_model, mask;
  std::optional<long> max_disp, min_disp, window, repeat, downsample;
  std::optional<std::string> filters;
  std::optional<std::string> simd;
  std::string out_dir = "stereo-out";
  platform::Profile profile = platform::Profile::spirit;
  std::vector<std::pair<std::string, double>> params;
};

// One valued option (from "--flag value" or "--flag=value"); an error message or nothing.
std::optional<std::string> apply_option(const std::string& f, std::string_view value, StereoArgs& a) {
  const auto integer = [&](long min, std::optional<long>& into) -> std::optional<std::string> {
    const auto v = parse_whole(value);
    if (!v || *v < min) return f + " '" + std::string(value) + "' must be a whole number >= " + std::to_string(min);
    into = v;
    return std::nullopt;
  };
  if (f == "--max-disp") return integer(1, a.max_disp);
  if (f == "--min-disp") return integer(0, a.min_disp);
  if (f == "--window") return integer(3, a.window);
  if (f == "--repeat") return integer(1, a.repeat);
  if (f == "--downsample") return integer(1, a.downsample);
  if (f == "--filters") a.filters = std::string(value);
  if (f == "--mask") a.mask = std::string(value);
  if (f == "--simd") a.simd = std::string(value);
  if (f == "--out") {
    if (value.empty()) return std::string("--out needs a directory");
    a.out_dir = std::string(value);
  }
  if (f == "--profile") {
    const auto p = platform::parse_profile(value);
    if (!p) return "unknown profile '" + std::string(value) + "' (known: spirit, opportunity)";
    a.profile = *p;
  }
  if (f == "--param") {
    auto param = parse_param(value);
    if (!param) return "--param '" + std::string(value) + "' is not NAME=NUMBER";
    a.params.push_back(*std::move(param));
  }
  return std::nullopt;
}

// "--flag value" or "--flag=value"; --models takes two values.
std::optional<std::string> parse_args(Args args, StereoArgs& a) {
  static constexpr std::array<std::string_view, 11> kValued = {
      "--max-disp", "--min-disp", "--window", "--filters", "--repeat", "--out",
      "--profile",  "--param",    "--downsample", "--mask", "--simd"};
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (arg == "--models") {
      if (i + 2 >= args.size() || args[i + 1].starts_with("-") || args[i + 2].starts_with("-")) {
        return std::string("--models needs two files: L.json R.json");
      }
      a.left_model = std::string(args[i + 1]);
      a.right_model = std::string(args[i + 2]);
      i += 2;
      continue;
    }
    auto option = valued_option(args, i, kValued);
    if (!option) return option.error();
    if (!*option) {
      if (arg.starts_with("-")) return "unknown option '" + std::string(arg) + "' (see 'rover stereo --help')";
      a.images.emplace_back(arg);
      continue;
    }
    if (auto err = apply_option(std::string((*option)->flag), (*option)->value, a)) return err;
  }
  if (a.images.size() != 2) {
    return "needs exactly two images, LEFT and RIGHT (got " + std::to_string(a.images.size()) + ")";
  }
  return std::nullopt;
}

// The --filters list: names (see `rover stereo --help`), `all` or `none`.
std::optional<std::string> apply_filters(const std::string& list, autonomy::StereoParams& p) {
  if (list == "all") {
    for (const auto f : autonomy::kStereoFilters) p.enable(f, true);
    return std::nullopt;
  }
  for (const auto f : autonomy::kStereoFilters) p.enable(f, false);
  if (list == "none") return std::nullopt;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    const auto f = autonomy::parse_stereo_filter(item);
    if (!f) {
      std::string message = "--filters: unknown filter '" + item + "' (known: ";
      for (const auto g : autonomy::kStereoFilters) {
        message += autonomy::name(g);
        message += ", ";
      }
      message += "or all, none)";
      return message;
    }
    p.enable(*f, true);
    start = comma + 1;
  }
  return std::nullopt;
}

double ms(double seconds) { return 1e3 * seconds; }

std::string size_of(const platform::GrayImage& img) {
  return std::to_string(img.width()) + "x" + std::to_string(img.height());
}

// The pipeline's parameters: the profile, --param overrides, then the flags.
tl::expected<autonomy::StereoParams, std::string> stereo_params(const StereoArgs& a) {
  platform::ParamSet params = platform::ParamSet::for_profile(a.profile);
  for (const auto& [n, v] : a.params) {
    if (auto err = params.set(n, v)) return tl::unexpected("--param: " + err->message);
  }
  autonomy::StereoParams p = autonomy::StereoParams::from(params);
  const bool with_models = a.left_model.has_value();
  p.downsample = a.downsample ? static_cast<int>(*a.downsample) : (with_models ? p.downsample : 1);
  if (a.window) p.window = static_cast<int>(*a.window);
  if (a.filters) {
    if (auto err = apply_filters(*a.filters, p)) return tl::unexpected(*err);
  }
  if (!a.simd || *a.simd == "auto") return p;
  if (*a.simd == "baseline") {
    p.simd = autonomy::SimdPath::baseline;
  } else if (*a.simd == "avx2") {
    if (!autonomy::avx2_available()) return tl::unexpected(std::string("--simd avx2: this CPU has no AVX2"));
    p.simd = autonomy::SimdPath::avx2;
  } else {
    return tl::unexpected("--simd '" + *a.simd + "' must be auto, baseline or avx2");
  }
  return p;
}

struct Inputs {
  platform::GrayImage left, right;
  autonomy::StereoSetup setup;
};

// The images, models, search range and mask the flags name, each checked.
tl::expected<Inputs, std::string> load_inputs(const StereoArgs& a) {
  Inputs in;
  auto left = autonomy::read_gray_image(a.images[0]);
  if (!left) return tl::unexpected(left.error());
  auto right = autonomy::read_gray_image(a.images[1]);
  if (!right) return tl::unexpected(right.error());
  if (left->width() != right->width() || left->height() != right->height()) {
    return tl::unexpected(a.images[1] + ": is " + size_of(*right) + " but " + a.images[0] + " is " + size_of(*left));
  }
  const bool with_models = a.left_model.has_value();
  if (with_models) {
    auto lm = platform::load_camera_model(*a.left_model);
    if (!lm) return tl::unexpected(lm.error());
    auto rm = platform::load_camera_model(*a.right_model);
    if (!rm) return tl::unexpected(rm.error());
    if (lm->width_px != left->width() || lm->height_px != left->height()) {
      return tl::unexpected(*a.left_model + ": describes a " + std::to_string(lm->width_px) + "x" +
                            std::to_string(lm->height_px) + " image but " + a.images[0] + " is " + size_of(*left));
    }
    in.setup.cameras = autonomy::StereoCameras{*lm, *rm};
  }
  if (a.max_disp) {
    const long lo = a.min_disp.value_or(with_models ? 1 : 0);
    if (lo > *a.max_disp) {
      return tl::unexpected("--min-disp " + std::to_string(lo) + " is above --max-disp " + std::to_string(*a.max_disp));
    }
    in.setup.disparities = autonomy::DisparityRange{static_cast<int>(std::min(lo, 1L << 30)),
                                                    static_cast<int>(std::min(*a.max_disp, 1L << 30))};
  } else if (a.min_disp) {
    return tl::unexpected(std::string("--min-disp needs --max-disp"));
  } else if (!with_models) {
    in.setup.disparities = autonomy::DisparityRange{0, 64};
  }
  if (a.mask) {
    auto mask = autonomy::read_gray_image(*a.mask);
    if (!mask) return tl::unexpected(mask.error());
    in.setup.fixed_mask = *std::move(mask);
  }
  in.left = *std::move(left);
  in.right = *std::move(right);
  return in;
}

// Every output file, rendered in memory.
tl::expected<std::vector<sim::OutputFile>, std::string> render_outputs(const autonomy::StereoResult& result,
                                                                       bool with_points) {
  std::vector<sim::OutputFile> files;
  files.push_back({"disparity.pfm", autonomy::disparity_pfm(result)});
  auto png = autonomy::disparity_png16(result);
  auto reasons = autonomy::reasons_png(result);
  auto rectified = autonomy::gray_png(result.rectified_left.view());
  if (!png || !reasons || !rectified) return tl::unexpected(std::string("cannot encode the PNG outputs"));
  files.push_back({"disparity.png", *std::move(png)});
  files.push_back({"reasons.png", *std::move(reasons)});
  files.push_back({"rectified_left.png", *std::move(rectified)});
  if (with_points) files.push_back({"points.ply", autonomy::points_ply(result)});
  return files;
}

void print_report(const StereoArgs& a, const Inputs& in, const autonomy::StereoPipeline& pipeline,
                  const autonomy::StereoResult& result,
                  const std::array<double, autonomy::kStereoStageCount>& stage_sum, double wall, long repeat) {
  const autonomy::StereoParams& p = pipeline.params();
  const bool with_models = in.setup.cameras.has_value();
  const autonomy::DisparityRange d = pipeline.disparities();
  std::printf("rover stereo: %s + %s, %s, correlated at %dx%d, disparities %d..%d, window %d, %s kernel%s\n",
              a.images[0].c_str(), a.images[1].c_str(), size_of(in.left).c_str(), result.width, result.height,
              d.min_px, d.max_px, p.window, pipeline.simd_path() == autonomy::SimdPath::avx2 ? "AVX2" : "SSE2",
              with_models ? ", rectified through the camera models" : "");
  const auto runs = static_cast<double>(repeat);
  std::printf("%-13s %10s   (mean CPU time over %ld run%s)\n", "stage", "ms", repeat, repeat == 1 ? "" : "s");
  for (std::size_t k = 0; k < stage_sum.size(); ++k) {
    std::printf("%-13s %10.3f\n", std::string(autonomy::name(static_cast<autonomy::StereoStage>(k))).c_str(),
                ms(stage_sum[k]) / runs);
  }
  std::printf("%-13s %10.3f   (wall clock)\n", "total", ms(wall) / runs);
  const double n = static_cast<double>(result.width) * static_cast<double>(result.height);
  const auto share = [n](int c) { return n > 0 ? 100.0 * c / n : 0.0; };
  std::printf("%-13s %10s %8s\n", "filter", "pixels", "share");
  for (const auto f : autonomy::kStereoFilters) {
    const int c = result.removed[autonomy::index(f)];
    std::printf("%-13s %10d %7.1f%%%s\n", std::string(autonomy::name(f)).c_str(), c, share(c),
                p.enabled(f) ? "" : "   (off)");
  }
  std::printf("%-13s %10d %7.1f%%\n", "valid", result.valid_count, share(result.valid_count));
  std::printf("outputs: %s/{disparity.pfm,disparity.png,reasons.png,rectified_left.png%s}\n", a.out_dir.c_str(),
              with_models ? ",points.ply" : "");
}

int run_stereo(Args args) {
  StereoArgs a;
  if (auto err = parse_args(args, a)) return bad_input("stereo", *err);
  auto params = stereo_params(a);
  if (!params) return bad_input("stereo", params.error());
  auto in = load_inputs(a);
  if (!in) return bad_input("stereo", in.error());
  const bool with_models = in->setup.cameras.has_value();
  auto pipeline = autonomy::StereoPipeline::create(*params, in->setup);
  if (!pipeline) return bad_input("stereo", pipeline.error().message);

  const long repeat = a.repeat.value_or(1);
  autonomy::StereoResult result;
  std::array<double, autonomy::kStereoStageCount> stage_sum{};
  double wall = 0.0;
  for (long i = 0; i < repeat; ++i) {
    autonomy::StageTimes times;
    const auto t0 = std::chrono::steady_clock::now();
    if (auto ok = pipeline->run(in->left.view(), in->right.view(), result, &times); !ok) return bad_input("stereo", ok.error().message);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t k = 0; k < stage_sum.size(); ++k) stage_sum[k] += times.seconds[k];
  }
  auto files = render_outputs(result, with_models);
  if (!files) {
    std::fprintf(stderr, "rover stereo: internal error: %s\n", files.error().c_str());
    return kExitInternalError;
  }
  if (auto ok = sim::write_files(a.out_dir, *files); !ok) {
    std::fprintf(stderr, "rover stereo: %s\n", ok.error().c_str());
    return kExitInternalError;
  }
  print_report(a, *in, *pipeline, result, stage_sum, wall, repeat);
  return kExitOk;
}

}  // namespace

const Subcommand kStereoCommand{
    "stereo",
    "the MER stereo pipeline on an image pair: disparity, reasons, points",
    "usage: rover stereo LEFT RIGHT [--models L.json R.json] [--max-disp N] [--min-disp N]\n"
    "                    [--window W] [--filters LIST] [--repeat N] [--out DIR] [--mask MASK]\n"
    "                    [--downsample K] [--profile P] [--param NAME=VALUE]... [--simd S]\n"
    "\n"
    "Runs the MER stereo pipeline (paper section 5): downsampling, rectification through the\n"
    "linearized camera models, gamma and brightness matching, a band-pass prefilter, SAD\n"
    "correlation with sub-pixel refinement, then the filters. LEFT and RIGHT are 8-bit images\n"
    "(PNG, PGM, PPM, ...; colour is converted to grey). Without --models they are taken as\n"
    "rectified already. Writes into DIR:\n"
    "  disparity.pfm       float disparity (left pixel x minus right pixel x), NaN = none\n"
    "  disparity.png       16-bit, value = 16 x disparity, 0 = none (as OpenCV writes)\n"
    "  reasons.png         a colour per reason a pixel was rejected (legend in the README)\n"
    "  rectified_left.png  the left image as it was correlated\n"
    "  points.ply          with --models: the points in the models' frame (the rover frame)\n"
    "and prints the mean time of each stage and how many pixels each filter removed.\n"
    "\n"
    "options:\n"
    "  --models L.json R.json  CAHV/CAHVOR/CAHVORE models of the two cameras (README: format)\n"
    "  --max-disp N            search disparities --min-disp .. N (any N >= 1); default: with\n"
    "                          models, the profile's stereo search range (Table 3); without, 64\n"
    "  --min-disp N            least disparity searched (default 0; 1 with models)\n"
    "  --window W              SAD window side, odd, 3..15 (default 7, the paper's)\n"
    "  --filters LIST          comma-separated filters to run, or all / none (default: all):\n"
    "                          border, fixed_mask, flat, range_edge, ambiguity, curvature,\n"
    "                          lrlos, overhang, blob, moving_mask\n"
    "  --repeat N              run the whole pipeline N times (timing is the mean); default 1\n"
    "  --out DIR               output directory (default ./stereo-out); created if missing\n"
    "  --mask MASK             fixed vehicle mask, an 8-bit image the size of the downsampled\n"
    "                          left image (non-zero = vehicle)\n"
    "  --downsample K          box-downsampling factor (default: 1 without models; with models\n"
    "                          nav.stereo_downsample, 4: 1024 to 256 px)\n"
    "  --profile P             spirit or opportunity (default spirit): the stereo parameters\n"
    "  --param NAME=VALUE      sets a parameter (see 'rover params'), e.g. nav.stereo_gamma=1\n"
    "  --simd S                auto (default), baseline (SSE2) or avx2: the correlator kernel\n"
    "  -h, --help              this text\n"
    "\n"
    "exit status: 0 done; 2 bad input (one line naming the file or flag and the problem;\n"
    "nothing is written); 1 internal error.\n",
    &run_stereo,
};

}  // namespace mer::rover
