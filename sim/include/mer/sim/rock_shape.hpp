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

// The heights of a rock's hull over its terrain (a pure function of rock and terrain).
[[nodiscard]] RockFrame rock_frame(const Rock& rock, const Terrain& terrain);

// The hull's vertices in the world frame; deterministic (a pure function of rock and terrain).
// Layout: the bottom ring (kRockAzimuths, at bottom_z), then for a block the top ring, for a dome
// the rings at elevations 0, 30 and 60 degrees (the last two offset by half an azimuth step) and
// the apex.
[[nodiscard]] std::vector<Vertex> rock_hull_vertices(const Rock& rock, const Terrain& terrain);

// The faces of that hull, in fcl::Convex's layout ([n, i0 .. i(n-1)] per face, counter-clockwise
// seen from outside), built from the vertex layout above. Returns the face count.
int rock_hull_faces(RockShape shape, std::vector<int>& faces);

}  // namespace mer::sim
