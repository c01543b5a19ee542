// `focusjet converge` draws the study's converge.csv into converge.png with the one plotter,
// analysis/plot_converge.py (Debian's /usr/bin/python3): the solvers only write the table. The
// plotter recognises the four tables by their columns (pressure impulse, liquid jet, DEM impact,
// DEM jet) and refuses anything else with a non-zero exit, writing no PNG.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;
using fj::test::read_file;
using fj::test::run_focusjet;
using fj::test::scratch_dir;

bool is_png(const fs::path& p) {
  return fs::exists(p) && read_file(p).rfind("\x89PNG", 0) == 0;
}

/// Runs analysis/plot_converge.py on `table` written to <name>.csv; returns its exit status.
int plot(const fs::path& dir, const std::string& name, const std::string& table) {
  { std::ofstream(dir / (name + ".csv")) << table; }
  const std::string cmd = std::string("/usr/bin/python3 ") + FOCUSJET_SOURCE_DIR +
                          "/analysis/plot_converge.py " + (dir / (name + ".csv")).string() + " " +
                          (dir / (name + ".png")).string() + " 2>" +
                          (dir / (name + ".err")).string();
  return std::system(cmd.c_str());
}

TEST(ConvergePlot, TheConvergeCommandDrawsTheTable) {
  const fs::path dir = scratch_dir("converge_plot");
  const auto r = run_focusjet("-q converge " + std::string(FOCUSJET_SOURCE_DIR) +
                              "/cases/verification/chung_ooi_test1.toml -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "converge.csv"));
  EXPECT_TRUE(is_png(dir / "converge.png"));
  EXPECT_NE(read_file(dir / "summary.json").find("\"converge_plot\": \"converge.png\""),
            std::string::npos);
}

TEST(ConvergePlot, EveryStudysTableIsDrawnAndOthersAreRefused) {
  const fs::path dir = scratch_dir("converge_plot_tables");
  EXPECT_EQ(plot(dir, "impulse",
                 "order,h_over_R,dofs,f,err_f,err_profile,err_profile_r_below_0.9R,assembly_s,"
                 "solve_s\n1,0.1,100,0.5,1e-3,1e-2,1e-2,0.1,0.1\n1,0.05,400,0.5,2e-4,3e-3,3e-3,"
                 "0.2,0.2\n2,0.1,300,0.5,1e-5,1e-4,1e-4,0.1,0.1\n"),
            0);
  EXPECT_EQ(plot(dir, "liquid_jet",
                 "factor,surface_elements,cfl,min_spacing_over_R,markers_final,steps,reached,"
                 "vjet_over_U0,err_vjet_rel,run_s\n0.5,40,0.2,0.02,90,100,1,1.50,4e-2,1\n1,80,"
                 "0.1,0.01,180,200,1,1.52,1e-2,4\n2,160,0.05,0.005,360,400,1,1.53,nan,16\n"),
            0);
  EXPECT_EQ(plot(dir, "dem_impact",
                 "dt_over_rayleigh_time,dt_s,steps_per_contact,peak_force_N,contact_time_s,"
                 "restitution,err_peak_force_rel,err_contact_time_rel,err_restitution_abs,run_s\n"
                 "0.2,1e-8,50,1,1e-6,0.9,1e-3,2e-3,1e-3,0.1\n0.1,5e-9,100,1,1e-6,0.9,2e-4,5e-4,"
                 "1e-4,0.2\n0.05,2.5e-9,200,1,1e-6,0.9,0,0,0,0.4\n"),
            0);
  EXPECT_EQ(plot(dir, "dem_jet",
                 "dt_over_rayleigh_time,dt_s,vjet_over_U0,impulse_ratio_meniscus_over_bottom,"
                 "err_vjet_rel,err_impulse_ratio_rel,energy_balance_residual_fraction,"
                 "dissipated_energy_fraction,run_s\n0.2,1e-8,1,0.8,1e-2,2e-2,0,0.5,10\n0.1,5e-9,"
                 "1,0.8,3e-3,4e-3,0,0.5,20\n0.05,2.5e-9,1,0.8,nan,nan,0,0.5,40\n"),
            0);
  for (const char* name : {"impulse", "liquid_jet", "dem_impact", "dem_jet"})
    EXPECT_TRUE(is_png(dir / (std::string(name) + ".png"))) << name;
  EXPECT_NE(plot(dir, "unknown", "a,b\n1,2\n"), 0);
  EXPECT_FALSE(fs::exists(dir / "unknown.png"));
  EXPECT_NE(read_file(dir / "unknown.err").find("not those of a focusjet convergence table"),
            std::string::npos);
  EXPECT_NE(plot(dir, "empty", "order,dofs\n"), 0);
}

}  // namespace
