// footprint.hpp — the rover's footprint on the ground, for keep-out zones: the solar-panel deck
// (RoverModel::panel, the widest part of the machine, over every wheel) placed at a true pose and
// projected on the site frame's x-y plane as a convex polygon. One rule, read by the FCL ground
// truth (report.json safety.keepout_entries) and the run monitors (autonomous_safety), so the two
// count the same entries. Ground truth only: the flight software's gate models the rover as a
// 1.3 m disc (KRN-GAT-001), which contains this footprint.
//
//   const auto poly = mer::sim::rover_footprint_W(model, p_WR, q_WR);
//   if (mer::sim::polygon_overlaps_disc(poly, zone.x_m, zone.y_m, zone.radius_m)) { ... }
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "mer/platform/math.hpp"
#include "mer/sim/rover_model.hpp"

namespace mer::sim {

using Point2 = std::array<double, 2>;

// Andrew's monotone chain; counter-clockwise, collinear points dropped.
[[nodiscard]] inline std::vector<Point2> convex_hull_2d(std::vector<Point2> pts) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Point2> hull(2 * pts.size());
  std::size_t k = 0;
  auto cross = [](const Point2& o, const Point2& a, const Point2& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  for (const Point2& p : pts) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

// Convex polygon (counter-clockwise) vs disc: overlap when the centre is inside or an edge is
// nearer than the radius.
[[nodiscard]] inline bool polygon_overlaps_disc(const std::vector<Point2>& poly, double cx, double cy, double r) {
  const std::size_t n = poly.size();
  bool inside = n >= 3;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = poly[i];
    const Point2& b = poly[(i + 1) % n];
    const double ex = b[0] - a[0];
    const double ey = b[1] - a[1];
    const double wx = cx - a[0];
    const double wy = cy - a[1];
    if (ex * wy - ey * wx < 0.0) inside = false;
    const double len2 = ex * ex + ey * ey;
    const double u = len2 > 0.0 ? std::clamp((wx * ex + wy * ey) / len2, 0.0, 1.0) : 0.0;
    const double dx = wx - u * ex;
    const double dy = wy - u * ey;
    if (dx * dx + dy * dy < r * r) return true;
  }
  return inside;
}

// The footprint of the rover whose frame R is at p_WR with attitude q_WR: the hull of the panel
// box's eight corners, projected.
[[nodiscard]] inline std::vector<Point2> rover_footprint_W(const RoverModel& model, const math::Vec3& p_WR,
                                                           const math::Quat& q_WR) {
  const math::Vec3 c_R(model.panel.centre_m[0], model.panel.centre_m[1], model.panel.centre_m[2]);
  const math::Vec3 half(model.panel.half_m[0], model.panel.half_m[1], model.panel.half_m[2]);
  const math::Vec3 c_W = p_WR + q_WR * c_R;
  std::vector<Point2> corners;
  corners.reserve(8);
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      for (int sz = -1; sz <= 1; sz += 2) {
        const math::Vec3 w = c_W + q_WR * math::Vec3(sx * half.x(), sy * half.y(), sz * half.z());
        corners.push_back({w.x(), w.y()});
      }
    }
  }
  return convex_hull_2d(std::move(corners));
}

}  // namespace mer::sim
