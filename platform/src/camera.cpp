// The camera device's shared helper (camera.hpp).
#include "mer/platform/camera.hpp"

#include "mer/platform/checksum.hpp"

namespace mer::platform {

std::uint32_t frame_crc32(const ImageView& image) noexcept {
  std::uint32_t crc = 0;
  for (std::uint32_t r = 0; r < image.height_px; ++r) crc = crc32_extend(crc, image.row(r));
  return crc;
}

}  // namespace mer::platform
