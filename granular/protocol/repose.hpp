// focusjet granular/protocol: the angle-of-repose calibration case, the test the
// paper's DEM parameters were calibrated against (Kobayashi, Pradipto & Tagawa, "Granular focused
// jet", Sec. II: sliding and rolling friction and cohesion chosen so that the simulated heap
// matches the beads' angle of repose). Here the "cylinder lifting" test (e.g. Zhou et al., Powder
// Technol. 125 (2002) 45; Roessler & Katterfeld, Particuology 40 (2018) 161):
//   fill      N grains on a jittered lattice inside a vertical cylinder (diameter D_c, a case key)
//             standing on a rough plate, settle under gravity (rms speed criterion);
//   lift      raise the cylinder at a slow constant speed until its lower rim clears the column;
//             the grains flow out and form a conical heap;
//   rest      run until the rms speed falls below a threshold (or a time limit);
//   measure   the heap surface h(r): equal-area cells of side d (highest grain top per cell, see
//             observables.hpp); a straight line h = h0 - r tan(theta) fitted by least squares to
//             the cells whose height above the plate is between fit_low and fit_high of the heap
//             height (the flank, away from the rounded top and the toe); theta is the angle.
// Repeats with seeds seed, seed + 1, ... give the spread (mean and sample standard deviation).
//
// Rough plate: a square lattice (spacing d) of fixed spheres of radius d/2 centred on z = 0 (the
// usual glued-grain base, so the heap cannot slide out on a smooth plate); the engine treats a
// wall as flat at the contact (infinite radius of curvature), so a bump's contact stiffness is that
// of a plane, sqrt(2) stiffer than a grain pair: it shapes the base, not the flank angle.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "granular/material.hpp"
#include "granular/wall.hpp"

namespace fj::granular::protocol {

/// Fixed spheres of radius r_b on a square lattice of spacing a in the plane z = z0 (all of it),
/// touched from above.
class RoughPlate final : public Wall {
 public:
  RoughPlate(double spacing_m, double bump_radius_m, double z0_m = 0, int material = 0)
      : a_(spacing_m), rb_(bump_radius_m), z0_(z0_m), mat_(material) {}
  void contacts(const Vec3& centre_m, double radius_m, double skin_m,
                std::vector<WallHit>& out) const override;
  int material() const override { return mat_; }
  std::string name() const override { return "rough_plate"; }
  std::optional<Vec3> translation_m() const override { return Vec3{}; }
  double top_m() const { return z0_ + rb_; }

 private:
  double a_, rb_, z0_;
  int mat_;
};

/// Inner surface of a vertical cylinder of radius R about the z axis for z >= z_bottom, and its
/// lower rim (a circle of zero thickness), touched from inside and from below.
class OpenCylinder final : public Wall {
 public:
  OpenCylinder(double radius_m, double z_bottom_m, int material = 0)
      : R_(radius_m), zb_(z_bottom_m), mat_(material) {}
  void contacts(const Vec3& centre_m, double radius_m, double skin_m,
                std::vector<WallHit>& out) const override;
  int material() const override { return mat_; }
  std::string name() const override { return "open_cylinder"; }
  std::optional<Vec3> translation_m() const override { return Vec3{}; }

 private:
  double R_, zb_;
  int mat_;
};

struct ReposeConfig {
  int n_particles = 2000;
  double diameter_m = 45e-6;
  std::uint64_t seed = 1;
  int repeats = 3;
  Material material;
  double youngs_modulus_Pa = 0;  ///< 0 = the material's
  std::string rolling = "epsd2";
  std::string cohesion = "sjkr";
  double cohesion_value = 1e-3;
  double dt_rayleigh_fraction = 0.2;
  double gravity_m_per_s2 = 9.81;
  double cylinder_diameter_m = 12 * 45e-6;
  double lattice_spacing_d = 1.05, lattice_jitter_d = 0.04;
  double settle_rms_speed_m_per_s = 5e-3, settle_min_time_s = 5e-3, settle_max_time_s = 0.03;
  double lift_speed_m_per_s = 0.05;
  double rest_rms_speed_m_per_s = 2e-3, rest_min_time_s = 5e-3, rest_max_time_s = 0.05;
  double fit_low = 0.2, fit_high = 0.8;
  int check_every_steps = 200;
};

struct ReposeResult {
  double angle_deg = 0;  ///< fitted flank angle
  double heap_height_m = 0, heap_radius_m = 0;
  int fit_cells = 0;
  double fit_rms_m = 0;  ///< rms residual of the line fit
  std::size_t n_particles = 0;
  std::int64_t lost = 0, steps = 0;
  double wall_s = 0;
  std::vector<std::pair<double, double>> cells;  ///< (r, h) of every surface cell
};

/// Fit of the heap flank: least-squares line through the cells with height above the base in
/// [fit_low, fit_high] x (the highest cell - base). Returns the angle atan(-slope) [deg] (NaN with
/// fewer than 3 cells); n_used and rms (optional) receive the cell count and residual.
double heap_flank_angle_deg(const std::vector<std::pair<double, double>>& cells, double base_m,
                            double fit_low, double fit_high, int* n_used = nullptr,
                            double* rms_m = nullptr);

/// One repeat of the lifting test with the given seed (log may be null).
ReposeResult run_repose(const ReposeConfig& cfg, std::uint64_t seed, Log* log, Timers* timers);

/// Registers the granular_repose.* keys and the `granular.angle_of_repose` run kind.
void register_repose(Registry& r);

}  // namespace fj::granular::protocol
