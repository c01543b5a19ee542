// A DEM bed with gas blown in from below (granular/gas/coupling.hpp): 1500 grains of 0.5 mm
// (soft glass, E = 10 MPa, so that dt is large) settled in a tube of 5 d radius with frictionless
// walls. Below Ergun's minimum fluidisation velocity the bed stays put and the pressure drop is
// Ergun's at the bed's deposited porosity; above it the bed lifts off (Ergun 1952; Kunii &
// Levenspiel, Fluidization Engineering, 1991, ch. 3). In this narrow tube the lifted bed rises as
// a slug: the steady fluidised drop W / A is not reached in the window (a limit of the test).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "granular/gas/coupling.hpp"
#include "granular/system.hpp"
#include "granular/walls.hpp"

using namespace fj::granular;

namespace {

constexpr double kD = 0.5e-3, kR = 5 * kD, kMu = 1.81e-5, kRho = 1.204, kP0 = 101325;

std::unique_ptr<System> settled_bed(int n) {
  Material glass, wall;
  glass.youngs_modulus_Pa = 1e7;
  glass.restitution = 0.3;
  glass.friction = 0.3;
  glass.rolling_friction = 0.0;
  wall = glass;
  wall.friction = 0;  // frictionless walls: the gas carries the whole weight
  SystemParams prm;
  prm.dt_s = 0.1 * rayleigh_time_s(glass, 0.5 * kD);
  prm.model = "hertz/mindlin/none/none";
  auto s = std::make_unique<System>(prm);
  s->add_material(glass);
  s->add_material(wall);
  s->add_wall(std::make_unique<CylinderWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, kR, Vec3{}, 1));
  s->add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{}, 1));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> j(-0.05 * kD, 0.05 * kD);
  const double a = 1.1 * kD;
  int placed = 0;
  for (int k = 0; placed < n; ++k)
    for (int iy = -6; iy <= 6 && placed < n; ++iy)
      for (int ix = -6; ix <= 6 && placed < n; ++ix) {
        const double x = ix * a, y = iy * a;
        if (std::hypot(x, y) > kR - 0.6 * kD) continue;
        s->add_particle(static_cast<std::uint64_t>(placed),
                        {x + j(rng), y + j(rng), 0.6 * kD + k * a}, {}, {}, 0.5 * kD, 0);
        ++placed;
      }
  s->init();
  s->run(static_cast<std::int64_t>(0.15 / prm.dt_s));  // fall and settle
  return s;
}

struct Blow {
  double drop_Pa = 0, eps_bed = 0, bed_height_m = 0, mean_z_m = 0;
  double ergun_layers_Pa = 0;  ///< Ergun's drop summed over the grid's layers of the bed
  int outside = 0;             ///< grains above the grid at the end
};

double ergun_gradient(double eps, double u) {
  const double a = 150 * kMu * (1 - eps) * (1 - eps) / (eps * eps * eps * kD * kD);
  const double b = 1.75 * kRho * (1 - eps) / (eps * eps * eps * kD);
  return a * u + b * u * u;
}

/// Blows gas in at u for t_s; the mean over the last third of the drop across the bed (the
/// bottom face's pressure less p0), and the bed's porosity and height at the start.
Blow blow(const System& start, double u, double t_s) {
  auto s = std::make_unique<System>(start.prm);
  for (const auto& m : start.materials) s->add_material(m);
  s->add_wall(std::make_unique<CylinderWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, kR, Vec3{}, 1));
  s->add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{}, 1));
  double top = 0;
  for (std::size_t i = 0; i < start.p.size(); ++i) {
    s->add_particle(start.p.id[i], start.p.x_m[i], start.p.v_m_per_s[i], start.p.w_rad_s[i],
                    start.p.r_m[i], start.p.mat[i]);
    top = std::max(top, start.p.x_m[i].z + start.p.r_m[i]);
  }
  s->init();
  gas::CouplingParams cp;
  cp.grid = gas::AxiGrid(2, 48, kR, 0.0, 6 * top);  // cells of 2.5 d x 2.3 d (top / 8)
  cp.exchange.grain_diameter_m = kD;
  cp.pressure.bottom_inflow_m_per_s = u;
  cp.interval_steps = 20;
  gas::GasCoupling gc(cp);
  Blow b;
  b.bed_height_m = top;
  const auto n = static_cast<std::int64_t>(t_s / s->prm.dt_s);
  double sum = 0, zsum = 0;
  int count = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    s->step();
    gc.after_step(*s);
    if (k == 0) {  // the bed's mean porosity (the cells below its top), Ergun layer by layer
      const auto& g = gc.gas().grid();
      double ev = 0, v = 0;
      for (int jz = 0; jz < g.nz; ++jz) {
        double el = 0, vl = 0;
        for (int ir = 0; ir < g.nr; ++ir) {
          el += gc.gas().porosity()[g.index(ir, jz)] * g.volume(ir);
          vl += g.volume(ir);
        }
        if (el / vl < 0.999) b.ergun_layers_Pa += g.dz() * ergun_gradient(el / vl, u);
        if (g.z_centre(jz) + 0.5 * g.dz() <= top) {
          ev += el;
          v += vl;
        }
      }
      b.eps_bed = ev / v;
    }
    if (k > 2 * n / 3 && k % 20 == 0) {
      const auto& g = gc.gas().grid();
      double pv = 0, v = 0;
      for (int ir = 0; ir < g.nr; ++ir) {
        const std::size_t c = g.index(ir, 0);
        const double pc = gc.gas().pressure_Pa()[c];
        // the bottom face: half a cell below the centre along Darcy's gradient of the inflow
        const double pb = pc + 0.5 * g.dz() * u * kP0 / pc * kMu / gc.gas().permeability_m2()[c];
        pv += pb * g.volume(ir);
        v += g.volume(ir);
      }
      sum += pv / v - kP0;
      double z = 0;
      for (const Vec3& x : s->p.x_m) z += x.z;
      zsum += z / static_cast<double>(s->p.size());
      ++count;
    }
  }
  b.drop_Pa = sum / count;
  for (const Vec3& x : s->p.x_m) b.outside += x.z > 6 * top ? 1 : 0;
  b.mean_z_m = zsum / count;
  return b;
}

double ergun_drop(double eps, double u, double L) {
  return L * ergun_gradient(eps, u);
}

}  // namespace

TEST(GasFluidisation, BedHeldBelowErgunsMinimumVelocityLiftedAbove) {
  const auto bed = settled_bed(1500);
  double mass = 0, z0 = 0;
  for (std::size_t i = 0; i < bed->p.size(); ++i) {
    mass += bed->p.m_kg[i];
    z0 += bed->p.x_m[i].z;
  }
  z0 /= static_cast<double>(bed->p.size());
  const double W = mass * 9.81 / (std::numbers::pi * kR * kR);  // weight per area [Pa]
  const Blow slow = blow(*bed, 0.02, 0.01);                     // (to get the bed's porosity)
  // Ergun's u_mf at the bed's porosity: ergun_drop(eps, u_mf, L) = W
  double lo = 0, hi = 10;
  for (int it = 0; it < 100; ++it) {
    const double m = 0.5 * (lo + hi);
    (ergun_drop(slow.eps_bed, m, slow.bed_height_m) > W ? hi : lo) = m;
  }
  const double u_mf = 0.5 * (lo + hi);
  const Blow below = blow(*bed, 0.5 * u_mf, 0.05), above = blow(*bed, 1.5 * u_mf, 0.2);
  const double ergun_below = ergun_drop(slow.eps_bed, 0.5 * u_mf, slow.bed_height_m);
  std::printf("bed: eps %.4f, height %.4g m, W/A %.5g Pa, Ergun u_mf %.5g m/s\n", slow.eps_bed,
              slow.bed_height_m, W, u_mf);
  std::printf(
      "0.5 u_mf: drop %.5g Pa (Ergun %.5g at the mean porosity, %.5g layer by layer), "
      "mean height %.5g m (settled %.5g)\n",
      below.drop_Pa, ergun_below, below.ergun_layers_Pa, below.mean_z_m, z0);
  std::printf("1.5 u_mf: drop %.5g Pa (W/A %.5g), mean height %.5g m, %d grains above the grid\n",
              above.drop_Pa, W, above.mean_z_m, above.outside);
  // below: the bed stays (within a tenth of a grain) and the drop is Ergun's summed over the
  // deposited porosity of its layers (the radial variation within a layer is what is left: Ergun
  // is convex in eps, 5 %); the bed's mean porosity underestimates it (the porosity varies along
  // the bed: a convex law of a mean)
  EXPECT_LT(std::abs(below.mean_z_m - z0), 0.1 * kD);
  EXPECT_NEAR(below.drop_Pa / below.ergun_layers_Pa, 1, 0.05);
  EXPECT_LT(below.drop_Pa, 0.8 * W);
  // above: the bed lifts off; in a tube 10 grains wide it rises as a slug, so the drop averaged
  // over the window is not yet the steady W / A: it lies between the fixed bed's and W / A (+5 %)
  EXPECT_GT(above.mean_z_m, z0 + 2 * kD);
  EXPECT_GT(above.drop_Pa, below.drop_Pa);
  EXPECT_LT(above.drop_Pa, 1.05 * W);
  EXPECT_EQ(above.outside, 0);
}
