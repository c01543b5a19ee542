// Pore-gas verification against Terzaghi's consolidation series (granular/gas/terzaghi.hpp): the
// series itself against the early-time image solution, the solver's error and its observed order
// in the grid (2: cell-centred finite volumes) and in the step (1: backward Euler), the radial
// independence of the r-z solution, the mass balance, and the case file through the binary
// (pore_pressure.csv, summary keys, bad input refused with exit 2).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "granular/gas/terzaghi.hpp"
#include "tests/support/run_binary.hpp"

using namespace fj::granular::gas;
using fj::test::run_focusjet;
using fj::test::scratch_dir;
using fj::test::source_path;

namespace {

/// Least-squares slope of log(err) against log(h).
double slope(const std::vector<double>& h, const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(h.size());
  for (std::size_t k = 0; k < h.size(); ++k) {
    const double x = std::log(h[k]), y = std::log(err[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

// At small T the bed is semi-infinite seen from the top, and the closed bottom is its mirror:
// (p - p0) / dp = erfc((1 - zeta) / (2 sqrt T)) + erfc((1 + zeta) / (2 sqrt T)) (+ images
// of order erfc(3 / (2 sqrt T))). An independent check of the series.
TEST(GasTerzaghi, SeriesMatchesImageSolutionAtEarlyTimes) {
  for (double T : {0.002, 0.01, 0.03})
    for (double zeta : {0.0, 0.3, 0.7, 0.9, 0.99}) {
      const double s = 2 * std::sqrt(T);
      const double image = std::erfc((1 - zeta) / s) + std::erfc((1 + zeta) / s) -
                           std::erfc((3 - zeta) / s) - std::erfc((3 + zeta) / s);
      EXPECT_NEAR(terzaghi_fraction(zeta, T), image, 1e-12) << "T " << T << " zeta " << zeta;
    }
  // late time: the first term alone, 1 - 4/pi cos(pi zeta / 2) exp(-pi^2 T / 4)
  const double T = 1.0, pi = std::acos(-1.0);
  EXPECT_NEAR(terzaghi_fraction(0.0, T), 1 - 4 / pi * std::exp(-pi * pi / 4), 1e-8);
}

// Grid study at a step small enough that the time error is below the grid's: second order.
TEST(GasTerzaghi, SecondOrderInTheGrid) {
  std::vector<double> h, err;
  for (int nz : {10, 20, 40}) {
    TerzaghiSetup s;
    s.nz = nz;
    s.dt_time_factor = 2e-6;
    s.time_factors = {0.05, 0.1, 0.2};
    const TerzaghiResult r = run_terzaghi(s);
    h.push_back(1.0 / nz);
    err.push_back(r.err_max_rel);
    std::printf("nz %d: max |p - p_T| / dp = %.4e, rms %.4e\n", nz, r.err_max_rel, r.err_rms_rel);
  }
  const double order = slope(h, err);
  std::printf("grid order %.3f\n", order);
  EXPECT_GT(order, 1.8);
  EXPECT_LT(order, 2.3);
  EXPECT_LT(err.back(), 2e-3);
}

// Step study on a fine grid (grid error ~1e-6 dp): first order.
TEST(GasTerzaghi, FirstOrderInTheStep) {
  std::vector<double> h, err;
  for (double dT : {4e-3, 2e-3, 1e-3, 5e-4}) {
    TerzaghiSetup s;
    s.nz = 200;
    s.dt_time_factor = dT;
    s.time_factors = {0.1, 0.2, 0.5, 1.0};
    const TerzaghiResult r = run_terzaghi(s);
    h.push_back(dT);
    err.push_back(r.err_max_rel);
    std::printf("dT %.1e: max |p - p_T| / dp = %.4e\n", dT, r.err_max_rel);
  }
  const double order = slope(h, err);
  std::printf("step order %.3f\n", order);
  EXPECT_GT(order, 0.9);
  EXPECT_LT(order, 1.15);
}

// The r-z solution does not depend on r (the tube wall and the axis are impermeable), and the
// gas content changes by the flux through the top alone.
TEST(GasTerzaghi, RadiallyUniformAndMassConserving) {
  TerzaghiSetup a, b;
  a.nr = 1;
  b.nr = 5;
  const TerzaghiResult ra = run_terzaghi(a), rb = run_terzaghi(b);
  ASSERT_EQ(ra.profiles.size(), rb.profiles.size());
  for (std::size_t k = 0; k < ra.profiles.size(); ++k) {
    EXPECT_LT(rb.profiles[k].radial_spread_Pa, 1e-9 * a.pressure_step_Pa);
    for (std::size_t j = 0; j < ra.profiles[k].p_Pa.size(); ++j)
      EXPECT_NEAR(ra.profiles[k].p_Pa[j], rb.profiles[k].p_Pa[j], 1e-8 * a.pressure_step_Pa);
  }
  EXPECT_LT(ra.mass_balance_rel, 1e-9);
  EXPECT_LT(rb.mass_balance_rel, 1e-9);
}

// The case file through the binary: the table at the five time factors and the summary keys.
TEST(GasTerzaghi, CaseWritesTableAndSummary) {
  const auto dir = scratch_dir("terzaghi");
  const auto r = run_focusjet("-q run " + source_path("cases/verification/gas_terzaghi.toml") +
                              " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  const double c = j.at("consolidation_coefficient_m2_per_s").get<double>();
  const double L = j.at("bed_height_m").get<double>();
  EXPECT_NEAR(c,
              j.at("permeability_m2").get<double>() * j.at("initial_pressure_Pa").get<double>() /
                  (1.81e-5 * j.at("porosity").get<double>()),
              1e-12 * c);
  EXPECT_GT(j.at("pressure_step_Pa").get<double>(), 0);
  EXPECT_LT(j.at("error_max_rel").get<double>(), 1e-2);
  std::ifstream csv(dir / "pore_pressure.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("t_s,z_m,p_Pa", 0), 0u) << line;
  std::vector<double> times;
  while (std::getline(csv, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (times.empty() || std::abs(t - times.back()) > 1e-12 * t) times.push_back(t);
  }
  const std::vector<double> T = {0.05, 0.1, 0.2, 0.5, 1.0};
  ASSERT_EQ(times.size(), T.size());
  for (std::size_t k = 0; k < T.size(); ++k) EXPECT_NEAR(times[k] * c / (L * L), T[k], 1e-9);
  std::filesystem::remove_all(dir);
}

// Bad input: refused with exit 2 naming the key and its allowed range.
TEST(GasTerzaghi, BadInputRefused) {
  const std::string file = source_path("cases/verification/gas_terzaghi.toml");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"granular.gas_viscosity_Pa_s=0", "granular.gas_viscosity_Pa_s"},
      {"granular.gas_viscosity_Pa_s=-1e-5", "granular.gas_viscosity_Pa_s"},
      {"granular.gas_ambient_pressure_Pa=0", "granular.gas_ambient_pressure_Pa"},
      {"granular.gas_terzaghi_pressure_step_Pa=1000", "granular.gas_terzaghi_pressure_step_Pa"},
      {"granular.gas_terzaghi_pressure_step_Pa=0", "granular.gas_terzaghi_pressure_step_Pa"},
      {"granular.gas_cells_axial=5000", "granular.gas_cells_axial"},
      {"granular.gas_cells_radial=1000", "granular.gas_cells_radial"},
      {"granular.gas_terzaghi_time_factors=[0.05,0.1234567]", "granular.gas_terzaghi_time_factors"},
      {"granular.gas=darcy", "granular.gas"},  // (a fixed bed: no grains to couple)
  };
  for (const auto& [set, key] : bad) {
    const auto r = run_focusjet("-q check " + file + " --set '" + set + "'");
    EXPECT_EQ(r.code, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << set << ": " << r.err;
    EXPECT_NE(r.err.find("allowed"), std::string::npos) << set << ": " << r.err;
  }
}
