// The trend of the granular V_jet/U0 with the number of grains across the tube, D_T/d, measured by
// the study of cases/granular/gap/ (docs/granular_jet.md, "What sets the granular V_jet/U0";
// Kobayashi, Pradipto & Tagawa, "Granular focused jet", Eq. 2 over the matched window, tube
// frame): the tube 14 and 20 grains across at L_G/D_T = 1.76 (the paper's 25 mm), d = 45 um,
// H = 30 mm, beds relaxed to 0.005 U0, three packings each (seeds 1, 2, 3), through the focusjet
// binary exactly as the study runs them (cases/granular/gap/grains_across_study.toml). Asserts the
// direction and the size of the difference of the means that the study measured, with twice the
// standard error of the difference over the seeds as the tolerance. Label slow: six runs of
// 4159 to 12127 grains, about 8 CPU-minutes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/run_binary.hpp"

using fj::test::run_focusjet;
using fj::test::scratch_dir;
using fj::test::source_path;
namespace fs = std::filesystem;

namespace {

struct Sample {
  double mean = 0, se = 0;  ///< mean and standard error over the seeds
};

Sample sample_of(const std::vector<double>& x) {
  Sample s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.se = std::sqrt(ss / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()));
  return s;
}

/// vjet_over_U0_matched of the three packings of one tube size, each run checked (status ok,
/// relax ended on its criterion).
std::vector<double> vjet_of_tube(int grains_across, const fs::path& dir) {
  const auto r = run_focusjet(
      "-q --threads 1 run " + source_path("cases/granular/gap/grains_across_study.toml") +
      " --set comparison.dem_tube_diameter_grains=" + std::to_string(grains_across) + " -o " +
      dir.string());
  EXPECT_EQ(r.code, 0) << r.err;
  std::vector<double> v;
  for (int seed = 0; seed < 3; ++seed) {
    const fs::path run = dir / "runs" / ("granular_LG25_H30_d45_r0" + std::to_string(seed));
    std::ifstream in(run / "summary.json");
    if (!in) {
      ADD_FAILURE() << "no summary in " << run;
      continue;
    }
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j.at("status"), "ok") << run;
    EXPECT_EQ(j.at("stage_relax_ended_by"), "criterion") << run;
    v.push_back(j.at("vjet_over_U0_matched").get<double>());
    std::printf("D_T/d = %d seed %d: V_jet/U0 (matched) = %.4f\n", grains_across, seed + 1,
                v.back());
  }
  return v;
}

}  // namespace

// The study's numbers (docs/granular_jet.md): mean V_jet/U0 over seeds 1-3 at 14 and 20 grains
// across (0.8254 and 1.0132: the jet is faster in the wider tube by 0.188 U0), and the standard
// error of their difference over the seeds (0.028).
constexpr double kMeasuredMean14 = 0.8254;
constexpr double kMeasuredMean20 = 1.0132;
constexpr double kMeasuredDiffSe = 0.0276;

TEST(GapTrend, VjetAgainstGrainsAcrossTheTubeAsTheStudyMeasured) {
  const fs::path dir = scratch_dir("gap_trend");
  const auto v14 = vjet_of_tube(14, dir / "d14");
  const auto v20 = vjet_of_tube(20, dir / "d20");
  ASSERT_EQ(v14.size(), 3u);
  ASSERT_EQ(v20.size(), 3u);
  const Sample s14 = sample_of(v14), s20 = sample_of(v20);
  const double diff = s20.mean - s14.mean, measured = kMeasuredMean20 - kMeasuredMean14;
  const double tol = 2 * kMeasuredDiffSe;
  std::printf(
      "mean V_jet/U0: 14 d %.4f (s.e. %.4f), 20 d %.4f (s.e. %.4f); 20 d - 14 d = %+.4f "
      "(study: %+.4f), tolerance 2 s.e. = %.4f\n",
      s14.mean, s14.se, s20.mean, s20.se, diff, measured, tol);
  // direction: the sign the study found
  EXPECT_GT(diff * measured, 0) << "the trend with D_T/d changed direction";
  // size: within twice the standard error of the difference over the study's seeds
  EXPECT_NEAR(diff, measured, tol);
}
