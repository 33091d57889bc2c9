// rock_shape.cpp — a rock's solid: its heights, hull vertices and faces (rock_shape.hpp).
#include "mer/sim/rock_shape.hpp"

#include <cmath>

#include "mer/platform/math.hpp"

namespace mer::sim {

namespace {

// The direction of azimuth step i (of kRockAzimuths), plus `offset` steps.
double azimuth_rad(int i, double offset = 0.0) {
  return math::kTwoPi * (i + offset) / kRockAzimuths;
}

}  // namespace

RockFrame rock_frame(const Rock& rock, const Terrain& terrain) {
  RockFrame f;
  f.ground_z_m = terrain.height_at(rock.x_m, rock.y_m);
  double lowest = f.ground_z_m;
  const double r = 0.5 * rock.diameter_m;
  for (int i = 0; i < kRockAzimuths; ++i) {
    const double a = azimuth_rad(i);
    lowest = std::fmin(lowest, terrain.height_at(rock.x_m + r * std::cos(a), rock.y_m + r * std::sin(a)));
  }
  f.bottom_z_m = lowest - kRockEmbed_m;
  f.top_z_m = f.ground_z_m + rock.height_m;
  return f;
}

std::vector<Vertex> rock_hull_vertices(const Rock& rock, const Terrain& terrain) {
  const RockFrame f = rock_frame(rock, terrain);
  const double r = 0.5 * rock.diameter_m;
  std::vector<Vertex> v;
  v.reserve(4 * kRockAzimuths + 1);
  for (int i = 0; i < kRockAzimuths; ++i) {  // bottom ring, embedded in the ground
    const double a = azimuth_rad(i);
    v.push_back({rock.x_m + r * std::cos(a), rock.y_m + r * std::sin(a), f.bottom_z_m});
  }
  if (rock.shape == RockShape::block) {
    for (int i = 0; i < kRockAzimuths; ++i) {
      const double a = azimuth_rad(i);
      v.push_back({rock.x_m + r * std::cos(a), rock.y_m + r * std::sin(a), f.top_z_m});
    }
    return v;
  }
  constexpr std::array<double, 3> kElevations_deg = {0.0, 30.0, 60.0};
  for (const double e_deg : kElevations_deg) {
    const double e = math::deg_to_rad(e_deg);
    const double ring_r = r * std::cos(e);
    const double z = f.ground_z_m + rock.height_m * std::sin(e);
    for (int i = 0; i < kRockAzimuths; ++i) {
      const double a = azimuth_rad(i, e_deg > 0.0 ? 0.5 : 0.0);
      v.push_back({rock.x_m + ring_r * std::cos(a), rock.y_m + ring_r * std::sin(a), z});
    }
  }
  v.push_back({rock.x_m, rock.y_m, f.top_z_m});
  return v;
}

int rock_hull_faces(RockShape shape, std::vector<int>& faces) {
  constexpr int n = kRockAzimuths;
  faces.clear();
  int count = 0;
  auto ring = [](int base, int i) { return base + (i % n); };
  // Bottom ring 0..n-1, clockwise seen from above = counter-clockwise from below (outside).
  faces.push_back(n);
  for (int i = n - 1; i >= 0; --i) faces.push_back(i);
  ++count;
  auto quad_band = [&](int lower, int upper) {  // same azimuths: planar trapezoids
    for (int i = 0; i < n; ++i) {
      faces.insert(faces.end(), {4, ring(lower, i), ring(lower, i + 1), ring(upper, i + 1), ring(upper, i)});
      ++count;
    }
  };
  switch (shape) {
    case RockShape::block: {
      quad_band(0, n);
      faces.push_back(n);
      for (int i = 0; i < n; ++i) faces.push_back(n + i);
      ++count;
      return count;
    }
    case RockShape::dome: {
      const int r0 = n;          // elevation 0, azimuths i
      const int r30 = 2 * n;     // elevation 30, azimuths i + 1/2
      const int r60 = 3 * n;     // elevation 60, azimuths i + 1/2
      const int apex = 4 * n;
      quad_band(0, r0);
      for (int i = 0; i < n; ++i) {  // antiprism band between r0 and the half-step offset r30
        faces.insert(faces.end(), {3, ring(r0, i), ring(r0, i + 1), ring(r30, i)});
        faces.insert(faces.end(), {3, ring(r30, i), ring(r0, i + 1), ring(r30, i + 1)});
        count += 2;
      }
      quad_band(r30, r60);
      for (int i = 0; i < n; ++i) {
        faces.insert(faces.end(), {3, ring(r60, i), ring(r60, i + 1), apex});
        ++count;
      }
      return count;
    }
  }
  return count;
}

}  // namespace mer::sim
