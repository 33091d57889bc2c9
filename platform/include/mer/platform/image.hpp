// mer/platform/image.hpp — 8-bit images as the flight software passes them around: a view of
// pixels someone else owns (ImageView) and a writable frame in memory someone else owns
// (ImageBuffer, what a camera device reads a frame out into). Row-major, `stride_px` bytes from
// one row to the next (stride ≥ width), no ownership, no allocation.
//
//   ImageView v = ...;                     // e.g. ImagePool::view(handle)
//   if (v.valid()) { std::uint8_t p = v.at(row, col); }
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace mer::platform {

struct ImageView {
  std::uint32_t width_px = 0;
  std::uint32_t height_px = 0;
  std::uint32_t stride_px = 0;
  std::span<const std::uint8_t> pixels;  // at least stride·(height − 1) + width bytes

  // Non-empty, stride ≥ width, and the pixels cover every row.
  [[nodiscard]] constexpr bool valid() const noexcept {
    return width_px > 0 && height_px > 0 && stride_px >= width_px &&
           pixels.size() >= std::size_t{stride_px} * (height_px - 1U) + width_px;
  }
  // Precondition: valid(), row < height_px, col < width_px.
  [[nodiscard]] constexpr std::uint8_t at(std::uint32_t row, std::uint32_t col) const noexcept {
    return pixels[std::size_t{row} * stride_px + col];
  }
  [[nodiscard]] constexpr std::span<const std::uint8_t> row(std::uint32_t r) const noexcept {
    return pixels.subspan(std::size_t{r} * stride_px, width_px);
  }
};

struct ImageBuffer {
  std::uint32_t width_px = 0;   // set by the writer, at most capacity_width_px
  std::uint32_t height_px = 0;  // set by the writer, at most capacity_height_px
  std::uint32_t stride_px = 0;  // set by the writer (≥ width_px, stride·height ≤ pixels.size())
  std::uint32_t capacity_width_px = 0;
  std::uint32_t capacity_height_px = 0;
  std::span<std::uint8_t> pixels;  // capacity_width_px · capacity_height_px bytes

  [[nodiscard]] constexpr ImageView view() const noexcept {
    return ImageView{width_px, height_px, stride_px, pixels};
  }
};

}  // namespace mer::platform
