// outputs/text.hpp — the text rules every output writer shares: locale-free fixed-point numbers,
// UTF-8 clean-up, and escaping for HTML, CSV and the terminal; base64 for the page's embedded map.
//
// Text is UTF-8 throughout: an invalid byte sequence in user text (a scenario name, a message)
// becomes U+FFFD (one per offending lead byte) before escaping, so every file written is valid
// UTF-8.
//
//   mer::sim::fixed(-0.0004, 3)            // "0.000" (a negative zero loses its sign)
//   mer::sim::html_escape("<a & b>")      // "&lt;a &amp; b&gt;"
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace mer::sim {

// Fixed-point text with `decimals` digits after the point (std::to_chars: no locale); "-0.00"
// becomes "0.00"; NaN and infinities give `non_finite`.
[[nodiscard]] std::string fixed(double value, int decimals, std::string_view non_finite = "");

// `text` with every invalid UTF-8 sequence, surrogate or code point above U+10FFFF replaced by
// U+FFFD.
[[nodiscard]] std::string valid_utf8(std::string_view text);

// HTML text and attribute values: & < > " ' escaped; control characters other than tab and
// newline become U+FFFD.
[[nodiscard]] std::string html_escape(std::string_view text);

// One CSV field (RFC 4180): quoted when it holds a comma, a quote, CR or LF.
[[nodiscard]] std::string csv_field(std::string_view text);

// For the terminal: valid UTF-8, C0/C1 control characters and DEL shown as '?'.
[[nodiscard]] std::string terminal_safe(std::string_view text);

// RFC 4648 base64 with padding.
[[nodiscard]] std::string base64_encode(std::span<const std::uint8_t> bytes);

}  // namespace mer::sim
