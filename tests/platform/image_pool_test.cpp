// IMG's buffer pool (image_pool.hpp), the frame checksum (camera.hpp) and CRC-32 (checksum.hpp).
#include "mer/platform/image_pool.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string_view>

#include "mer/platform/camera.hpp"
#include "mer/platform/checksum.hpp"

namespace mer::platform {
namespace {

TEST(ImagePool, ReservesEveryBufferOnceThenRefusesAndNeverAllocatesAgain) {
  ImagePool pool(3, 16, 8);
  EXPECT_EQ(pool.capacity(), 3U);
  std::array<ImageHandle, 3> h{};
  for (ImageHandle& x : h) x = *pool.reserve();
  EXPECT_EQ(pool.in_use(), 3U);
  EXPECT_EQ(pool.reserve().error(), PoolError::exhausted);
  for (const ImageHandle& x : h) {
    ImageBuffer* b = pool.writable(x);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->pixels.size(), 16U * 8U);
    EXPECT_EQ(b->capacity_width, 16);
  }
  // Distinct buffers.
  pool.writable(h[0])->pixels[0] = 1;
  pool.writable(h[1])->pixels[0] = 2;
  EXPECT_EQ(pool.writable(h[0])->pixels[0], 1);
}

TEST(ImagePool, AReleasedHandleIsStaleForeverAndReleasingTwiceIsAnError) {
  ImagePool pool(1, 4, 4);
  const ImageHandle a = *pool.reserve();
  EXPECT_FALSE(pool.release(a));
  EXPECT_EQ(pool.release(a), PoolError::double_release);
  EXPECT_EQ(pool.view(a).error(), PoolError::stale_handle);
  EXPECT_EQ(pool.writable(a), nullptr);
  const ImageHandle b = *pool.reserve();  // the same slot, a new generation
  EXPECT_EQ(b.slot, a.slot);
  EXPECT_NE(b.generation, a.generation);
  EXPECT_EQ(pool.release(a), PoolError::stale_handle);
  EXPECT_EQ(pool.in_use(), 1U);  // b untouched
  EXPECT_TRUE(pool.view(b));
  EXPECT_EQ(pool.release(ImageHandle{}), PoolError::bad_handle);
  EXPECT_EQ(pool.release(ImageHandle{9, 1}), PoolError::bad_handle);
}

TEST(ImagePool, GenerationsSkipZeroWhenTheyWrap) {
  ImagePool pool(1, 2, 2);
  ImageHandle last{};
  for (int i = 0; i < 70'000; ++i) {
    last = *pool.reserve();
    ASSERT_NE(last.generation, 0U);
    ASSERT_FALSE(pool.release(last));
  }
}

TEST(Checksum, Crc32KnownValueAndExtension) {
  constexpr std::string_view text = "123456789";
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  EXPECT_EQ(crc32(bytes), 0xCBF43926U);
  EXPECT_EQ(crc32_extend(crc32(bytes.first(4)), bytes.subspan(4)), 0xCBF43926U);
}

TEST(Checksum, AFramesCrcCoversItsRowsNotTheStridePadding) {
  std::array<std::uint8_t, 12> a{1, 2, 3, 0xAA, 4, 5, 6, 0xBB, 7, 8, 9, 0xCC};  // 3×3, stride 4
  std::array<std::uint8_t, 9> packed{1, 2, 3, 4, 5, 6, 7, 8, 9};
  const GrayView padded{a.data(), 3, 3, 4};
  EXPECT_EQ(frame_crc32(padded), crc32(packed));
  a[3] = 0x00;  // padding: no change
  EXPECT_EQ(frame_crc32(padded), crc32(packed));
  a[5] ^= 0x01;  // a pixel: detected
  EXPECT_NE(frame_crc32(padded), crc32(packed));
}

}  // namespace
}  // namespace mer::platform
