// scenario_property_test.cpp — rapidcheck: random mutations of valid scenarios (delete a byte,
// swap a value for a quoted string, insert an unknown key) never crash the loader, and it either
// loads or reports an error whose line lies within the file. An inserted unknown key is always
// reported, by name.
#include "mer/sim/scenario.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

// Lines as the loader counts them: a last line without its newline still counts.
int line_count(const std::string& text) {
  const auto newlines = std::count(text.begin(), text.end(), '\n');
  return static_cast<int>(newlines) + (text.empty() || text.back() == '\n' ? 0 : 1);
}

const std::vector<std::string>& bases() {
  static const std::vector<std::string> texts = {
      std::string(mer::sim::default_scenario_yaml()),
      "# block style, every section \xe2\x80\x94 with a non-ASCII comment\n"
      "name: prop\n"
      "seed: 9\n"
      "profile: opportunity\n"
      "params:\n"
      "  tilt_limit_deg: 20\n"
      "terrain:\n"
      "  size_m: [30, 20]\n"
      "  rocks: {model: golombek-rapp, k: 0.05}\n"
      "  hills:\n"
      "    - {x: 5, y: 1, radius_m: 2, height_m: 0.3}\n"
      "  soils:\n"
      "    - {x: 3, y: 0, radius_m: 1, slip: 0.4}\n"
      "rover: {x: 0, y: 0, heading_deg: 10}\n"
      "sol: {start: \"10:30\", tod_limit: \"14:00:30\"}\n"
      "sequence:\n"
      "  - {cmd: ARC, length_m: 2, radius_m: 3, mode: visodom, timeout_s: 600}\n"
      "  - cmd: TURN_IN_PLACE\n"
      "    by_deg: -45\n"
      "  - {cmd: KEEPOUT, add: [{x: 4, y: 4, radius_m: 0.5}]}\n"
      "  - {cmd: GO_TO_WAYPOINT, x: 8, y: 2, tolerance_m: 0.5, mode: autonav}\n"
      "realtime:\n"
      "  - {at_s: 100, cmd: STOP_DRIVING}\n"
      "faults:\n"
      "  - {at_step: 2, kind: motor_stall, target: wheel_rf, duration_s: 5}\n"
      "  - {at_s: 30, kind: imu_bias, magnitude: 0.1}\n"
      "expect:\n"
      "  outcomes: [success, success, success, goal_error]\n"
      "  faults: [STOPPED]\n",
  };
  return texts;
}

// Positions just after ": " (where a value starts).
std::vector<std::size_t> value_starts(const std::string& text) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    if (text[i] == ':' && text[i + 1] == ' ') out.push_back(i + 2);
  }
  return out;
}

std::string mutate(std::string text, int op, std::size_t pick) {
  switch (op) {
    case 0: {  // delete one byte
      if (!text.empty()) text.erase(pick % text.size(), 1);
      return text;
    }
    case 1: {  // swap a value for a quoted string
      const auto starts = value_starts(text);
      if (starts.empty()) return text;
      const std::size_t begin = starts[pick % starts.size()];
      std::size_t end = begin;
      while (end < text.size() && text[end] != ',' && text[end] != '}' && text[end] != '\n') ++end;
      text.replace(begin, end - begin, "\"zz\"");
      return text;
    }
    default: {  // insert an unknown key at the start of a flow mapping
      std::vector<std::size_t> braces;
      for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '{' && (i + 1 >= text.size() || text[i + 1] != '}')) braces.push_back(i);
      }
      if (braces.empty()) return text;
      text.insert(braces[pick % braces.size()] + 1, "zz_unknown_key: 1, ");
      return text;
    }
  }
}

RC_GTEST_PROP(ScenarioProperty, MutationsLoadOrFailWithALineInsideTheFile, ()) {
  const auto base_index = *rc::gen::inRange<std::size_t>(0, bases().size());
  std::string text = bases()[base_index];
  const auto count = *rc::gen::inRange(1, 4);
  for (int i = 0; i < count; ++i) {
    const int op = *rc::gen::inRange(0, 3);
    const auto pick = *rc::gen::inRange<std::size_t>(0, 100000);
    text = mutate(text, op, pick);
  }
  const auto s = mer::sim::parse_scenario(text, "m.yaml");
  RC_CLASSIFY(s.has_value(), "still loads");
  RC_CLASSIFY(!s.has_value(), "rejected");
  if (!s) {
    RC_ASSERT(s.error().line >= 1);
    RC_ASSERT(s.error().line <= line_count(text));
    RC_ASSERT(s.error().file == "m.yaml");
    RC_ASSERT(!s.error().message.empty());
    RC_ASSERT(s.error().text().find('\n') == std::string::npos);
  }
}

RC_GTEST_PROP(ScenarioProperty, AnInsertedUnknownKeyIsReportedByNameOnItsLine, ()) {
  const auto base_index = *rc::gen::inRange<std::size_t>(0, bases().size());
  const std::string base = bases()[base_index];
  const auto pick = *rc::gen::inRange<std::size_t>(0, 100000);
  const std::string text = mutate(base, 2, pick);
  RC_PRE(text != base);
  const auto s = mer::sim::parse_scenario(text, "m.yaml");
  RC_ASSERT(!s.has_value());
  RC_ASSERT(s.error().kind == mer::sim::InputErrorKind::unknown_key);
  RC_ASSERT(s.error().key.ends_with("zz_unknown_key"));
  const std::size_t at = text.find("zz_unknown_key");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  RC_ASSERT(s.error().line == line);
}

TEST(ScenarioProperty, BasesAreValid) {
  for (const std::string& text : bases()) {
    const auto s = mer::sim::parse_scenario(text, "base.yaml");
    EXPECT_TRUE(s.has_value()) << s.error().text();
  }
}

}  // namespace
