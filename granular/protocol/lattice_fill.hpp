// focusjet granular/protocol: the initial fill of a container before settling: a square lattice
// of spacing a in the horizontal disc of radius r_max about the z axis, repeated layer by layer
// upward from z_first, each grain jittered horizontally by a uniform amount in [-jitter, jitter]
// (x then y, one draw each from a std::mt19937_64 seeded with `seed`). Used by the granular jet's
// tube and the angle-of-repose cylinder.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "granular/vec3.hpp"

namespace fj::granular::protocol {

struct LatticeFill {
  std::vector<Vec3> x_m;      ///< grain centres, grain k gets id k + 1 by convention [m]
  std::size_t per_layer = 0;  ///< lattice sites per layer (0: the disc holds none)
  double top_centre_m = 0;    ///< height of the highest centre [m]
};

/// The lattice sites of one layer: (i a, j a) for every integer i, j with a hypot <= r_max_m.
std::vector<std::pair<double, double>> lattice_layer(double r_max_m, double spacing_m);

/// n grains on the jittered lattice (see the header comment); empty x_m if a layer holds no site.
LatticeFill lattice_fill(int n, double r_max_m, double spacing_m, double jitter_m, double z_first_m,
                         std::uint64_t seed);

}  // namespace fj::granular::protocol
