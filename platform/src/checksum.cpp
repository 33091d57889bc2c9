// CRC-32 (checksum.hpp): table-driven, one byte at a time; the table is computed at compile time
// from the bitwise definition, so it cannot disagree with it.
#include "mer/platform/checksum.hpp"

#include <array>

namespace mer::platform {

namespace {

constexpr std::array<std::uint32_t, 256> make_table() noexcept {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1U) != 0U ? (c >> 1) ^ 0xEDB88320U : c >> 1;
    t[n] = c;
  }
  return t;
}

constexpr std::array<std::uint32_t, 256> kTable = make_table();

}  // namespace

std::uint32_t crc32_extend(std::uint32_t crc, std::span<const std::uint8_t> bytes) noexcept {
  std::uint32_t c = ~crc;
  for (const std::uint8_t byte : bytes) c = kTable[(c ^ byte) & 0xFFU] ^ (c >> 8);
  return ~c;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept { return crc32_extend(0U, bytes); }

}  // namespace mer::platform
