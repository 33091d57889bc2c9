// IMG's buffer pool (image_pool.hpp).
#include "mer/platform/image_pool.hpp"

#include <algorithm>
#include <limits>

namespace mer::platform {

std::string_view name(PoolError e) noexcept {
  switch (e) {
    case PoolError::exhausted: return "exhausted";
    case PoolError::bad_handle: return "bad_handle";
    case PoolError::stale_handle: return "stale_handle";
    case PoolError::double_release: return "double_release";
  }
  return "?";
}

namespace {
// Slots are numbered by 16-bit handles.
std::size_t slot_count(std::size_t buffers) noexcept {
  return std::min<std::size_t>(buffers, std::numeric_limits<std::uint16_t>::max());
}
}  // namespace

ImagePool::ImagePool(std::size_t buffers, int width, int height)
    : width_(std::max(width, 0)),
      height_(std::max(height, 0)),
      memory_(slot_count(buffers) * static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_)),
      slots_(slot_count(buffers)) {
  const std::size_t bytes = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    ImageBuffer& b = slots_[i].image;
    b.capacity_width = width_;
    b.capacity_height = height_;
    b.pixels = std::span<std::uint8_t>(memory_).subspan(i * bytes, bytes);
  }
}

tl::expected<ImageHandle, PoolError> ImagePool::reserve() noexcept {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const std::size_t i = (next_ + k) % slots_.size();
    Slot& s = slots_[i];
    if (s.live) continue;
    // The next generation, wrapping past 0 (never issued) to 1.
    s.generation = s.generation == std::numeric_limits<std::uint16_t>::max()
                       ? std::uint16_t{1}
                       : static_cast<std::uint16_t>(s.generation + 1U);
    s.live = true;
    s.image.width = 0;
    s.image.height = 0;
    s.image.stride = 0;
    ++in_use_;
    next_ = (i + 1) % slots_.size();
    return ImageHandle{static_cast<std::uint16_t>(i), s.generation};
  }
  return tl::unexpected(PoolError::exhausted);
}

std::optional<PoolError> ImagePool::check(ImageHandle h) const noexcept {
  if (h.generation == 0 || h.slot >= slots_.size()) return PoolError::bad_handle;
  const Slot& s = slots_[h.slot];
  if (s.generation != h.generation) return PoolError::stale_handle;
  if (!s.live) return PoolError::double_release;
  return std::nullopt;
}

ImageBuffer* ImagePool::writable(ImageHandle h) noexcept {
  return check(h) ? nullptr : &slots_[h.slot].image;
}

tl::expected<GrayView, PoolError> ImagePool::view(ImageHandle h) const noexcept {
  if (const auto e = check(h)) {
    // Reading a released buffer is a stale read, whatever its generation says.
    return tl::unexpected(*e == PoolError::double_release ? PoolError::stale_handle : *e);
  }
  return slots_[h.slot].image.view();
}

std::optional<PoolError> ImagePool::release(ImageHandle h) noexcept {
  if (const auto e = check(h)) return e;
  Slot& s = slots_[h.slot];
  s.live = false;
  --in_use_;
  return std::nullopt;
}

}  // namespace mer::platform
