// focusjet converge on the Chung & Ooi test 1 impact (cases/verification/chung_ooi_test1.toml):
// the dt sweep's errors against the elastic Hertz solution decrease at second order, as velocity
// Verlet (second order), the sampled force peak (quadratic about the maximum) and the linearly
// interpolated zero crossings of the overlap predict.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_binary.hpp"

using fj::test::run_focusjet;
using fj::test::scratch_dir;
using fj::test::source_path;

namespace {

struct Row {
  double frac, err_f, err_t, err_e;
};

std::vector<Row> read_csv(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("dt_over_rayleigh_time,", 0), 0u) << line;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(v.size(), 10u);
    if (v.size() == 10u) rows.push_back({v[0], v[6], v[7], v[8]});
  }
  return rows;
}

}  // namespace

TEST(GranularConverge, ImpactDtSweepErrorsDecreaseAtSecondOrder) {
  const auto dir = scratch_dir("converge");
  const auto r =
      run_focusjet("-q --threads 1 converge " +
                   source_path("cases/verification/chung_ooi_test1.toml") + " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv(dir / "converge.csv");
  ASSERT_EQ(rows.size(), 6u);  // the default sweep 0.2 .. 0.00625 T_R, halving
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("converge_reference"), "elastic Hertz solution");
  // contact time: smooth in dt, each halving divides the error by about 4
  EXPECT_NEAR(j.at("order_contact_time").get<double>(), 2.0, 0.2);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double q = rows[k - 1].err_t / rows[k].err_t;
    EXPECT_GT(q, 3.0) << rows[k].frac;
    EXPECT_LT(q, 5.5) << rows[k].frac;
  }
  // peak force and restitution: second order with a sampling phase that varies from level to
  // level, so the least-squares order, not each ratio
  EXPECT_NEAR(j.at("order_peak_force").get<double>(), 2.0, 0.5);
  EXPECT_GT(j.at("order_restitution").get<double>(), 1.5);
  // at the case's own dt (0.02 T_R) all three are within 1e-4 of Hertz
  for (const auto& row : rows)
    if (row.frac <= 0.025) {
      EXPECT_LT(row.err_f, 1e-4) << row.frac;
      EXPECT_LT(row.err_t, 1e-4) << row.frac;
      EXPECT_LT(row.err_e, 1e-4) << row.frac;
    }
  std::filesystem::remove_all(dir);
}

// focusjet converge on the granular jet (a CI-size bed, 0.05 ms after impact): one preparation at
// the case's dt, then the impact from that state at 0.2 / 0.1 / 0.05 T_R against the finest. On
// this bed I_m/I_b converges (the coarser error is the larger), and the energy-balance residual
// falls with dt within the engine's first-order bound |r| < 0.5 dt / T_R. V_jet/U0 is not yet a
// jet here (negative: the surface still falls) and is seeded by roundoff: two builds that differ
// only in the order of the force sums give values 2-5 % apart at 0.1 ms, more than
// the dt errors, and at 0.05 ms errors of 9.8e-4 / 1.7e-4 in one and 8.8e-4 / 8.7e-4 in the
// other. So for V_jet/U0 the test asserts only that the sweep agrees to 1 %, not an order.
TEST(GranularConverge, JetDtSweepTableAgainstRunTime) {
  const auto dir = scratch_dir("converge_jet");
  const auto r = run_focusjet(
      "-q --threads 1 converge " + source_path("cases/granular/jet_ci.toml") + " -o " +
      dir.string() +
      " --set granular.n_particles=800 --set granular_jet.measurement_time_s=5e-5"
      " --set granular_jet.vjet_window_s=5e-5 --set granular_jet.settle_max_time_s=2e-3"
      " --set granular_jet.slice_times_s=[2e-5]");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "converge.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("dt_over_rayleigh_time,dt_s,vjet_over_U0,", 0), 0u) << line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 9u) << line;
    rows.push_back(v);
  }
  ASSERT_EQ(rows.size(), 3u);
  const double fr[] = {0.2, 0.1, 0.05};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(rows[k][0], fr[k]);
    for (double x : rows[k]) EXPECT_TRUE(std::isfinite(x));
    EXPECT_LT(std::abs(rows[k][6]), 0.5 * fr[k]) << "energy residual at " << fr[k];
  }
  EXPECT_EQ(rows[2][4], 0.0);  // the reference level
  EXPECT_EQ(rows[2][5], 0.0);
  EXPECT_GT(rows[0][4], 0.0);  // V_jet/U0: the sweep agrees to 1 % (see above)
  EXPECT_LT(rows[0][4], 0.01);
  EXPECT_GT(rows[1][4], 0.0);
  EXPECT_LT(rows[1][4], 0.01);
  EXPECT_GT(rows[0][5], rows[1][5]);  // I_m/I_b: 0.2 T_R further from the finest than 0.1 T_R
  EXPECT_GT(rows[1][5], 0.0);
  EXPECT_GT(std::abs(rows[0][6]), std::abs(rows[1][6]));  // residual falls with dt
  EXPECT_GT(std::abs(rows[1][6]), std::abs(rows[2][6]));
  std::ifstream js(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_NEAR(j.at("reference_vjet_over_U0").get<double>(), rows[2][2], 1e-9);  // (CSV: 9 digits)
  EXPECT_NE(j.at("converge_reference").get<std::string>().find("finest"), std::string::npos);
}
