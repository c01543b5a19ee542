// Validation of the cavitation number of the paper's cases (the coupled jet is
// in test_validation.cpp, slow). Paper tube (14.2 mm) and oil (KF-96L-10cs, 0.82 g/cm^3 as the
// paper lists it, and 0.935 g/cm^3, standard 10 cSt PDMS), H = 110 and 150 mm, L_G = 20-100 mm.
// Ca = (p_r - p_v)/(rho a L_G) (Pan et al. 2017, PNAS 114) with a = U0/tau, tau from material
// data, not fitted, with two impact models: the Hertz contact of the hemispherical glass bottom on
// the steel floor with the tube + contents as one mass (Johnson, Contact Mechanics, sec. 11.1;
// liquid/cavitation/impact.hpp), and the tube's own impact, that contact in series with the
// bottom shell's stiffness (Reissner 1946) driving the tube coupled to the liquid column
// (liquid/cavitation/tube_impact.hpp; the case's model). Asserted: Ca equals its definition; tau
// lies in the range of each model; and Ca < 1 at every fill, at both H and both densities. That
// last one is the documented gap to the paper (docs/cavitation.md): the paper's change near
// L_G = 60 mm at H = 110 mm would need tau ~ 0.7 ms, so "Ca crosses 1 between 50 and 80 mm" does
// not hold with either duration. The printed lines give Ca at 60 mm, the fill where Ca = 1 and the
// tau the paper's crossing would need.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "liquid/cavitation/check.hpp"

namespace {

fj::Case jet_case(double H, double L, double rho, const std::string& impact_model) {
  const std::vector<std::string> sets = {
      "scene.drop_height_m=" + std::to_string(H), "scene.fill_height_m=" + std::to_string(L),
      "liquid.density_kg_per_m3=" + std::to_string(rho), "impact.model=" + impact_model};
  return fj::load_case(
      std::filesystem::path(FOCUSJET_SOURCE_DIR) / "cases/liquid/jet_cavitation.toml", sets,
      fj::registry().schema());
}

}  // namespace

/// Ca at every fill of the paper grid with the impact duration of `model`, whose duration lies in
/// [tau_lo_s, tau_hi_s].
void expect_ca_below_one_at_every_fill(const std::string& model, double tau_lo_s, double tau_hi_s) {
  for (double H : {0.11, 0.15})
    for (double rho : {820.0, 935.0})
      for (double L : {0.02, 0.025, 0.04, 0.05, 0.06, 0.08, 0.1}) {
        const fj::liquid::cavitation::CavitationCheck k =
            fj::liquid::cavitation::cavitation_check(jet_case(H, L, rho, model));
        const double a = k.U0_m_per_s / k.impact_duration_s;
        EXPECT_NEAR(k.cavitation_number, (101325.0 - 100.0) / (rho * a * L),
                    1e-9 * k.cavitation_number);
        EXPECT_GT(k.impact_duration_s, tau_lo_s) << model;
        EXPECT_LT(k.impact_duration_s, tau_hi_s) << model;
        EXPECT_LT(k.cavitation_number, 1.0) << model << ", H = " << H << ", L_G = " << L;
        if (L == 0.06)
          std::printf(
              "%s: H = %.0f mm, rho = %.0f: tau = %.1f us, Ca(60 mm) = %.3f; Ca = 1 at L_G = "
              "~%.1f mm; the paper's crossing at 60 mm would need tau = %.2f ms\n",
              model.c_str(), H * 1e3, rho, k.impact_duration_s * 1e6, k.cavitation_number,
              k.cavitation_number * L * 1e3, k.impact_duration_s / k.cavitation_number * 1e3);
      }
}

TEST(CavitationValidation, HertzDurationGivesCaBelowOneAtEveryFill) {
  // Hertz glass on steel, tube and contents one rigid mass: tens of microseconds
  expect_ca_below_one_at_every_fill("hertz", 50e-6, 120e-6);
}

TEST(CavitationValidation, TheTubesOwnImpactGivesCaBelowOneAtEveryFill) {
  // the bottom shell in series with the contact, the column coupled: 1.4-1.6 times the Hertz
  // pulse (docs/cavitation.md, "The impact from the tube itself"), still far below ~0.7 ms
  expect_ca_below_one_at_every_fill("tube", 90e-6, 150e-6);
}
