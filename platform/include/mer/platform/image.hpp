// mer/platform/image.hpp — the smallest image vocabulary the camera models and the stereo
// pipeline share: a non-owning view (pointer, size, row stride) and an owning image.
//
// Pixel (x, y) is column x, row y; (0, 0) is the top-left pixel and its *centre* has pixel
// coordinates (0.0, 0.0) — the convention of the CAHV family of camera models. Rows are
// contiguous; `stride` (in elements, >= width) lets a view look into a larger buffer, e.g. an IMG
// buffer from the reservation pool, without a copy.
//
//   platform::Image<std::uint8_t> img(256, 256);          // zero-filled
//   img.at(10, 20) = 255;
//   platform::ImageView<std::uint8_t> v = img.view();      // what the pipeline consumes
//   std::uint8_t p = v.row(20)[10];
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mer::platform {

template <class T>
struct ImageView {
  const T* data = nullptr;
  int width = 0;
  int height = 0;
  int stride = 0;  // elements between the starts of two rows; >= width

  [[nodiscard]] bool empty() const noexcept { return data == nullptr || width <= 0 || height <= 0; }
  // A view is usable when it is non-empty and its stride covers a row.
  [[nodiscard]] bool valid() const noexcept { return !empty() && stride >= width; }
  [[nodiscard]] const T* row(int y) const noexcept {
    return data + static_cast<std::ptrdiff_t>(y) * stride;
  }
  [[nodiscard]] const T& at(int x, int y) const noexcept { return row(y)[x]; }
};

// A dense image that owns its pixels (stride == width).
template <class T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, T fill = T{})
      : width_(width < 0 ? 0 : width),
        height_(height < 0 ? 0 : height),
        pixels_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), fill) {}

  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] std::size_t size() const noexcept { return pixels_.size(); }
  [[nodiscard]] bool empty() const noexcept { return pixels_.empty(); }

  [[nodiscard]] T* data() noexcept { return pixels_.data(); }
  [[nodiscard]] const T* data() const noexcept { return pixels_.data(); }
  [[nodiscard]] T* row(int y) noexcept { return data() + static_cast<std::ptrdiff_t>(y) * width_; }
  [[nodiscard]] const T* row(int y) const noexcept {
    return data() + static_cast<std::ptrdiff_t>(y) * width_;
  }
  [[nodiscard]] T& at(int x, int y) noexcept { return row(y)[x]; }
  [[nodiscard]] const T& at(int x, int y) const noexcept { return row(y)[x]; }

  [[nodiscard]] ImageView<T> view() const noexcept {
    return ImageView<T>{pixels_.data(), width_, height_, width_};
  }
  // Reshape, keeping the allocation when it is large enough; contents unspecified after.
  void resize(int width, int height) {
    width_ = width < 0 ? 0 : width;
    height_ = height < 0 ? 0 : height;
    pixels_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  }
  void fill(T value) { pixels_.assign(pixels_.size(), value); }

  friend bool operator==(const Image&, const Image&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<T> pixels_;
};

using GrayImage = Image<std::uint8_t>;
using GrayView = ImageView<std::uint8_t>;

}  // namespace mer::platform
