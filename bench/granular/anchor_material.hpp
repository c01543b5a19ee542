// The glass of the anchor tube scene (../shared/anchors/dem-baseline, in.bench.liggghts; the
// paper's Table I: E 630 MPa, nu 0.24, e 0.2, mu 0.5, mu_r 0.05, cohesion 1e-3 as an sjkr energy
// density [J/m^3]) shared by the tube-scene benchmarks. Kobayashi, Pradipto & Tagawa,
// "Granular focused jet".
#pragma once

#include "granular/material.hpp"

namespace fj::granular {

/// Anchor glass with the packing's density [kg/m^3].
inline Material anchor_glass(double density_kg_per_m3) {
  Material glass;
  glass.name = "glass";
  glass.density_kg_per_m3 = density_kg_per_m3;
  glass.youngs_modulus_Pa = 630e6;
  glass.poisson_ratio = 0.24;
  glass.restitution = 0.2;
  glass.friction = 0.5;
  glass.rolling_friction = 0.05;
  glass.cohesion_energy_density_J_per_m3 = 1e-3;
  return glass;
}

}  // namespace fj::granular
