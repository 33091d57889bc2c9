// mer/autonomy/opencv_image.hpp — the one adapter between OpenCV and our image types (STYLE.md:
// outside libraries behind thin adapters; the stereo core never sees OpenCV). Image files in and
// out, and zero-copy views of cv::Mat.
//
//   auto left = read_gray_image("left.png");          // PNG/PGM/PPM/…, 8-bit; colour → grey
//   if (!left) fail(left.error());                   // "left.png: not an 8-bit image (16-bit)"
//   cv::Mat m = as_mat(left->view());                 // shares the pixels (read-only use)
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>
#include <tl/expected.hpp>

#include "mer/platform/image.hpp"

namespace mer::autonomy {

// Reads an 8-bit image (grey, or colour converted with OpenCV's BGR→grey weights). Errors name
// the file: missing or unreadable, not an image, not 8 bits per channel.
[[nodiscard]] tl::expected<platform::GrayImage, std::string> read_gray_image(const std::string& path);

// An 8-bit single-channel cv::Mat as our view (no copy), and back (no copy; do not write
// through the result of as_mat).
[[nodiscard]] platform::GrayView as_view(const cv::Mat& gray);
[[nodiscard]] cv::Mat as_mat(platform::GrayView view);
[[nodiscard]] platform::GrayImage to_gray_image(const cv::Mat& gray);  // deep copy of CV_8UC1

}  // namespace mer::autonomy
