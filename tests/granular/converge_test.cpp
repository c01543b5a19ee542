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
