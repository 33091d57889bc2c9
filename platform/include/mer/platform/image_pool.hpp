// mer/platform/image_pool.hpp — IMG's image buffers (paper §2: "images contain too much data to
// be passed as messages, so imaging flight software employs a buffer reservation and release
// scheme"). A fixed number of fixed-size buffers, all allocated when the pool is built and never
// after; a buffer is reserved (a handle comes back), written by its owner, read through the
// handle, and released.
//
// Handles are generation-counted: every reservation of a slot gets a new generation, so a handle
// kept past its release can never reach the buffer's next contents — it is `stale_handle`, and
// releasing one twice is `double_release`, both errors as values (IMG turns them into an IMG
// error, Table 1), never a crash or a silent read of someone else's image.
//
// One writer: the pool's owner (IMG) reserves, writes and releases; other objects (NAV) hold a
// const reference and only view(); they give buffers back by a message to IMG (ImageRelease).
//
//   ImagePool pool(/*buffers=*/8, /*width=*/256, /*height=*/256);
//   auto h = pool.reserve();                       // tl::expected<ImageHandle, PoolError>
//   ImageBuffer* b = pool.writable(*h);            // camera reads a frame out into it
//   auto v = pool.view(*h);                        // tl::expected<ImageView, PoolError>
//   if (auto err = pool.release(*h)) report(*err);
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

#include "mer/platform/image.hpp"

namespace mer::platform {

// A reservation: slot and generation. Generation 0 is never issued (a default handle is invalid).
struct ImageHandle {
  std::uint16_t slot = 0;
  std::uint16_t generation = 0;
  friend constexpr bool operator==(const ImageHandle&, const ImageHandle&) = default;
};

enum class PoolError : std::uint8_t {
  exhausted,       // every buffer is reserved
  bad_handle,      // not a handle this pool issued (slot out of range, generation 0)
  stale_handle,    // its slot was released and reserved again since
  double_release,  // released already (and not reserved again)
};
[[nodiscard]] std::string_view name(PoolError e) noexcept;

class ImagePool {
 public:
  // `buffers` buffers of width_px × height_px bytes each (one allocation, here).
  ImagePool(std::size_t buffers, std::uint32_t width_px, std::uint32_t height_px);

  [[nodiscard]] tl::expected<ImageHandle, PoolError> reserve() noexcept;
  // The reserved buffer, to write into (full capacity; the writer sets width/height/stride).
  // nullptr when `h` is not a live reservation.
  [[nodiscard]] ImageBuffer* writable(ImageHandle h) noexcept;
  [[nodiscard]] tl::expected<ImageView, PoolError> view(ImageHandle h) const noexcept;
  [[nodiscard]] std::optional<PoolError> release(ImageHandle h) noexcept;

  [[nodiscard]] std::size_t capacity() const noexcept { return slots_.size(); }
  [[nodiscard]] std::size_t in_use() const noexcept { return in_use_; }
  [[nodiscard]] std::uint32_t width_px() const noexcept { return width_px_; }
  [[nodiscard]] std::uint32_t height_px() const noexcept { return height_px_; }

 private:
  struct Slot {
    std::uint16_t generation = 0;  // of the latest reservation (0: never reserved)
    bool live = false;
    ImageBuffer image;
  };
  [[nodiscard]] std::optional<PoolError> check(ImageHandle h) const noexcept;

  std::uint32_t width_px_;
  std::uint32_t height_px_;
  std::vector<std::uint8_t> memory_;
  std::vector<Slot> slots_;
  std::size_t in_use_ = 0;
  std::size_t next_ = 0;  // where the next reservation starts looking (round robin)
};

}  // namespace mer::platform
