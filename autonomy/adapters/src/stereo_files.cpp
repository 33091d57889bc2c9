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

std::string disparity_pfm(const StereoResult& r) {
  std::string out = "Pf\n" + std::to_string(r.width) + " " + std::to_string(r.height) + "\n-1.0\n";
  const std::size_t header = out.size();
  out.resize(header + r.disparity.size() * 4);
  std::size_t at = header;
  for (int y = r.height - 1; y >= 0; --y) {  // PFM stores the bottom row first
    for (int x = 0; x < r.width; ++x) {
      auto bits = std::bit_cast<std::uint32_t>(r.disparity[r.pixel(x, y)]);
      for (int k = 0; k < 4; ++k) {  // little-endian, whatever the host
        out[at++] = static_cast<char>(bits & 0xFFU);
        bits >>= 8U;
      }
    }
  }
  return out;
}

tl::expected<std::string, std::string> disparity_png16(const StereoResult& r) {
  cv::Mat m(r.height, r.width, CV_16UC1);
  for (int y = 0; y < r.height; ++y) {
    auto* row = m.ptr<std::uint16_t>(y);
    for (int x = 0; x < r.width; ++x) {
      const float d = r.disparity[r.pixel(x, y)];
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

tl::expected<std::string, std::string> reasons_png(const StereoResult& r) {
  cv::Mat m(r.height, r.width, CV_8UC3);
  for (int y = 0; y < r.height; ++y) {
    auto* px = m.ptr<std::uint8_t>(y);
    for (int x = 0; x < r.width; ++x, px += 3) {
      const Rgb c = kReasonColours[static_cast<std::size_t>(r.reason[r.pixel(x, y)])];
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

std::string points_ply(const StereoResult& r) {
  std::string body;
  std::size_t count = 0;
  std::array<char, 96> line{};
  for (std::size_t i = 0; i < r.xyz_R.size(); ++i) {
    if (r.reason[i] != PixelReason::valid) continue;
    const auto& p = r.xyz_R[i];
    const int n = std::snprintf(line.data(), line.size(), "%.9g %.9g %.9g %zu %zu\n", static_cast<double>(p[0]),
                                static_cast<double>(p[1]), static_cast<double>(p[2]),
                                i % static_cast<std::size_t>(r.width), i / static_cast<std::size_t>(r.width));
    body.append(line.data(), static_cast<std::size_t>(std::max(n, 0)));
    ++count;
  }
  return "ply\nformat ascii 1.0\ncomment mer-mobility rover stereo: points in the rover frame (x forward, y left, z up), m\n"
         "element vertex " + std::to_string(count) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty ushort column\nproperty ushort row\n"
         "end_header\n" + body;
}

}  // namespace mer::autonomy
