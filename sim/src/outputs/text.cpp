// outputs/text.cpp — the shared text rules (outputs/text.hpp).
#include "mer/sim/outputs/text.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "mer/sim/utf8.hpp"

namespace mer::sim {

namespace {

// Appends the code point cp as UTF-8.
void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80U) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800U) {
    out += static_cast<char>(0xC0U | (cp >> 6U));
    out += static_cast<char>(0x80U | (cp & 0x3FU));
  } else if (cp < 0x10000U) {
    out += static_cast<char>(0xE0U | (cp >> 12U));
    out += static_cast<char>(0x80U | ((cp >> 6U) & 0x3FU));
    out += static_cast<char>(0x80U | (cp & 0x3FU));
  } else {
    out += static_cast<char>(0xF0U | (cp >> 18U));
    out += static_cast<char>(0x80U | ((cp >> 12U) & 0x3FU));
    out += static_cast<char>(0x80U | ((cp >> 6U) & 0x3FU));
    out += static_cast<char>(0x80U | (cp & 0x3FU));
  }
}

// Decodes UTF-8, calling emit(code_point) for each; an invalid sequence becomes U+FFFD (one per
// offending lead byte; utf8.hpp).
template <typename Emit>
void for_each_code_point(std::string_view text, Emit&& emit) {
  for (std::size_t i = 0; i < text.size();) {
    const Utf8Char c = decode_utf8(text, i);
    emit(c.code_point);
    i += c.length;
  }
}

}  // namespace

std::string fixed(double value, int decimals, std::string_view non_finite) {
  if (!std::isfinite(value)) return std::string(non_finite);
  std::array<char, 400> buf{};
  const auto res =
      std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::fixed, decimals);
  std::string out(buf.data(), res.ptr);
  if (!out.empty() && out.front() == '-' && out.find_first_not_of("0.", 1) == std::string::npos) {
    out.erase(0, 1);
  }
  return out;
}

std::string valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for_each_code_point(text, [&](std::uint32_t cp) { append_utf8(out, cp); });
  return out;
}

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for_each_code_point(text, [&](std::uint32_t cp) {
    switch (cp) {
      case '&': out += "&amp;"; return;
      case '<': out += "&lt;"; return;
      case '>': out += "&gt;"; return;
      case '"': out += "&quot;"; return;
      case '\'': out += "&#39;"; return;
      default: break;
    }
    // Control characters other than tab and newline are not allowed in HTML text.
    if ((cp < 0x20U && cp != '\t' && cp != '\n') || cp == 0x7FU) {
      append_utf8(out, 0xFFFDU);
      return;
    }
    append_utf8(out, cp);
  });
  return out;
}

std::string csv_field(std::string_view text) {
  std::string clean = valid_utf8(text);
  if (clean.find_first_of(",\"\r\n") == std::string::npos) return clean;
  std::string out = "\"";
  for (const char c : clean) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string terminal_safe(std::string_view text) {
  std::string out;
  for_each_code_point(text, [&](std::uint32_t cp) {
    append_utf8(out, (cp < 0x20U || cp == 0x7FU || (cp >= 0x80U && cp < 0xA0U)) ? '?' : cp);
  });
  return out;
}

std::string base64_encode(std::span<const std::uint8_t> bytes) {
  static constexpr std::string_view kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  const auto emit = [&](std::uint32_t v, std::size_t chars) {
    for (std::size_t k = 0; k < 4; ++k) {
      out += k < chars ? kAlphabet[(v >> (18U - 6U * k)) & 63U] : '=';
    }
  };
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    emit((std::uint32_t{bytes[i]} << 16U) | (std::uint32_t{bytes[i + 1]} << 8U) | bytes[i + 2], 4);
  }
  const std::size_t rest = bytes.size() - i;
  if (rest == 1) emit(std::uint32_t{bytes[i]} << 16U, 2);
  if (rest == 2) emit((std::uint32_t{bytes[i]} << 16U) | (std::uint32_t{bytes[i + 1]} << 8U), 3);
  return out;
}

}  // namespace mer::sim
