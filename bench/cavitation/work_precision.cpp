// Work-precision table of the bubble integrators: tolerance vs error vs steps
// vs run time for the implicit (msbdf, rk4imp, bsimp) and explicit (rkf45, rkck, rk8pd) GSL
// steppers on two problems, each against a reference run (rk8pd, rtol 1e-13):
//  collapse: 1 mm bubble in water with 100 Pa of gas, Keller-Miksis, to the first minimum
//            (R_min/R0 ~ 0.01, wall speed ~ 1 km/s); error = |R_min - R_min,ref| / R_min,ref.
//  nucleus:  0.1 um nucleus in 10 cSt oil under a 50 us half-sine dip to -0.1 MPa (below the Blake
//  threshold -0.14 MPa: bounded) (viscous
//            rate 4 mu/(rho R0^2) ~ 4e9 1/s: stiff); error = |R_max - R_max,ref| / R_max,ref.
//  collapse, Gilmore: the collapse problem with Gilmore's equation (Tait water).
// Usage: cavitation_work_precision   (prints a table; timing is wall time per solve)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "liquid/cavitation/bubble.hpp"

using namespace fj::liquid::cavitation;

namespace {

struct Problem {
  const char* name;
  BubbleParams b;
  Drive d;
  IntegrateOptions o;
  bool use_min;
};

Problem collapse() {
  Problem p{"collapse", {}, [](double) { return 1e5; }, {}, true};
  p.b.R0_m = 1e-3;
  p.b.rho_kg_per_m3 = 998;
  p.b.mu_Pa_s = 1e-3;
  p.b.sigma_N_per_m = 0.072;
  p.b.p_v_Pa = 2.3e3;
  p.b.c_m_per_s = 1480;
  p.b.kappa = 1.4;
  p.b.p_g0_Pa = 100;
  p.o.model = BubbleModel::KellerMiksis;
  p.o.t_end_s = 1e-3;
  p.o.stop_at_first_minimum = true;
  return p;
}

Problem nucleus() {
  Problem p{"nucleus",
            {},
            [](double t) {
              return t < 50e-6 ? 101325 - 2e5 * std::sin(std::numbers::pi * t / 50e-6) : 101325.0;
            },
            {},
            false};
  p.b.R0_m = 1e-7;
  p.b.rho_kg_per_m3 = 820;
  p.b.mu_Pa_s = 8.2e-3;
  p.b.sigma_N_per_m = 0.0201;
  p.b.p_v_Pa = 100;
  p.b.c_m_per_s = 968;
  p.b.p_g0_Pa = BubbleParams::equilibrium_gas_pressure(101325, 100, 0.0201, 1e-7);
  p.o.model = BubbleModel::KellerMiksis;
  p.o.t_end_s = 100e-6;
  return p;
}

/// The collapse problem with Gilmore's equation (Tait water, n = 7.15, B from c = 1480 m/s).
Problem collapse_gilmore() {
  Problem p = collapse();
  p.name = "collapse, Gilmore";
  p.o.model = BubbleModel::Gilmore;
  p.b.p_ref_Pa = 1e5;
  p.b.tait_n = 7.15;
  return p;
}

double value(const Problem& p, const BubbleResult& r) {
  return p.use_min ? r.R_min_m : r.R_max_m;
}

}  // namespace

int main() {
  std::printf(
      "| problem | stepper | rtol | rel. error | steps | rejected | rhs evals | time [ms] |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (Problem p : {collapse(), collapse_gilmore(), nucleus()}) {
    IntegrateOptions ro = p.o;
    ro.stepper = Stepper::rk8pd;
    ro.rtol = 1e-13;
    ro.atol = 1e-15;
    ro.max_steps = 50000000;
    const BubbleResult ref = integrate_bubble(p.b, p.d, p.b.R0_m, 0, ro);
    if (!ref.completed) {
      std::printf("reference for %s failed: %s\n", p.name, ref.message.c_str());
      return 1;
    }
    const double vref = value(p, ref);
    for (Stepper s : {Stepper::msbdf, Stepper::rk4imp, Stepper::bsimp, Stepper::rkf45,
                      Stepper::rkck, Stepper::rk8pd}) {
      for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
        IntegrateOptions o = p.o;
        o.stepper = s;
        o.rtol = tol;
        o.atol = tol * 1e-2;
        o.max_steps = 2000000;
        BubbleResult r;
        int reps = 0;
        const auto t0 = std::chrono::steady_clock::now();
        double el = 0;
        do {
          r = integrate_bubble(p.b, p.d, p.b.R0_m, 0, o);
          ++reps;
          el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        } while (el < 0.05 && reps < 200);
        if (!r.completed) {
          std::printf("| %s | %s | %.0e | stopped: %s | %lld | %lld | %lld | %.3f |\n", p.name,
                      to_string(s), tol, r.message.c_str(), static_cast<long long>(r.steps),
                      static_cast<long long>(r.failed_steps),
                      static_cast<long long>(r.rhs_evaluations), 1e3 * el / reps);
          continue;
        }
        std::printf("| %s | %s | %.0e | %.2e | %lld | %lld | %lld | %.3f |\n", p.name, to_string(s),
                    tol, std::abs(value(p, r) - vref) / vref, static_cast<long long>(r.steps),
                    static_cast<long long>(r.failed_steps),
                    static_cast<long long>(r.rhs_evaluations), 1e3 * el / reps);
      }
    }
    std::printf("| %s | reference rk8pd | 1e-13 | value %.10e m | %lld | | | |\n", p.name, vref,
                static_cast<long long>(ref.steps));
  }
  return 0;
}
