// rock_shape.hpp — the one definition of a rock's solid, shared by the Bullet world (collision)
// and the FCL ground truth, so both see the same rock.
//
// A rock is the convex hull of `rock_hull_vertices(rock, terrain)` in the world frame W:
//   dome  — a flattened half-ellipsoid, horizontal semi-axis D/2, top at ground + H: rings at
//           elevations 0, 30, 60 degrees of 12 azimuths plus the apex;
//   block — a 12-sided vertical prism of diameter D, top at ground + H.
// "ground" is the terrain height at the rock's centre. Both shapes continue downwards to
// `bottom_z` = (lowest terrain height under the rim) − 2 cm, so a rock on a slope or a hill is
// embedded in the ground rather than floating above part of it. The exposed height H is measured
// from the centre's ground, as SPEC.md's rock_list gives it.
//
//   for (const Rock& r : terrain.rocks()) add_hull(rock_hull_vertices(r, terrain));
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "mer/sim/terrain.hpp"

namespace mer::sim {

using Vertex = std::array<double, 3>;

inline constexpr int kRockAzimuths = 12;
inline constexpr double kRockEmbed_m = 0.02;

struct RockFrame {
  double ground_z_m = 0.0;  // terrain height at the centre
  double bottom_z_m = 0.0;  // lowest hull point
  double top_z_m = 0.0;     // ground + height
};

inline RockFrame rock_frame(const Rock& rock, const Terrain& terrain) {
  RockFrame f;
  f.ground_z_m = terrain.height_at(rock.x_m, rock.y_m);
  double lowest = f.ground_z_m;
  const double r = 0.5 * rock.diameter_m;
  for (int i = 0; i < kRockAzimuths; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kRockAzimuths;
    lowest = std::fmin(lowest, terrain.height_at(rock.x_m + r * std::cos(a), rock.y_m + r * std::sin(a)));
  }
  f.bottom_z_m = lowest - kRockEmbed_m;
  f.top_z_m = f.ground_z_m + rock.height_m;
  return f;
}

// The hull's vertices in the world frame; deterministic (a pure function of rock and terrain).
inline std::vector<Vertex> rock_hull_vertices(const Rock& rock, const Terrain& terrain) {
  const RockFrame f = rock_frame(rock, terrain);
  const double r = 0.5 * rock.diameter_m;
  std::vector<Vertex> v;
  v.reserve(4 * kRockAzimuths + 1);
  for (int i = 0; i < kRockAzimuths; ++i) {  // bottom ring, embedded in the ground
    const double a = 2.0 * std::numbers::pi * i / kRockAzimuths;
    v.push_back({rock.x_m + r * std::cos(a), rock.y_m + r * std::sin(a), f.bottom_z_m});
  }
  if (rock.shape == RockShape::block) {
    for (int i = 0; i < kRockAzimuths; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kRockAzimuths;
      v.push_back({rock.x_m + r * std::cos(a), rock.y_m + r * std::sin(a), f.top_z_m});
    }
    return v;
  }
  constexpr std::array<double, 3> kElevations_deg = {0.0, 30.0, 60.0};
  for (const double e_deg : kElevations_deg) {
    const double e = e_deg * std::numbers::pi / 180.0;
    const double ring_r = r * std::cos(e);
    const double z = f.ground_z_m + rock.height_m * std::sin(e);
    for (int i = 0; i < kRockAzimuths; ++i) {
      const double a = 2.0 * std::numbers::pi * (i + 0.5 * (e_deg > 0.0 ? 1.0 : 0.0)) / kRockAzimuths;
      v.push_back({rock.x_m + ring_r * std::cos(a), rock.y_m + ring_r * std::sin(a), z});
    }
  }
  v.push_back({rock.x_m, rock.y_m, f.top_z_m});
  return v;
}

}  // namespace mer::sim
