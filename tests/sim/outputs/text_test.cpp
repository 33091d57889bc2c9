// text_test.cpp — the writers' shared text rules (outputs/text.hpp): fixed point, UTF-8 clean-up,
// HTML / CSV / terminal escaping, base64.
#include "mer/sim/outputs/text.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

namespace mer::sim {
namespace {

TEST(OutputsBase64, Rfc4648Vectors) {
  const auto enc = [](std::string_view s) {
    std::vector<std::uint8_t> b(s.begin(), s.end());
    return base64_encode(b);
  };
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foob"), "Zm9vYg==");
  EXPECT_EQ(enc("fooba"), "Zm9vYmE=");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
}

TEST(OutputsText, FixedPointIsLocaleFreeAndLosesTheSignOfZero) {
  EXPECT_EQ(fixed(1.23456, 3), "1.235");
  EXPECT_EQ(fixed(-0.0004, 3), "0.000");
  EXPECT_EQ(fixed(-0.0006, 3), "-0.001");
  EXPECT_EQ(fixed(2.0, 0), "2");
  EXPECT_EQ(fixed(std::numeric_limits<double>::quiet_NaN(), 2, "n/a"), "n/a");
  EXPECT_EQ(fixed(std::numeric_limits<double>::infinity(), 2), "");
}

TEST(OutputsText, InvalidUtf8BecomesReplacementCharacters) {
  EXPECT_EQ(valid_utf8("ok \xC3\xA9"), "ok \xC3\xA9");
  EXPECT_EQ(valid_utf8("\xFF\xC3" "e"), "\xEF\xBF\xBD\xEF\xBF\xBD" "e");  // lead bytes each
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a surrogate
  EXPECT_EQ(valid_utf8("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");                    // overlong
}

TEST(OutputsText, HtmlEscapesMarkupAndDropsControls) {
  EXPECT_EQ(html_escape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  EXPECT_EQ(html_escape("a\tb\nc\x01" "d"), "a\tb\nc\xEF\xBF\xBD" "d");
}

TEST(OutputsText, CsvQuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(csv_field("moving"), "moving");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
}

TEST(OutputsText, TerminalSafeShowsControlsAsQuestionMarks) {
  EXPECT_EQ(terminal_safe("evil\x1b[2Jname\x7f"), "evil?[2Jname?");
  EXPECT_EQ(terminal_safe("caf\xC3\xA9"), "caf\xC3\xA9");
  EXPECT_EQ(terminal_safe("\xC2\x9B"), "?");  // C1 control (CSI)
}

}  // namespace
}  // namespace mer::sim
