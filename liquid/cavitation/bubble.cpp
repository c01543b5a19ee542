// focusjet cavitation: bubble dynamics (see bubble.hpp for the models and their sources).
#include "liquid/cavitation/bubble.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_gamma.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace fj::liquid::cavitation {

BubbleModel bubble_model_from(const std::string& name) {
  if (name == "rayleigh_plesset") return BubbleModel::RayleighPlesset;
  if (name == "keller_miksis") return BubbleModel::KellerMiksis;
  if (name == "gilmore") return BubbleModel::Gilmore;
  throw std::invalid_argument("unknown bubble model '" + name +
                              "' (allowed: rayleigh_plesset, keller_miksis, gilmore)");
}

const char* to_string(BubbleModel m) {
  switch (m) {
    case BubbleModel::RayleighPlesset:
      return "rayleigh_plesset";
    case BubbleModel::KellerMiksis:
      return "keller_miksis";
    case BubbleModel::Gilmore:
      return "gilmore";
  }
  return "?";
}

double Tait::density(double p_Pa) const {
  return rho0_kg_per_m3 * std::pow((p_Pa + B_Pa) / (p0_Pa + B_Pa), 1.0 / n);
}

double Tait::sound_speed(double p_Pa) const {
  return std::sqrt(n * (p_Pa + B_Pa) / density(p_Pa));
}

double Tait::enthalpy(double p_from_Pa, double p_to_Pa) const {
  // n (p0+B)/((n-1) rho0) [x_to^m - x_from^m], m = (n-1)/n, x = (p+B)/(p0+B), written with expm1
  // and log1p so that it keeps its relative accuracy when p_to - p_from << p + B.
  const double m = (n - 1.0) / n, A = p0_Pa + B_Pa;
  const double xf = (p_from_Pa + B_Pa) / A;
  const double r = std::expm1(m * std::log1p((p_to_Pa - p_from_Pa) / (p_from_Pa + B_Pa)));
  return A / (m * rho0_kg_per_m3) * std::pow(xf, m) * r;
}

Tait tait_of(const BubbleParams& b) {
  if (b.tait_B_Pa > 0) return {b.rho_kg_per_m3, b.p_ref_Pa, b.tait_B_Pa, b.tait_n};
  return Tait::from_sound_speed(b.rho_kg_per_m3, b.c_m_per_s, b.p_ref_Pa, b.tait_n);
}

Stepper stepper_from(const std::string& name) {
  for (Stepper s : {Stepper::msbdf, Stepper::rk4imp, Stepper::bsimp, Stepper::rkf45, Stepper::rkck,
                    Stepper::rk8pd})
    if (name == to_string(s)) return s;
  throw std::invalid_argument("unknown stepper '" + name +
                              "' (allowed: msbdf, rk4imp, bsimp, rkf45, rkck, rk8pd)");
}

const char* to_string(Stepper s) {
  switch (s) {
    case Stepper::msbdf:
      return "msbdf";
    case Stepper::rk4imp:
      return "rk4imp";
    case Stepper::bsimp:
      return "bsimp";
    case Stepper::rkf45:
      return "rkf45";
    case Stepper::rkck:
      return "rkck";
    case Stepper::rk8pd:
      return "rk8pd";
  }
  return "?";
}

bool is_implicit(Stepper s) {
  return s == Stepper::msbdf || s == Stepper::rk4imp || s == Stepper::bsimp;
}

double BubbleParams::wall_pressure_static(double R_m) const {
  return p_g0_Pa * std::pow(R0_m / R_m, 3.0 * kappa) + p_v_Pa - 2.0 * sigma_N_per_m / R_m;
}

double minnaert_omega(const BubbleParams& b) {
  const double k = 3.0 * b.kappa * b.p_g0_Pa - 2.0 * b.sigma_N_per_m / b.R0_m;
  return std::sqrt(k / (b.rho_kg_per_m3 * b.R0_m * b.R0_m));
}

Blake blake_threshold(double R0_m, double p0_Pa, double p_v_Pa, double sigma_N_per_m) {
  const double pg0 = BubbleParams::equilibrium_gas_pressure(p0_Pa, p_v_Pa, sigma_N_per_m, R0_m);
  const double Rc = R0_m * std::sqrt(3.0 * pg0 * R0_m / (2.0 * sigma_N_per_m));
  return {Rc, p_v_Pa - 4.0 * sigma_N_per_m / (3.0 * Rc)};
}

double rayleigh_constant() {
  return gsl_sf_beta(5.0 / 6.0, 0.5) / std::sqrt(6.0);
}

double rayleigh_collapse_time(double R0_m, double rho, double dp_Pa) {
  return R0_m * std::sqrt(rho / dp_Pa) * rayleigh_constant();
}

double bubble_acceleration(BubbleModel m, const BubbleParams& b, double R, double V, double p_inf) {
  const double rho = b.rho_kg_per_m3, mu = b.mu_Pa_s, sigma = b.sigma_N_per_m;
  const double p_gas = b.p_g0_Pa * std::pow(b.R0_m / R, 3.0 * b.kappa);
  const double p_B = p_gas + b.p_v_Pa - 2.0 * sigma / R - 4.0 * mu * V / R;
  if (m == BubbleModel::RayleighPlesset) return (p_B - p_inf) / (rho * R) - 1.5 * V * V / R;
  // dp_B/dt = D - 4 mu R''/R (Keller-Miksis and Gilmore), solved for R''.
  const double D =
      -3.0 * b.kappa * p_gas * V / R + 2.0 * sigma * V / (R * R) + 4.0 * mu * V * V / (R * R);
  if (m == BubbleModel::Gilmore) {
    const Tait T = tait_of(b);
    // Outside the Tait liquid (p <= -B): no state; the stepper retries with a smaller step.
    if (!(p_B + T.B_Pa > 0.0) || !(p_inf + T.B_Pa > 0.0))
      return std::numeric_limits<double>::quiet_NaN();
    const double H = T.enthalpy(p_inf, p_B);
    const double rho_B = T.density(p_B), C = T.sound_speed(p_B);
    const double lhs_g = (1.0 - V / C) * (R + 4.0 * mu / (rho_B * C));
    const double rhs_g = (1.0 + V / C) * H + (1.0 - V / C) * R * D / (C * rho_B) -
                         1.5 * (1.0 - V / (3.0 * C)) * V * V;
    return rhs_g / lhs_g;
  }
  // Keller-Miksis.
  const double c = b.c_m_per_s;
  const double lhs = (1.0 - V / c) * R + 4.0 * mu / (rho * c);
  const double rhs =
      (1.0 + V / c) * (p_B - p_inf) / rho + R * D / (rho * c) - 1.5 * (1.0 - V / (3.0 * c)) * V * V;
  return rhs / lhs;
}

namespace {

struct OdeContext {
  const BubbleParams* b;
  const Drive* p_inf;
  BubbleModel model;
  double t_ref;
  std::int64_t evals = 0;
};

int rhs(double t, const double y[], double f[], void* params) {
  auto* c = static_cast<OdeContext*>(params);
  ++c->evals;
  const double R = y[0], V = y[1];
  if (!(R > 0.0) || !std::isfinite(R) || !std::isfinite(V)) return GSL_FAILURE;  // retry smaller
  f[0] = V;
  f[1] = bubble_acceleration(c->model, *c->b, R, V, (*c->p_inf)(t));
  return std::isfinite(f[1]) ? GSL_SUCCESS : GSL_FAILURE;
}

double drive_rate(const OdeContext& c, double t) {
  const double dt = 1e-7 * c.t_ref;
  return ((*c.p_inf)(t + dt) - (*c.p_inf)(t - dt)) / (2.0 * dt);
}

int jacobian(double t, const double y[], double* dfdy, double dfdt[], void* params) {
  auto* c = static_cast<OdeContext*>(params);
  const BubbleParams& b = *c->b;
  const double R = y[0], V = y[1];
  if (!(R > 0.0) || !std::isfinite(R) || !std::isfinite(V)) return GSL_FAILURE;
  dfdy[0] = 0.0;
  dfdy[1] = 1.0;
  if (c->model == BubbleModel::RayleighPlesset) {
    // Analytic Jacobian of R'' = (p_B - p_inf)/(rho R) - 3 V^2/(2 R).
    const double rho = b.rho_kg_per_m3, mu = b.mu_Pa_s, sigma = b.sigma_N_per_m;
    const double p_inf = (*c->p_inf)(t);
    const double p_gas = b.p_g0_Pa * std::pow(b.R0_m / R, 3.0 * b.kappa);
    const double p_B = p_gas + b.p_v_Pa - 2.0 * sigma / R - 4.0 * mu * V / R;
    const double dpB_dR =
        -3.0 * b.kappa * p_gas / R + 2.0 * sigma / (R * R) + 4.0 * mu * V / (R * R);
    const double dpB_dV = -4.0 * mu / R;
    dfdy[2] = dpB_dR / (rho * R) - (p_B - p_inf) / (rho * R * R) + 1.5 * V * V / (R * R);
    dfdy[3] = dpB_dV / (rho * R) - 3.0 * V / R;
    dfdt[0] = 0.0;
    dfdt[1] = -drive_rate(*c, t) / (rho * R);
  } else {
    // Keller-Miksis and Gilmore: central finite differences (2 evaluations per column).
    const double p_inf = (*c->p_inf)(t);
    const double hR = 1e-7 * R, hV = 1e-7 * (std::abs(V) + R / c->t_ref);
    const auto A = [&](double r, double v, double p) {
      return bubble_acceleration(c->model, b, r, v, p);
    };
    dfdy[2] = (A(R + hR, V, p_inf) - A(R - hR, V, p_inf)) / (2.0 * hR);
    dfdy[3] = (A(R, V + hV, p_inf) - A(R, V - hV, p_inf)) / (2.0 * hV);
    const double dp = drive_rate(*c, t);
    const double hp = 1e-7 * (std::abs(p_inf) + 1e3);
    dfdt[0] = 0.0;
    dfdt[1] = (A(R, V, p_inf + hp) - A(R, V, p_inf - hp)) / (2.0 * hp) * dp;
  }
  return GSL_SUCCESS;
}

const gsl_odeiv2_step_type* step_type(Stepper s) {
  switch (s) {
    case Stepper::msbdf:
      return gsl_odeiv2_step_msbdf;
    case Stepper::rk4imp:
      return gsl_odeiv2_step_rk4imp;
    case Stepper::bsimp:
      return gsl_odeiv2_step_bsimp;
    case Stepper::rkf45:
      return gsl_odeiv2_step_rkf45;
    case Stepper::rkck:
      return gsl_odeiv2_step_rkck;
    case Stepper::rk8pd:
      return gsl_odeiv2_step_rk8pd;
  }
  return gsl_odeiv2_step_rkf45;
}

/// Quintic Hermite interpolant of R on one step from values, first and second derivatives.
struct Hermite5 {
  double y0, d0, a0, y1, d1, a1, h;
  double value(double s) const {
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    return y0 * (1 - 10 * s3 + 15 * s4 - 6 * s5) + h * d0 * (s - 6 * s3 + 8 * s4 - 3 * s5) +
           h * h * a0 * (0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5) +
           h * h * a1 * (0.5 * s3 - s4 + 0.5 * s5) + h * d1 * (-4 * s3 + 7 * s4 - 3 * s5) +
           y1 * (10 * s3 - 15 * s4 + 6 * s5);
  }
  double slope(double s) const {  // d/dt
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s;
    return (y0 * (-30 * s2 + 60 * s3 - 30 * s4) + h * d0 * (1 - 18 * s2 + 32 * s3 - 15 * s4) +
            h * h * a0 * (s - 4.5 * s2 + 6 * s3 - 2.5 * s4) +
            h * h * a1 * (1.5 * s2 - 4 * s3 + 2.5 * s4) + h * d1 * (-12 * s2 + 28 * s3 - 15 * s4) +
            y1 * (30 * s2 - 60 * s3 + 30 * s4)) /
           h;
  }
};

template <class F>
double bisect(F f, double lo, double hi) {
  double flo = f(lo);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double fm = f(mid);
    if ((fm < 0) == (flo < 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

struct DriverDeleter {
  void operator()(gsl_odeiv2_driver* d) const { gsl_odeiv2_driver_free(d); }
};

/// Event refinement independent of the main stepper's step size: the bracketing step [t0, t1] is
/// re-integrated from (t0, y0) with rk8pd in 32 sub-intervals and the event is located by the
/// quintic Hermite interpolant of the sub-interval that brackets it. `g(H, s)` is the event
/// function on a sub-interval. Returns false (keep the coarse estimate) if the re-integration
/// fails.
template <class G>
bool refine_event(gsl_odeiv2_system* sys, const double scale_abs[2], double rtol, double atol,
                  double t0, const double y0[2], double t1, G g, double& t_ev, double y_ev[2]) {
  std::unique_ptr<gsl_odeiv2_driver, DriverDeleter> d(
      gsl_odeiv2_driver_alloc_scaled_new(sys, gsl_odeiv2_step_rk8pd, (t1 - t0) / 64, atol,
                                         std::min(rtol, 1e-10), 1.0, 0.0, scale_abs));
  if (!d) return false;
  gsl_odeiv2_driver_set_nmax(d.get(), 100000);
  const int K = 32;
  double t = t0, y[2] = {y0[0], y0[1]}, f[2];
  if (sys->function(t, y, f, sys->params) != GSL_SUCCESS) return false;
  for (int k = 1; k <= K; ++k) {
    const double ta = t, ya[2] = {y[0], y[1]}, fa[2] = {f[0], f[1]};
    const double tb = t0 + (t1 - t0) * k / K;
    if (gsl_odeiv2_driver_apply(d.get(), &t, tb, y) != GSL_SUCCESS) return false;
    if (sys->function(t, y, f, sys->params) != GSL_SUCCESS) return false;
    const Hermite5 H{ya[0], ya[1], fa[1], y[0], y[1], f[1], t - ta};
    if ((g(H, 0.0) < 0) != (g(H, 1.0) < 0)) {
      const double s = bisect([&](double x) { return g(H, x); }, 0.0, 1.0);
      t_ev = ta + s * (t - ta);
      y_ev[0] = H.value(s);
      y_ev[1] = H.slope(s);
      return true;
    }
  }
  return false;
}

}  // namespace

BubbleResult integrate_bubble(const BubbleParams& b, const Drive& p_inf, double R_init_m,
                              double V_init_m_per_s, const IntegrateOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  BubbleResult res;
  const double p_ref = std::max({std::abs(b.p_g0_Pa), 2.0 * b.sigma_N_per_m / b.R0_m, 1e3});
  OdeContext ctx{&b, &p_inf, opt.model, b.R0_m * std::sqrt(b.rho_kg_per_m3 / p_ref)};
  gsl_odeiv2_system sys{rhs, jacobian, 2, &ctx};
  const double scale_abs[2] = {b.R0_m, b.R0_m / ctx.t_ref};
  const double h0 = opt.h0_s > 0 ? opt.h0_s : 1e-6 * ctx.t_ref;
  std::unique_ptr<gsl_odeiv2_driver, DriverDeleter> drv(gsl_odeiv2_driver_alloc_scaled_new(
      &sys, step_type(opt.stepper), h0, opt.atol, opt.rtol, 1.0, 0.0, scale_abs));
  if (!drv) throw std::runtime_error("GSL could not allocate the ODE driver");
  gsl_set_error_handler_off();

  double t = 0.0, h = h0;
  double y[2] = {R_init_m, V_init_m_per_s};
  double f[2];
  if (rhs(t, y, f, &ctx) != GSL_SUCCESS) {
    res.message = "initial state is not valid (R <= 0 or non-finite acceleration)";
    return res;
  }
  res.R_max_m = res.R_min_m = R_init_m;
  res.max_wall_speed_m_per_s = std::abs(V_init_m_per_s);
  if (opt.record) {
    res.t_s.push_back(t);
    res.R_m.push_back(y[0]);
    res.V_m_per_s.push_back(y[1]);
  }
  bool stopped = false;
  while (t < opt.t_end_s) {
    if (drv->e->count >= static_cast<unsigned long>(opt.max_steps)) {
      res.message = "step limit " + std::to_string(opt.max_steps) +
                    " reached at t = " + std::to_string(t) + " s (R = " + std::to_string(y[0]) +
                    " m)";
      break;
    }
    const double t0 = t, y0[2] = {y[0], y[1]}, f0[2] = {f[0], f[1]};
    const int st = gsl_odeiv2_evolve_apply(drv->e, drv->c, drv->s, &sys, &t, opt.t_end_s, &h, y);
    if (st != GSL_SUCCESS) {
      res.message = std::string("GSL ") + to_string(opt.stepper) + " failed (" + gsl_strerror(st) +
                    ") at t = " + std::to_string(t) + " s, h = " + std::to_string(h) +
                    " s, R = " + std::to_string(y[0]) + " m";
      break;
    }
    if (rhs(t, y, f, &ctx) != GSL_SUCCESS) {
      res.message = "state became invalid at t = " + std::to_string(t) + " s";
      break;
    }
    const double hs = t - t0;
    const Hermite5 H{y0[0], y0[1], f0[1], y[0], y[1], f[1], hs};
    // Local minimum of R inside the step (R' from - to +).
    if (y0[1] < 0.0 && y[1] >= 0.0 && hs > 0) {
      const double s = bisect([&](double x) { return H.slope(x); }, 0.0, 1.0);
      double tm = t0 + s * hs, Rm = std::min(H.value(s), std::min(y0[0], y[0]));
      double ye[2];
      // Minima whose bracketing wall speeds are at the tolerance's noise level (an explicit
      // stepper at its stability limit flips the sign of R' every step) are not refined.
      const double v_noise = 1e3 * opt.atol * scale_abs[1];
      if (std::max(std::abs(y0[1]), std::abs(y[1])) > v_noise &&
          refine_event(
              &sys, scale_abs, opt.rtol, opt.atol, t0, y0, t,
              [](const Hermite5& h5, double x) { return h5.slope(x); }, tm, ye))
        Rm = ye[0];
      if (res.minima_t_s.size() < opt.max_minima) {
        res.minima_t_s.push_back(tm);
        res.minima_R_m.push_back(Rm);
      }
      if (Rm < res.R_min_m) {
        res.R_min_m = Rm;
        res.t_R_min_s = tm;
      }
      if (opt.stop_at_first_minimum) {
        t = tm;
        y[0] = Rm;
        y[1] = 0.0;
        res.message = "stopped at the first minimum of R";
        stopped = true;
      }
    }
    if (!stopped && opt.stop_radius_m > 0 && y[0] <= opt.stop_radius_m && hs > 0) {
      const double s = bisect([&](double x) { return H.value(x) - opt.stop_radius_m; }, 0.0, 1.0);
      t = t0 + s * hs;
      y[1] = H.slope(s);
      const double Rs = opt.stop_radius_m;
      double te, ye[2];
      if (refine_event(
              &sys, scale_abs, opt.rtol, opt.atol, t0, y0, t0 + hs,
              [Rs](const Hermite5& h5, double x) { return h5.value(x) - Rs; }, te, ye)) {
        t = te;
        y[1] = ye[1];
      }
      y[0] = opt.stop_radius_m;
      res.message = "stopped at the stop radius";
      stopped = true;
    }
    res.R_max_m = std::max(res.R_max_m, y[0]);
    if (!stopped) res.R_min_m = std::min(res.R_min_m, y[0]);
    res.max_wall_speed_m_per_s = std::max(res.max_wall_speed_m_per_s, std::abs(y[1]));
    if (opt.record) {
      res.t_s.push_back(t);
      res.R_m.push_back(y[0]);
      res.V_m_per_s.push_back(y[1]);
    }
    if (stopped) break;
  }
  res.completed = stopped || t >= opt.t_end_s;
  res.t_final_s = t;
  res.R_final_m = y[0];
  res.V_final_m_per_s = y[1];
  res.steps = static_cast<std::int64_t>(drv->e->count);
  res.failed_steps = static_cast<std::int64_t>(drv->e->failed_steps);
  res.rhs_evaluations = ctx.evals;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace fj::liquid::cavitation
