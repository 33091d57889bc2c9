// utf8.hpp — one UTF-8 decoder for the simulator's text handling: the scenario reader refuses a
// file that is not UTF-8 (yaml/strict_yaml.cpp), the report writers replace what is not
// (outputs/text.cpp).
//
//   for (std::size_t i = 0; i < s.size();) { const auto d = mer::sim::decode_utf8(s, i); i += d.length; }
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace mer::sim {

struct Utf8Char {
  std::uint32_t code_point = 0;  // U+FFFD when !valid
  std::size_t length = 1;        // bytes consumed: the sequence's length, or 1 when invalid
  bool valid = false;
};

// The code point starting at text[i] (precondition: i < text.size()). Invalid: a stray
// continuation or 0xF8..0xFF lead byte, a truncated sequence, an overlong form, a surrogate, or a
// code point above U+10FFFF; an invalid sequence consumes one byte (its lead).
[[nodiscard]] constexpr Utf8Char decode_utf8(std::string_view text, std::size_t i) noexcept {
  const auto b0 = static_cast<std::uint8_t>(text[i]);
  if (b0 < 0x80U) return {b0, 1, true};
  std::size_t len = 0;
  std::uint32_t cp = 0;
  std::uint32_t min_cp = 0;
  if ((b0 & 0xE0U) == 0xC0U) {
    len = 2;
    cp = b0 & 0x1FU;
    min_cp = 0x80U;
  } else if ((b0 & 0xF0U) == 0xE0U) {
    len = 3;
    cp = b0 & 0x0FU;
    min_cp = 0x800U;
  } else if ((b0 & 0xF8U) == 0xF0U) {
    len = 4;
    cp = b0 & 0x07U;
    min_cp = 0x10000U;
  }
  constexpr Utf8Char kInvalid{0xFFFDU, 1, false};
  if (len == 0 || i + len > text.size()) return kInvalid;
  for (std::size_t k = 1; k < len; ++k) {
    const auto b = static_cast<std::uint8_t>(text[i + k]);
    if ((b & 0xC0U) != 0x80U) return kInvalid;
    cp = (cp << 6U) | (b & 0x3FU);
  }
  if (cp < min_cp || cp > 0x10FFFFU || (cp >= 0xD800U && cp <= 0xDFFFU)) return kInvalid;
  return {cp, len, true};
}

}  // namespace mer::sim
