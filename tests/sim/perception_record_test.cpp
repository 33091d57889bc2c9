// The run record's perception fields from the telemetry log (sim/perception_record.hpp): the last
// goodness map NAV planned on becomes RunRecord::map cell for cell; visual-odometry results count
// as updates or failures with the worst slip; every other log entry is left to the runner.
#include "mer/sim/perception_record.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace mer::sim {
namespace {

platform::LogEntry entry(platform::LogBody body) {
  platform::LogEntry e;
  e.t_s = 1.0;
  e.body = std::move(body);
  return e;
}

TEST(PerceptionRecord, TheLastGoodnessMapBecomesTheRecordsMap) {
  kernel::GoodnessMap m;
  m.origin_x_m = -2.0;
  m.origin_y_m = 3.0;
  m.cell_m = 0.2;
  m.rows = 2;
  m.cols = 3;
  m.set(0, 0, 255);
  m.set(1, 2, 10);  // (1, 1) and the rest stay unknown
  RunRecord r;
  EXPECT_TRUE(record_perception(entry(platform::GoodnessMapLog{4, std::make_shared<const kernel::GoodnessMap>(m), nullptr}), r));
  ASSERT_TRUE(r.map);
  EXPECT_EQ(r.map->rows, 2);
  EXPECT_EQ(r.map->cols, 3);
  EXPECT_DOUBLE_EQ(r.map->origin_x_m, -2.0);
  EXPECT_DOUBLE_EQ(r.map->cell_m, 0.2);
  ASSERT_EQ(r.map->goodness.size(), 6U);
  EXPECT_EQ(r.map->goodness[0], 255);
  EXPECT_EQ(r.map->goodness[5], 10);  // row 1, col 2, row-major
  EXPECT_EQ(r.map->known, (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 1}));
  m.rows = 1;
  EXPECT_TRUE(record_perception(entry(platform::GoodnessMapLog{5, std::make_shared<const kernel::GoodnessMap>(m), nullptr}), r));
  EXPECT_EQ(r.map->rows, 1);  // the newest wins
}

TEST(PerceptionRecord, VisodomResultsCountAsUpdatesAndFailures) {
  RunRecord r;
  EXPECT_TRUE(record_perception(entry(platform::VisodomLog{true, 120, 0.9, 1.0, 0.1}), r));
  EXPECT_TRUE(record_perception(entry(platform::VisodomLog{true, 80, 0.5, 1.0, 0.5}), r));
  EXPECT_TRUE(record_perception(entry(platform::VisodomLog{false, 3, 0.0, 1.0, 0.0}), r));
  EXPECT_EQ(r.visodom.updates, 2U);
  EXPECT_EQ(r.visodom.failures, 1U);
  EXPECT_DOUBLE_EQ(r.visodom.max_slip, 0.5);
}

TEST(PerceptionRecord, LeavesEveryOtherEntryToTheRunner) {
  RunRecord r;
  EXPECT_FALSE(record_perception(entry(platform::NoteLog{"x"}), r));
  EXPECT_FALSE(record_perception(entry(platform::PoseCorrectionLog{}), r));
  EXPECT_FALSE(r.map);
  EXPECT_EQ(r.visodom.updates + r.visodom.failures, 0U);
}

}  // namespace
}  // namespace mer::sim
