// The pore gas coupled to the DEM engine (granular/gas/coupling.hpp): a grain falling through
// the still gas of a closed column reaches the isolated sphere's terminal velocity (Schiller &
// Naumann drag, within the drag law's dilute tail and the share of its cells' gas it entrains),
// the gas content changes only through the open top, and the gas force on the grains is minus what
// the cells receive; the granular.jet run kind with granular.gas = "darcy" through the binary.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "granular/gas/coupling.hpp"
#include "granular/system.hpp"
#include "tests/support/run_binary.hpp"

using namespace fj::granular;
using fj::test::run_focusjet;
using fj::test::scratch_dir;
using fj::test::source_path;

namespace {

constexpr double kPI = std::numbers::pi;

gas::CouplingParams column(int interval) {
  gas::CouplingParams c;
  c.grid = gas::AxiGrid(2, 40, 1e-3, 0.0, 30e-3);
  c.exchange.grain_diameter_m = 45e-6;
  c.interval_steps = interval;
  return c;
}

}  // namespace

TEST(GasCoupling, FallingGrainReachesTheSpheresTerminalVelocity) {
  SystemParams prm;
  prm.dt_s = 1e-5;
  prm.model = "hertz/mindlin/none/none";
  System s(prm);
  Material glass;
  s.add_material(glass);
  const double d = 45e-6, r = 0.5 * d;
  s.add_particle(0, {0.2e-3, 0.1e-3, 25e-3}, {}, {}, r, 0);
  s.init();
  gas::GasCoupling gc(column(10));
  const double tau = glass.density_kg_per_m3 * d * d / (18 * 1.81e-5);  // Stokes relaxation
  const auto n = static_cast<std::int64_t>(std::ceil(7 * tau / prm.dt_s));
  double chi_max = 0, fz_sum = 0, rz_sum = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    s.step();
    gc.after_step(s);
    for (double c : gc.coefficients().chi) chi_max = std::max(chi_max, c);
    fz_sum = gc.grain_force_z_N();
    rz_sum = gc.cell_reaction_z_N();
  }
  EXPECT_LT(std::abs(fz_sum + rz_sum), 1e-13 * std::abs(fz_sum));
  // the sphere's terminal velocity: m g = 3 pi mu d v (1 + 0.15 Re^0.687) (the model has no
  // hydrostatic gas gradient, so no buoyancy)
  const double m = glass.density_kg_per_m3 * kPI / 6 * d * d * d, mu = 1.81e-5, rho = 1.204;
  double a = 0, b = 10;
  for (int it = 0; it < 200; ++it) {
    const double v = 0.5 * (a + b), re = rho * d * v / mu;
    (3 * kPI * mu * d * v * (1 + 0.15 * std::pow(re, 0.687)) > m * 9.81 ? b : a) = v;
  }
  const double v_t = 0.5 * (a + b), v = -s.p.v_m_per_s[0].z;
  const double tail = 1 / (0.5 + std::atan(262.5 * 0.2) / kPI) - 1;
  std::printf("terminal velocity %.6g m/s, sphere %.6g m/s, chi_max %.3g, tail %.3g\n", v, v_t,
              chi_max, tail);
  // (a lone grain entrains chi ~ phi 3/2 f (h / d)^2 ~ 0.03 of its cells' gas at most)
  EXPECT_LT(chi_max, 0.03);
  EXPECT_GT(v / v_t, 1 - 1e-3);  // (e^-7 of the approach is left: 1e-3)
  EXPECT_LT(v / v_t, 1 + tail + chi_max + 1e-3);
  EXPECT_LT(std::hypot(s.p.v_m_per_s[0].x, s.p.v_m_per_s[0].y), 1e-3 * v);
}

// The coupling interval: the speed of a grain accelerating through the gas at t = tau (the
// Stokes relaxation time) converges to that of the gas exchanged every DEM step at first order
// in the interval n dt (the force is held over the interval), below n dt / (2 tau).
TEST(GasCoupling, CouplingIntervalIsFirstOrder) {
  const double d = 45e-6, tau = 2500.0 * d * d / (18 * 1.81e-5), dt = tau / 1500;
  auto speed_at_tau = [&](int n) {
    SystemParams prm;
    prm.dt_s = dt;
    prm.model = "hertz/mindlin/none/none";
    prm.skin_m = 10e-3;  // (no list rebuild, which would re-interpolate the held force)
    System s(prm);
    s.add_material(Material{});
    s.add_particle(0, {0.2e-3, 0.1e-3, 25e-3}, {}, {}, 0.5 * d, 0);
    s.init();
    gas::GasCoupling gc(column(n));
    for (int k = 0; k < 1500; ++k) {
      s.step();
      gc.after_step(s);
    }
    return -s.p.v_m_per_s[0].z;
  };
  const double ref = speed_at_tau(1);
  std::vector<double> h, err;
  for (int n : {100, 50, 25}) {
    const double v = speed_at_tau(n);
    h.push_back(n * dt / tau);
    err.push_back(std::abs(v / ref - 1));
    std::printf("interval %d steps (%.4g tau): v(tau) = %.8g m/s, rel. diff %.3e\n", n,
                n * dt / tau, v, err.back());
  }
  const double order = std::log(err[0] / err[2]) / std::log(h[0] / h[2]);
  std::printf("order in the interval %.3f\n", order);
  EXPECT_GT(order, 0.85);
  EXPECT_LT(order, 1.15);
  // a force held over the interval lags by half of it: the relative error is below n dt / (2 tau)
  for (std::size_t k = 0; k < h.size(); ++k) EXPECT_LT(err[k], 0.5 * h[k]);
}

// A granular.jet run with the pore gas (tiny bed, through the binary): it runs, the summary has
// the gas entries, and a grid that does not cover the tube or cells smaller than a grain are
// refused with exit 2.
TEST(GasCoupling, JetCaseWithGasRunsAndBadGridsAreRefused) {
  const std::string file = source_path("cases/granular/jet_ci.toml");
  const auto bad1 = run_focusjet("check " + file +
                                 " --set granular.gas=darcy --set granular.gas_grid_height_m=1e-3");
  EXPECT_EQ(bad1.code, 2) << bad1.err;
  EXPECT_NE(bad1.err.find("granular.gas_grid_height_m"), std::string::npos) << bad1.err;
  const auto bad2 = run_focusjet("check " + file +
                                 " --set granular.gas=darcy --set granular.gas_cells_radial=100");
  EXPECT_EQ(bad2.code, 2) << bad2.err;
  EXPECT_NE(bad2.err.find("granular.gas_cells_radial"), std::string::npos) << bad2.err;
  const auto dir = scratch_dir("jetgas");
  const auto r = run_focusjet("-q --threads 1 run " + file + " -o " + dir.string() +
                              " --set granular.gas=darcy --set granular.gas_cells_radial=3"
                              " --set granular.gas_cells_axial=40"
                              " --set granular.gas_viscosity_scale=tube_ratio"
                              " --set granular.gas_real_tube_diameter_m=14.2e-3");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("gas_model").get<std::string>(), "darcy");
  EXPECT_GT(j.at("gas_exchanges").get<std::int64_t>(), 0);
  EXPECT_GT(j.at("gas_pressure_max_Pa").get<double>(), 101325.0);
  EXPECT_LT(j.at("gas_cfl_max").get<double>(), 1.0);
  // the grains' axial gas force against the cells', every exchange of the run
  EXPECT_LT(j.at("gas_action_reaction_max_rel").get<double>(), 1e-12);
  // the pressure gradient against the bottom's and the open top's pressure (docs/gas.md)
  EXPECT_LT(j.at("gas_pressure_identity_max_rel").get<double>(), 1e-12);
  EXPECT_EQ(j.at("gas_top_pressure_impulse_z_N_s").get<double>(), 0.0);
  EXPECT_NE(j.at("gas_impulse_on_grains_z_N_s").get<double>(), 0.0);
  // the cells' state at the end: 3 x 40 rows, the pressures within the summary's range
  std::ifstream field(dir / "gas_field.csv");
  std::string line;
  std::getline(field, line);
  EXPECT_EQ(line.rfind("r_m,z_m,p_Pa,porosity", 0), 0u) << line;
  int rows = 0;
  while (std::getline(field, line)) {
    std::istringstream ls(line);
    double rc = 0, z = 0, p = 0;
    char comma = 0;
    ls >> rc >> comma >> z >> comma >> p;
    EXPECT_GT(rc, 0);
    EXPECT_GT(z, 0);
    EXPECT_GE(p, j.at("gas_pressure_min_Pa").get<double>() - 1e-6);
    EXPECT_LE(p, j.at("gas_pressure_max_Pa").get<double>() + 1e-6);
    ++rows;
  }
  EXPECT_EQ(rows, 3 * 40);
  // the scaled tube: the viscosity times the real tube's diameter over the DEM tube's
  EXPECT_NEAR(j.at("gas_viscosity_factor").get<double>(), 14.2e-3 / 0.45e-3, 1e-12);
  EXPECT_NEAR(j.at("gas_viscosity_effective_Pa_s").get<double>(), 1.81e-5 * 14.2e-3 / 0.45e-3,
              1e-15);
  std::filesystem::remove_all(dir);
}
