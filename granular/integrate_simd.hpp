// focusjet granular: the velocity-Verlet loops over grains as vector loops (System::step and the
// second half kick in forces.cpp), one clone per instruction set.
//
// Each loop performs, per grain, the IEEE operations of the equivalent scalar loop in the same
// order (v += (h / m) f, w += (h / I) t, x += dt v; |x - x_ref|^2 as norm2), with a grain that
// left the domain (lost) kept unchanged by a per-lane select: the results are bitwise the scalar
// ones. integrate_simd.cpp is compiled with the flags of pair_batch.cpp (no FMA contraction, no
// errno, no FP traps, which lets GCC evaluate both sides of the select); the clones give bitwise
// equal results. Velocity Verlet: Allen & Tildesley, Computer Simulation of Liquids (2017), 3.2.
#pragma once

#include <cstddef>
#include <cstdint>

#include "granular/vec3.hpp"

namespace fj::granular {

/// Grains [i0, i1): v += (h / m) f, w += (h / I) t, then x += dt v (the first half kick and the
/// drift), where not lost. h_s: half the time step, dt_s: the time step [s].
void kick_drift(Vec3* x_m, Vec3* v_m_per_s, Vec3* w_rad_s, const Vec3* f_N, const Vec3* t_Nm,
                const double* m_kg, const double* I_kg_m2, const std::uint8_t* lost, std::size_t i0,
                std::size_t i1, double h_s, double dt_s);

/// Grains [i0, i1): v += (h / m) f, w += (h / I) t where not lost (the second half kick).
void half_kick(Vec3* v_m_per_s, Vec3* w_rad_s, const Vec3* f_N, const Vec3* t_Nm,
               const double* m_kg, const double* I_kg_m2, const std::uint8_t* lost, std::size_t i0,
               std::size_t i1, double h_s);

/// The largest |x - x_ref|^2 [m^2] over the grains [i0, i1) that are not lost and not in skip
/// (ascending slots, n_skip of them), std::max(m2, d2) order: a NaN displacement is ignored.
double max_displacement2(const Vec3* x_m, const Vec3* x_ref_m, const std::uint8_t* lost,
                         std::size_t i0, std::size_t i1, const std::uint32_t* skip,
                         std::size_t n_skip);

}  // namespace fj::granular
