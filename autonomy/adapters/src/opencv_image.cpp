// The OpenCV image adapter (opencv_image.hpp).
#include "mer/autonomy/opencv_image.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

namespace mer::autonomy {

tl::expected<platform::GrayImage, std::string> read_gray_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return tl::unexpected(path + ": no such file");
  }
  cv::Mat raw;
  try {
    raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return tl::unexpected(path + ": cannot decode (" + e.what() + ")");
  }
  if (raw.empty()) return tl::unexpected(path + ": not a readable image (PNG, PGM, PPM, ...)");
  if (raw.depth() != CV_8U) return tl::unexpected(path + ": not an 8-bit image");
  cv::Mat gray;
  switch (raw.channels()) {
    case 1: gray = raw; break;
    case 3: cv::cvtColor(raw, gray, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(raw, gray, cv::COLOR_BGRA2GRAY); break;
    default: return tl::unexpected(path + ": unsupported channel count " + std::to_string(raw.channels()));
  }
  return to_gray_image(gray);
}

platform::GrayView as_view(const cv::Mat& gray) {
  if (gray.empty() || gray.type() != CV_8UC1) return {};
  return platform::GrayView{gray.ptr<std::uint8_t>(0), gray.cols, gray.rows,
                            static_cast<int>(gray.step1())};
}

cv::Mat as_mat(platform::GrayView view) {
  if (!view.valid()) return {};
  // OpenCV's constructor takes a non-const pointer; the Mat is only read.
  return cv::Mat(view.height, view.width, CV_8UC1, const_cast<std::uint8_t*>(view.data),  // NOLINT
                 static_cast<std::size_t>(view.stride));
}

platform::GrayImage to_gray_image(const cv::Mat& gray) {
  platform::GrayImage out;
  if (gray.empty() || gray.type() != CV_8UC1) return out;
  out.resize(gray.cols, gray.rows);
  for (int y = 0; y < gray.rows; ++y) {
    const auto* src = gray.ptr<std::uint8_t>(y);
    std::copy(src, src + gray.cols, out.row(y));
  }
  return out;
}

}  // namespace mer::autonomy
