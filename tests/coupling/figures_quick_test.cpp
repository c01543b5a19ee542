// `focusjet figures --quick` end to end (label slow: minutes): the default comparison study, every
// figure of docs/comparison.md, and a report whose claims table covers every claim of the paper.
#include <gtest/gtest.h>

#include "tests/support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;

TEST(FiguresQuick, WritesEveryFigureAndTheClaimsTable) {
  const auto dir = fj::test::scratch_dir("figures_quick");
  const auto r = fj::test::run_focusjet("-q figures --quick -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* f : {"fig3", "fig5", "fig6", "fig7", "fig8", "fig_liquid_cavitation",
                        "fig_liquid_contact_angle", "fig2_liquid_sequence",
                        "fig4_granular_sequence", "fig_error_runtime", "fig_gas_pore_pressure"}) {
    EXPECT_TRUE(fs::exists(dir / (std::string(f) + ".png"))) << f;
    EXPECT_TRUE(fs::exists(dir / (std::string(f) + ".svg"))) << f;
  }
  const std::string rep = fj::test::read_file(dir / "report.md");
  for (const char* claim :
       {"liquid alpha ~ 1.95", "granular V_jet/U0 ~ 2", "granular V_jet/U0 falls past ~50 mm",
        "liquid rise past ~60 mm", "I_m/I_b falls with depth", "flat granular surface"})
    EXPECT_NE(rep.find(claim), std::string::npos) << claim << "\n" << rep;
  // The liquid points of the quick study are converged jets: alpha is a number, not "no run".
  EXPECT_EQ(rep.find("| liquid alpha ~ 1.95 for 20 < L_G <= 60 mm | no run"), std::string::npos);
}

}  // namespace
