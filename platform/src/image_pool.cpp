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

ImagePool::ImagePool(std::size_t buffers, std::uint32_t width_px, std::uint32_t height_px)
    : width_px_(width_px),
      height_px_(height_px),
      memory_(slot_count(buffers) * width_px * height_px),
      slots_(slot_count(buffers)) {
  const std::size_t bytes = std::size_t{width_px} * height_px;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    ImageBuffer& b = slots_[i].image;
    b.capacity_width_px = width_px;
    b.capacity_height_px = height_px;
    b.pixels = std::span<std::uint8_t>(memory_).subspan(i * bytes, bytes);
  }
}

tl::expected<ImageHandle, PoolError> ImagePool::reserve() noexcept {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const std::size_t i = (next_ + k) % slots_.size();
    Slot& s = slots_[i];
    if (s.live) continue;
    s.generation = static_cast<std::uint16_t>(s.generation + 1U);
    if (s.generation == 0) s.generation = 1;  // 0 is never issued
    s.live = true;
    s.image.width_px = s.image.height_px = s.image.stride_px = 0;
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

tl::expected<ImageView, PoolError> ImagePool::view(ImageHandle h) const noexcept {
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
