// The camera device's shared helper (camera.hpp).
#include "mer/platform/camera.hpp"

#include "mer/platform/checksum.hpp"

namespace mer::platform {

std::uint32_t frame_crc32(const GrayView& image) noexcept {
  std::uint32_t crc = 0;
  const auto width = static_cast<std::size_t>(image.width);
  for (int r = 0; r < image.height; ++r) crc = crc32_extend(crc, std::span(image.row(r), width));
  return crc;
}

}  // namespace mer::platform
