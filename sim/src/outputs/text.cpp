// outputs/text.cpp — the shared text rules (outputs/text.hpp).
#include "mer/sim/outputs/text.hpp"

#include <array>
#include <charconv>
#include <cmath>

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

// Decodes UTF-8, calling emit(code_point) for each; an invalid or overlong sequence, a surrogate
// or a code point above U+10FFFF becomes U+FFFD (one per offending lead byte).
template <typename Emit>
void for_each_code_point(std::string_view text, Emit&& emit) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b0 = static_cast<std::uint8_t>(text[i]);
    std::size_t len = 0;
    std::uint32_t cp = 0;
    std::uint32_t min_cp = 0;
    if (b0 < 0x80U) {
      len = 1;
      cp = b0;
    } else if ((b0 & 0xE0U) == 0xC0U) {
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
    bool ok = len != 0 && i + len <= text.size();
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto b = static_cast<std::uint8_t>(text[i + k]);
      if ((b & 0xC0U) != 0x80U) {
        ok = false;
      } else {
        cp = (cp << 6U) | (b & 0x3FU);
      }
    }
    if (ok && (cp < min_cp || cp > 0x10FFFFU || (cp >= 0xD800U && cp <= 0xDFFFU))) ok = false;
    if (ok) {
      emit(cp);
      i += len;
    } else {
      emit(0xFFFDU);
      i += 1;
    }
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
  const std::string clean = valid_utf8(text);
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
