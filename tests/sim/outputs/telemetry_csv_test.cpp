// telemetry_csv_test.cpp — telemetry.csv (outputs/telemetry_csv.hpp): header, one row per cycle,
// fixed-point formatting, the typed kernel mode and primitive spelled, and the bytes (golden).
#include "mer/sim/outputs/telemetry_csv.hpp"

#include <string>
#include <vector>

#include "fixture.hpp"

namespace mer::sim::test {
namespace {

std::vector<std::string> split_on(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : text) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

TEST_F(OutputsTest, TelemetryCsvHeaderRowsAndFixedFormatting) {
  const std::string csv = telemetry_csv(run);
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  std::vector<std::string> lines = split_on(csv.substr(0, csv.size() - 1), '\n');
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kRows) + 1);
  const std::vector<std::string> header = split_on(lines[0], ',');
  ASSERT_EQ(header.size(), 26U);
  EXPECT_EQ(header, telemetry_columns());
  EXPECT_EQ(header[0], "t_s");
  EXPECT_EQ(header[14], "current_wheel_lf_a");
  EXPECT_EQ(header[23], "current_steer_rr_a");
  EXPECT_EQ(header[24], "kernel_mode");
  EXPECT_EQ(header[25], "primitive");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_EQ(split_on(lines[i], ',').size(), 26U) << "row " << i;
  }
  const std::vector<std::string> row0 = split_on(lines[1], ',');
  EXPECT_EQ(row0[0], "0.000");
  EXPECT_EQ(row0[1], "2.0000");
  EXPECT_EQ(row0[4], "90.000");  // heading in degrees
  EXPECT_EQ(row0[6], "-1.146");  // pitch -0.02 rad
  EXPECT_EQ(row0[8], "1.0000");  // estimated y
  EXPECT_EQ(row0[12], "-2.250");
  EXPECT_EQ(row0[14], "0.500");
  EXPECT_EQ(row0[23], "1.400");
  EXPECT_EQ(row0[24], "moving");
  EXPECT_EQ(row0[25], "arc");
  const std::vector<std::string> last = split_on(lines.back(), ',');
  EXPECT_EQ(last[0], "12.375");
  EXPECT_EQ(last[24], "stationary");
  EXPECT_EQ(last[25], "");
  EXPECT_EQ(csv, telemetry_csv(run));
}

TEST_F(OutputsTest, TelemetryCsvMatchesItsGoldenFile) { expect_golden("telemetry.csv", telemetry_csv(run)); }

}  // namespace
}  // namespace mer::sim::test
