// The comparison study's plan (coupling/study.hpp): the typed jobs of a case, without running
// them: which media run at which point, which runs start from another run's prepared state, and
// the main job's grid at the paper's size.
#include "coupling/study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "common/registry.hpp"

namespace {

namespace fs = std::filesystem;
using fj::coupling::Medium;
using fj::coupling::StudyJob;

const fs::path kQuick = fs::path(FOCUSJET_SOURCE_DIR) / "cases/comparison/figures_quick.toml";

std::vector<StudyJob> plan(const std::vector<std::string>& sets = {}) {
  const fj::Case c = fj::load_case(kQuick, sets, fj::registry().schema());
  return fj::coupling::plan_study(c, fs::path("runs") / "plan");
}

std::string value_of(const StudyJob& j, const std::string& key) {
  for (const auto& o : j.overrides)
    if (o.key == key) return o.value;
  return "";
}

long count(const std::vector<StudyJob>& jobs, Medium m) {
  return std::count_if(jobs.begin(), jobs.end(), [&](const StudyJob& j) { return j.medium == m; });
}

TEST(StudyPlan, MainJobIsAtThePapersSizeWithThreeSeedsPerPoint) {
  const auto jobs = plan();
  // DEM: 3 L_G x 2 H x 3 seeds, every one in the 20-grain tube with N >= 9000.
  EXPECT_EQ(count(jobs, Medium::granular), 18);
  for (const auto& j : jobs) {
    if (!fj::coupling::is_granular(j.medium)) continue;
    EXPECT_GE(j.dem.n_particles, 9000) << j.name;
    EXPECT_NEAR(j.dem.tube_diameter_m / j.pt.particle_diameter_m, 20.0, 1e-9) << j.name;
  }
  std::set<std::string> seeds;
  for (const auto& j : jobs) {
    if (j.medium == Medium::granular) seeds.insert(value_of(j, "granular.seed"));
  }
  EXPECT_EQ(seeds.size(), 3u);
  // The flat surface on the same three packings at 25 mm, from their settled state.
  EXPECT_EQ(count(jobs, Medium::granular_flat), 3);
  for (const auto& j : jobs)
    if (j.medium == Medium::granular_flat) {
      ASSERT_GE(j.depends, 0);
      EXPECT_EQ(jobs[j.depends].medium, Medium::granular);
      EXPECT_EQ(j.start_stage, "settle");
      EXPECT_EQ(value_of(j, "granular.meniscus"), "flat");
      EXPECT_EQ(value_of(j, "granular.seed"), value_of(jobs[j.depends], "granular.seed"));
    }
  // Liquid: impulsive at H = 30 mm, cavitating at 110 mm, at the four fill heights.
  EXPECT_EQ(count(jobs, Medium::liquid), 4);
  EXPECT_EQ(count(jobs, Medium::liquid_cavitation), 4);
  EXPECT_EQ(count(jobs, Medium::field), 4);
}

TEST(StudyPlan, EachPreparedBedServesTheOtherDropHeight) {
  const auto jobs = plan();
  for (const auto& j : jobs) {
    if (j.medium != Medium::granular) continue;
    if (j.pt.drop_height_m == 0.030) {
      EXPECT_EQ(j.depends, -1) << j.name;
      continue;
    }
    ASSERT_GE(j.depends, 0) << j.name;
    const StudyJob& p = jobs[j.depends];
    EXPECT_EQ(p.pt.fill_height_m, j.pt.fill_height_m);
    EXPECT_EQ(value_of(p, "granular.seed"), value_of(j, "granular.seed"));
    EXPECT_EQ(j.start_stage, "withdraw");
    EXPECT_NE(
        value_of(j, "granular_jet.from_checkpoint").find(p.name + "/checkpoints/withdraw.restart"),
        std::string::npos)
        << value_of(j, "granular_jet.from_checkpoint");
  }
}

TEST(StudyPlan, TheGasRunsAreTheDryBedsAgainFromTheirPreparedPackings) {
  EXPECT_EQ(count(plan({"comparison.gas_reference=false"}), Medium::granular_gas), 0);
  const auto jobs = plan({"comparison.gas_reference=true"});
  EXPECT_EQ(count(jobs, Medium::granular_gas), count(jobs, Medium::granular));
  std::set<std::string> dry_beds;
  for (const auto& j : jobs) {
    if (j.medium != Medium::granular_gas) continue;
    ASSERT_GE(j.depends, 0) << j.name;
    const StudyJob& p = jobs[j.depends];
    // the preparing (first-H) run of the same L_G, d and seed: the same packing as its dry twin
    EXPECT_EQ(p.medium, Medium::granular) << j.name;
    EXPECT_EQ(p.depends, -1) << j.name;
    EXPECT_EQ(p.pt.fill_height_m, j.pt.fill_height_m);
    EXPECT_EQ(p.pt.particle_diameter_m, j.pt.particle_diameter_m);
    EXPECT_EQ(value_of(p, "granular.seed"), value_of(j, "granular.seed"));
    EXPECT_EQ(j.start_stage, "withdraw");
    EXPECT_NE(value_of(j, "granular_jet.from_checkpoint").find(p.name + "/checkpoints/"),
              std::string::npos);
    EXPECT_EQ(value_of(j, "granular.gas"), "darcy");
    EXPECT_EQ(value_of(j, "granular.gas_viscosity_scale"), "tube_ratio");
    EXPECT_EQ(std::stod(value_of(j, "granular.gas_real_tube_diameter_m")), 14.2e-3);
    EXPECT_EQ(value_of(j, "granular_jet.gas_field_window_fractions"), "[0.02,0.25,1]");
    EXPECT_EQ(j.name.rfind("granular_gas_", 0), 0u) << j.name;
    dry_beds.insert(j.name.substr(std::string("granular_gas").size()));
  }
  // one gas run per dry run, at the same point
  for (const auto& j : jobs) {
    if (j.medium == Medium::granular) {
      EXPECT_EQ(dry_beds.count(j.name.substr(std::string("granular").size())), 1u) << j.name;
    }
  }
}

TEST(StudyPlan, ACavitatingRunCarriesItsTwinOnlyWhereNoImpulsiveRunIsPlanned) {
  auto jobs = plan();
  for (const auto& j : jobs) {
    if (j.medium == Medium::liquid_cavitation) {
      EXPECT_EQ(value_of(j, "jet.compare_with_impulse"), "true") << j.name;
    }
  }
  // With impulsive runs at 110 mm too, the cavitating runs leave the twin to them.
  jobs = plan({"comparison.liquid_drop_heights_m=[0.03,0.11]"});
  EXPECT_EQ(count(jobs, Medium::liquid), 8);
  for (const auto& j : jobs) {
    if (j.medium == Medium::liquid_cavitation) {
      EXPECT_EQ(value_of(j, "jet.compare_with_impulse"), "false") << j.name;
    }
  }
}

TEST(StudyPlan, GranularFillHeightsAreASubset) {
  const auto jobs = plan({"comparison.granular_fill_heights_m=[0.05]"});
  for (const auto& j : jobs) {
    if (j.medium == Medium::granular) {
      EXPECT_EQ(j.pt.fill_height_m, 0.05) << j.name;
    }
  }
  EXPECT_EQ(count(jobs, Medium::granular), 6);
}

TEST(StudyPlan, TheEstimateCountsAPreparedBedOnce) {
  const fj::Case c = fj::load_case(kQuick, {}, fj::registry().schema());
  const auto [lo, hi] = fj::coupling::estimate_study_seconds(c, fj::registry(), 1);
  EXPECT_GT(lo, 0);
  EXPECT_GE(hi, lo);
  // Without the reuse every H prepares its own bed: the estimate grows.
  const fj::Case n =
      fj::load_case(kQuick, {"comparison.reuse_packing=false"}, fj::registry().schema());
  EXPECT_GT(fj::coupling::estimate_study_seconds(n, fj::registry(), 1).first, lo);
}

}  // namespace
