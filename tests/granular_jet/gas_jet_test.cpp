// The granular.jet run kind with the pore gas (granular/protocol/module.cpp, docs/gas.md), through
// the binary on the tiny bed of cases/granular/jet_ci.toml: the impact's energy balance books the
// work of the gas on the grains (a term as large as a third of the impact energy here), the
// pore-pressure snapshots are written at the requested fractions of the matched window, and
// snapshots without the gas are refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_binary.hpp"

using fj::test::run_focusjet;
using fj::test::scratch_dir;
using fj::test::source_path;

namespace {

const std::string kGas =
    " --set granular.gas=darcy --set granular.gas_cells_radial=3 --set granular.gas_cells_axial=40"
    " --set granular.gas_viscosity_scale=tube_ratio --set "
    "granular.gas_real_tube_diameter_m=14.2e-3";

TEST(GasJet, TheEnergyBalanceBooksTheGasWorkAndTheSnapshotsFallAtTheirTimes) {
  const std::string file = source_path("cases/granular/jet_ci.toml");
  const auto dir = scratch_dir("gasjet");
  const auto r = run_focusjet("-q --threads 1 run " + file + " -o " + dir.string() + kGas +
                              " --set granular_jet.gas_field_window_fractions=[0.5,0.1]");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  // the gas takes a share of the impact energy that an unbooked balance would miss ...
  const double taken = j.at("gas_energy_taken_fraction").get<double>();
  EXPECT_GT(taken, 0.05);
  EXPECT_NEAR(j.at("gas_work_since_stop_J").get<double>(),
              -taken * j.at("impact_kinetic_energy_J").get<double>(), 1e-20);
  // ... and the buckets plus the gas work close the balance to the scheme's first-order terms
  EXPECT_LT(std::abs(j.at("energy_balance_residual_fraction").get<double>()), 0.02);
  // snapshots in time order, each at the first step at or after its time
  const auto files = j.at("gas_field_snapshot_files");
  const auto times = j.at("gas_field_snapshot_times_after_stop_s");
  ASSERT_EQ(files.size(), 2u);
  ASSERT_EQ(times.size(), 2u);
  const double window = j.at("matched_window_s").get<double>();
  const double dt = j.at("stage_impact_time_s").get<double>() /
                    static_cast<double>(j.at("stage_impact_steps").get<std::int64_t>());
  const double want[] = {0.1 * window, 0.5 * window};
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(std::filesystem::exists(dir / files[k].get<std::string>()));
    const double t = std::stod(times[k].get<std::string>());
    EXPECT_GE(t, want[k] - 0.5 * dt);
    EXPECT_LT(t, want[k] + 1.01 * dt);
  }
  const auto bad =
      run_focusjet("check " + file + " --set granular_jet.gas_field_window_fractions=[0.5]");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("granular_jet.gas_field_window_fractions"), std::string::npos) << bad.err;
}

}  // namespace
