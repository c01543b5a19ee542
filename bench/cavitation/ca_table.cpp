// Cavitation number Ca = (p_r - p_v)/(rho a L_G) of the paper's tube and oil:
// Ca and St against L_G for H = 110 and 150 mm, for the oil density of the paper (820 kg/m^3) and
// of standard 10 cSt PDMS (935 kg/m^3), with the case's impact model (default: Hertz contact), and
// the L_G where Ca crosses 1 (bisection on L_G; the Hertz mass includes the contents).
// Usage: cavitation_ca_table [path/to/cases/liquid/cavitation.toml] [--set key=value ...]
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "liquid/cavitation/check.hpp"

int main(int argc, char** argv) {
  std::string file = FOCUSJET_SOURCE_DIR "/cases/liquid/cavitation.toml";
  std::vector<std::string> extra;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc)
      extra.push_back(argv[++i]);
    else
      file = a;
  }
  const auto check = [&](double H, double rho, double L) {
    std::vector<std::string> s = extra;
    s.push_back("scene.drop_height_m=" + std::to_string(H));
    s.push_back("liquid.density_kg_per_m3=" + std::to_string(rho));
    s.push_back("scene.fill_height_m=" + std::to_string(L));
    return fj::liquid::cavitation::cavitation_check(
        fj::load_case(file, s, fj::registry().schema()));
  };
  std::printf("| H [mm] | rho [kg/m^3] | L_G [mm] | tau [us] | a = U0/tau [m/s^2] | Ca | St |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (double H : {0.110, 0.150})
    for (double rho : {820.0, 935.0})
      for (double L : {0.02, 0.04, 0.05, 0.06, 0.08, 0.10}) {
        const auto k = check(H, rho, L);
        std::printf("| %.0f | %.0f | %.0f | %.1f | %.4g | %.3f | %.3f |\n", H * 1e3, rho, L * 1e3,
                    k.impact_duration_s * 1e6, k.impact_acceleration_m_per_s2, k.cavitation_number,
                    k.strouhal_number);
      }
  std::printf(
      "\n| H [mm] | rho [kg/m^3] | L_G where Ca = 1 [mm] | tau there [us] |\n|---|---|---|---|\n");
  for (double H : {0.110, 0.150})
    for (double rho : {820.0, 935.0}) {
      double lo = 1e-4, hi = 1.0;  // Ca decreases with L_G
      if (check(H, rho, hi).cavitation_number > 1) {
        std::printf("| %.0f | %.0f | > 1000 | |\n", H * 1e3, rho);
        continue;
      }
      for (int i = 0; i < 60; ++i) {
        const double m = std::sqrt(lo * hi);
        (check(H, rho, m).cavitation_number > 1 ? lo : hi) = m;
      }
      std::printf("| %.0f | %.0f | %.2f | %.1f |\n", H * 1e3, rho, 0.5 * (lo + hi) * 1e3,
                  check(H, rho, 0.5 * (lo + hi)).impact_duration_s * 1e6);
    }
  return 0;
}
