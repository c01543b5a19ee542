// `focusjet converge` on a liquid.jet case (liquid/jet/module.cpp: converge_jet):
// V_jet/U0 under combined refinement in space and time against the finest level. The errors fall
// monotonically at the scheme's order (second: piecewise-linear boundary elements, the marker
// spacing and the CFL step refined together); bad input is refused naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tests/support/run_binary.hpp"

namespace {

using fj::test::read_file;
using fj::test::run_focusjet;
using fj::test::source_path;

const std::string kJet = source_path("cases/liquid/jet.toml");

TEST(JetConverge, ErrorFallsAtSecondOrderUnderRefinement) {
  const auto dir = fj::test::scratch_dir("jet_converge");
  const auto r = run_focusjet("-q --threads 1 converge " + kJet +
                              " --set jet.measurement_time_s=2e-3"
                              " --set jet.converge_factors=[0.5,0.7071,1,1.4142] -o " +
                              dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream csv(read_file(dir / "converge.csv"));
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line.rfind("factor,", 0), 0u) << line;
  std::vector<double> f, err;
  while (std::getline(csv, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    ASSERT_EQ(c.size(), 10u) << line;
    EXPECT_EQ(c[6], "1") << "level did not reach the measurement time: " << line;
    f.push_back(std::stod(c[0]));
    err.push_back(c[8] == "nan" ? NAN : std::stod(c[8]));
  }
  ASSERT_EQ(f.size(), 4u);
  EXPECT_TRUE(std::isnan(err[3]));  // the finest level is the reference
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(err[k], err[k + 1]) << "level " << k;
    // observed order between successive levels (factor sqrt(2) apart); against the finest level
    // the last pair is biased high, so only the first two pairs are checked
    const double q = std::log(err[k] / err[k + 1]) / std::log(f[k + 1] / f[k]);
    EXPECT_GT(q, 1.5) << "level " << k;
    EXPECT_LT(q, 3.5) << "level " << k;
  }
  EXPECT_LT(err[2], 5e-3);  // the default resolution (factor 1) is within 0.5 % over 2 ms
  const std::string s = read_file(dir / "summary.json");
  EXPECT_NE(s.find("\"order_vjet\""), std::string::npos) << s;
}

TEST(JetConverge, NonImpulsiveForcingAndTooFewFactorsAreRefused) {
  auto r = run_focusjet("check " + kJet + " --set jet.bottom_forcing=impact");
  ASSERT_EQ(r.code, 0) << r.err;  // a valid run case ...
  const auto dir = fj::test::scratch_dir("jet_converge_bad");
  r = run_focusjet("-q converge " + kJet + " --set jet.bottom_forcing=impact -o " + dir.string());
  EXPECT_EQ(r.code, 2);  // ... but not a convergence study of the jet solver
  EXPECT_NE(r.err.find("jet.bottom_forcing"), std::string::npos) << r.err;
  // (another directory: the first holds the results of another case, which a run refuses)
  const auto dir2 = fj::test::scratch_dir("jet_converge_bad_factors");
  r = run_focusjet("-q converge " + kJet + " --set jet.converge_factors=[1,2] -o " + dir2.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("jet.converge_factors"), std::string::npos) << r.err;
}

}  // namespace
