// mer/platform/checksum.hpp — CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320): what the
// drive tables are sealed with and what a camera reads an image out with, so a flipped bit is
// detected before the data is used.
//
//   const std::uint32_t c = crc32(bytes);     // crc32 of "123456789" is 0xCBF43926
//   crc32_extend(crc32(a), b) == crc32(a followed by b)
#pragma once

#include <cstdint>
#include <span>

namespace mer::platform {

[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;
// The CRC-32 of the bytes whose CRC-32 is `crc`, followed by `bytes` (crc32 = extend from 0).
[[nodiscard]] std::uint32_t crc32_extend(std::uint32_t crc, std::span<const std::uint8_t> bytes) noexcept;

}  // namespace mer::platform
