// The run record's perception fields (perception_record.hpp).
#include "mer/sim/perception_record.hpp"

#include <algorithm>

namespace mer::sim {

MapLayer map_layer(const kernel::GoodnessMap& map) {
  MapLayer m;
  m.origin_x_m = map.origin_x_m;
  m.origin_y_m = map.origin_y_m;
  m.cell_m = map.cell_m;
  const std::size_t rows = std::min<std::size_t>(map.rows, kernel::kMapMaxSide);
  const std::size_t cols = std::min<std::size_t>(map.cols, kernel::kMapMaxSide);
  m.rows = static_cast<int>(rows);
  m.cols = static_cast<int>(cols);
  m.goodness.reserve(rows * cols);
  m.known.reserve(rows * cols);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      m.goodness.push_back(map.at(r, c));
      m.known.push_back(map.known(r, c) ? 1U : 0U);
    }
  }
  return m;
}

bool record_perception(const platform::LogEntry& entry, RunRecord& record) {
  if (const auto* g = std::get_if<platform::GoodnessMapLog>(&entry.body)) {
    if (g->map) record.map = map_layer(*g->map);
    if (g->map && g->drawing) {
      record.figures.push_back(StepFigure{.t_s = entry.t_s, .step = 0, .map = *record.map, .drawing = *g->drawing});
    }
    return true;
  }
  if (const auto* v = std::get_if<platform::VisodomLog>(&entry.body)) {
    if (v->converged) {
      ++record.visodom.updates;
      record.visodom.max_slip = std::max(record.visodom.max_slip, v->slip);
    } else {
      ++record.visodom.failures;
    }
    return true;
  }
  return false;
}

}  // namespace mer::sim
