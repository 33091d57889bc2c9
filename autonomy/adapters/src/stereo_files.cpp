// The stereo result as files (stereo_files.hpp). PNG through OpenCV's encoder; PFM and PLY by
// hand (both are a header and raw rows).
#include "mer/autonomy/stereo_files.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "mer/autonomy/opencv_image.hpp"

namespace mer::autonomy {

namespace {

tl::expected<std::string, std::string> encode(const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  try {
    if (!cv::imencode(".png", image, bytes)) return tl::unexpected(std::string("the PNG encoder refused the image"));
  } catch (const cv::Exception& e) {
    return tl::unexpected(std::string("the PNG encoder failed: ") + e.what());
  }
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

std::string disparity_pfm(const StereoResult& result) {
  std::string out = "Pf\n" + std::to_string(result.width) + " " + std::to_string(result.height) + "\n-1.0\n";
  const std::size_t header = out.size();
  out.resize(header + result.disparity.size() * 4);
  std::size_t at = header;
  for (int y = result.height - 1; y >= 0; --y) {  // PFM stores the bottom row first
    for (int x = 0; x < result.width; ++x) {
      auto bits = std::bit_cast<std::uint32_t>(result.disparity[result.pixel(x, y)]);
      for (int k = 0; k < 4; ++k) {  // little-endian, whatever the host
        out[at++] = static_cast<char>(bits & 0xFFU);
        bits >>= 8U;
      }
    }
  }
  return out;
}

tl::expected<std::string, std::string> disparity_png16(const StereoResult& result) {
  cv::Mat m(result.height, result.width, CV_16UC1);
  for (int y = 0; y < result.height; ++y) {
    auto* row = m.ptr<std::uint16_t>(y);
    for (int x = 0; x < result.width; ++x) {
      const float d = result.disparity[result.pixel(x, y)];
      if (std::isnan(d)) {
        row[x] = 0;
        continue;
      }
      const long v = std::lround(16.0 * static_cast<double>(d));
      row[x] = static_cast<std::uint16_t>(std::clamp(v, 1L, 65535L));
    }
  }
  return encode(m);
}

tl::expected<std::string, std::string> reasons_png(const StereoResult& result) {
  cv::Mat m(result.height, result.width, CV_8UC3);
  for (int y = 0; y < result.height; ++y) {
    auto* px = m.ptr<std::uint8_t>(y);
    for (int x = 0; x < result.width; ++x, px += 3) {
      const Rgb c = kReasonColours[static_cast<std::size_t>(result.reason[result.pixel(x, y)])];
      px[0] = c.b;  // OpenCV's order
      px[1] = c.g;
      px[2] = c.r;
    }
  }
  return encode(m);
}

tl::expected<std::string, std::string> gray_png(platform::GrayView image) {
  if (!image.valid()) return tl::unexpected(std::string("empty image"));
  return encode(as_mat(image));
}

std::string points_ply(const StereoResult& result) {
  std::string body;
  std::size_t count = 0;
  std::array<char, 96> line{};
  for (std::size_t i = 0; i < result.xyz_R.size(); ++i) {
    if (result.reason[i] != PixelReason::valid) continue;
    const auto& p = result.xyz_R[i];
    const int n = std::snprintf(line.data(), line.size(), "%.9g %.9g %.9g %zu %zu\n", static_cast<double>(p[0]),
                                static_cast<double>(p[1]), static_cast<double>(p[2]),
                                i % static_cast<std::size_t>(result.width), i / static_cast<std::size_t>(result.width));
    body.append(line.data(), static_cast<std::size_t>(std::max(n, 0)));
    ++count;
  }
  return "ply\nformat ascii 1.0\ncomment mer-mobility rover stereo: points in the rover frame (x forward, y left, z up), m\n"
         "element vertex " + std::to_string(count) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty ushort column\nproperty ushort row\n"
         "end_header\n" + body;
}

}  // namespace mer::autonomy
