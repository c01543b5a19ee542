// focusjet: free-surface potential-flow jet (see jet.hpp).
#include "liquid/jet/jet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include <gsl/gsl_sf_bessel.h>

#include "liquid/jet/bem.hpp"

namespace fj::liquid::jet {

namespace {

struct Rates {
  std::vector<double> dr, dz, dphi;   // marker velocity and D phi / Dt
  std::vector<double> ur, uz, kappa;  // fluid velocity, curvature
  double umax = 0;
};

double min_spacing(const Curve& c) {
  double h = 1e300;
  for (std::size_t i = 1; i < c.size(); ++i)
    h = std::min(h, std::hypot(c.r[i] - c.r[i - 1], c.z[i] - c.z[i - 1]));
  return h;
}

BemProblem problem(const JetParams& p, const Curve& c, const std::vector<double>& phi) {
  BemProblem b;
  b.R = p.R_m;
  b.image_bottom = p.image_bottom;
  b.surface.resize(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) b.surface[i] = {c.r[i], c.z[i]};
  b.phi_s = phi;
  const std::size_t n = c.size();
  const double hcl = std::hypot(c.r[n - 1] - c.r[n - 2], c.z[n - 1] - c.z[n - 2]);
  b.wall_z = wall_nodes_z(c.z.back(), hcl, p.wall_h_over_R * p.R_m, p.wall_far_h_over_R * p.R_m,
                          p.wall_far_depth_over_R * p.R_m);
  b.bottom_nodes = std::max(8, static_cast<int>(std::ceil(1.0 / p.wall_h_over_R)));
  return b;
}

double bottom_w(const JetParams& p, double t) {
  return p.bottom_velocity ? p.bottom_velocity(t) : 0.0;
}

/// Effective gravity in the tube frame: g after the stop plus the tube's deceleration.
double gravity_eff(const JetParams& p, double t) {
  return p.gravity_m_per_s2 + (p.tube_acceleration ? p.tube_acceleration(t) : 0.0);
}

/// phi' = phi - w z on the surface (the uniform bottom piston w e_z taken out).
std::vector<double> reduced_phi(const Curve& c, const std::vector<double>& phi, double w) {
  std::vector<double> q(phi);
  if (w != 0)
    for (std::size_t i = 0; i < q.size(); ++i) q[i] -= w * c.z[i];
  return q;
}

/// d^2 phi / dn^2 = du_n/dn on the surface [1/s] from Laplace's equation in surface coordinates,
/// laplacian = phi_nn + (div n) phi_n + (1/r) d/ds (r phi_s), so phi_nn = -(div n) q - phi_ss -
/// (t_r / r) phi_s (-> -(div n) q - 2 phi_ss on the axis). The uniform piston w z has none. The
/// contact-line marker takes its neighbour's value, as for the curvature.
std::vector<double> normal_strain_rate(const Curve& c, const Geometry& g,
                                       const std::vector<double>& q, const std::vector<double>& d1,
                                       const std::vector<double>& d2) {
  const std::size_t n = c.size();
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double lap_s = c.r[i] > 0 ? d2[i] + g.tr[i] * d1[i] / c.r[i] : 2 * d2[i];
    v[i] = -g.kappa[i] * q[i] - lap_s;
  }
  if (n >= 3) v.back() = v[n - 2];
  return v;
}

/// The angle in the liquid at the contact line between the wall below it and the contact-line
/// element [rad] (90 deg: the surface meets the wall at right angles; 0: it runs up along the
/// wall, the zero-angle wetting meniscus), and that element's length h [m].
double contact_line_angle(const Curve& c, double* h = nullptr) {
  const std::size_t n = c.size();
  const double dr = c.r[n - 2] - c.r[n - 1], dz = c.z[n - 2] - c.z[n - 1];
  const double len = std::hypot(dr, dz);
  if (h) *h = len;
  return std::acos(std::clamp(-dz / len, -1.0, 1.0));
}

/// The Cox-Voinov speed of the advancing contact line of c (jet.contact_line = "cox_voinov").
double advancing_speed(const JetParams& p, const Curve& c) {
  double h = 0;
  const double theta = contact_line_angle(c, &h);
  // L = h / 2, no shorter than a quarter of the smallest spacing (a sliver element left by a
  // merge before the redistribution; run_jet asserts lambda < 0.05 h_min, so L > 5 lambda).
  const double L = std::max(0.5 * h, 0.25 * p.h_min_over_R * p.R_m);
  return cox_voinov_speed_m_per_s(theta, p.theta_rad, p.sigma_N_per_m, p.dynamic_viscosity_Pa_s, L,
                                  p.slip_length_m);
}

Rates rates(const JetParams& p, const Curve& c, const std::vector<double>& phi, double t) {
  const double w = bottom_w(p, t);
  const std::vector<double> phr = reduced_phi(c, phi, w);
  const BemSolution sol = solve(problem(p, c, phr));
  const Geometry g = geometry(c);
  std::vector<double> dphi, d2;
  derivatives(g.s, phr, false, dphi, d2);
  const double geff = gravity_eff(p, t);
  const std::size_t n = c.size();
  Rates k;
  k.dr.resize(n);
  k.dz.resize(n);
  k.dphi.resize(n);
  k.ur.resize(n);
  k.uz.resize(n);
  k.kappa = g.kappa;
  // The one-sided 5-point curvature at the contact-line marker is noisy where the interface
  // kinks at the wall; the marker takes its neighbour's curvature (documented in docs/jet.md).
  if (c.size() >= 3) k.kappa.back() = k.kappa[c.size() - 2];
  const std::vector<double> pnn = p.kinematic_viscosity_m2_per_s > 0
                                      ? normal_strain_rate(c, g, sol.q_s, dphi, d2)
                                      : std::vector<double>(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double ur = sol.q_s[i] * g.nr[i] + dphi[i] * g.tr[i];
    double uz = sol.q_s[i] * g.nz[i] + dphi[i] * g.tz[i] + w;
    if (i == 0) ur = 0;  // axis
    // Experimental (default off): at the contact line the wall is impermeable, so the fluid
    // velocity there is along the wall; the one-sided corner estimate of u_r is dropped.
    if (i + 1 == n && p.wall_tangential_contact_line) ur = 0;
    if (i + 1 == n && p.wall_side_contact_line_velocity)
      uz = wall_derivative_at_contact_line(sol) + w;
    k.ur[i] = ur;
    k.uz[i] = uz;
    double vr = ur, vz = uz;  // marker velocity
    if (!p.lagrangian) {      // normal motion only (ALE); redistribution sets the tangential
      const double un = ur * g.nr[i] + uz * g.nz[i];
      vr = i == 0 ? 0.0 : un * g.nr[i];
      vz = un * g.nz[i];
    }
    if (i + 1 == n) {
      vr = 0;
      vz = p.contact_line == "pinned" ? 0.0 : uz;
      // Cox-Voinov: the line advances at the speed of its angle; where the liquid at the wall
      // recedes it carries the line down (the wetting film left above is cut by merge_wall).
      if (p.contact_line == "cox_voinov") vz = advancing_speed(p, c) + std::min(uz, 0.0);
    }
    const double u2 = ur * ur + uz * uz;
    k.dr[i] = vr;
    k.dz[i] = vz;
    // D phi / Dt along the marker path: d phi/dt = phi_t + v.u, phi_t = -u^2/2 - p/rho - g z.
    // p/rho = sigma kappa / rho + 2 nu phi_nn: the normal stress balance with the viscous
    // normal stress of the irrotational flow (viscous potential flow, see normal_strain_rate).
    k.dphi[i] = -0.5 * u2 - p.sigma_N_per_m * k.kappa[i] / p.rho_kg_per_m3 -
                2 * p.kinematic_viscosity_m2_per_s * pnn[i] - geff * c.z[i] + vr * ur + vz * uz;
    k.umax = std::max(k.umax, std::sqrt(u2));
  }
  return k;
}

bool finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

bool segments_cross(double ax, double ay, double bx, double by, double cx, double cy, double dx,
                    double dy) {
  auto orient = [](double px, double py, double qx, double qy, double rx, double ry) {
    return (qx - px) * (ry - py) - (qy - py) * (rx - px);
  };
  const double o1 = orient(ax, ay, bx, by, cx, cy), o2 = orient(ax, ay, bx, by, dx, dy);
  const double o3 = orient(cx, cy, dx, dy, ax, ay), o4 = orient(cx, cy, dx, dy, bx, by);
  return o1 * o2 < 0 && o3 * o4 < 0;
}

/// Where the surface folds (segments i and j cross): position, arc distance from the apex and
/// from the contact line, and the largest turning angle between neighbouring elements there. A
/// fold a few elements long with a turning angle of tens of degrees per element is a marker-scale
/// (sawtooth) fold of an under-resolved, highly curved part of the surface, not a resolved
/// overturning (docs/jet.md, "U0 = 3 m/s").
std::string describe_fold(const JetParams& p, const Curve& c, std::size_t i, std::size_t j) {
  const std::vector<double> s = arclength(c);
  const std::size_t n = c.size();
  double turn_max = 0;
  for (std::size_t k = std::max<std::size_t>(i, 1); k <= std::min(j + 1, n - 2); ++k) {
    const double ax = c.r[k] - c.r[k - 1], ay = c.z[k] - c.z[k - 1];
    const double bx = c.r[k + 1] - c.r[k], by = c.z[k + 1] - c.z[k];
    turn_max = std::max(turn_max, std::abs(std::atan2(ax * by - ay * bx, ax * bx + ay * by)));
  }
  const double s_fold = 0.5 * (s[i] + s[j + 1]);
  char b[640];
  std::snprintf(b, sizeof b,
                "%s: elements %zu and %zu of %zu cross at r = %.3g mm, z = %.4g mm, %.3g R along "
                "the surface from the apex and %.3g R from the contact line; %zu elements in the "
                "fold, turning up to %.0f deg per element%s",
                s_fold < s.back() - s_fold ? "on the jet side" : "on the wall side", i, j, n - 1,
                c.r[i] * 1e3, c.z[i] * 1e3, s_fold / p.R_m, (s.back() - s_fold) / p.R_m, j - i + 1,
                turn_max * 180 / std::numbers::pi,
                turn_max > std::numbers::pi / 4 && j - i < 8
                    ? " (marker-scale fold: under-resolved there, see jet.min_spacing_over_R)"
                    : "");
  return b;
}

/// Index of the marker with the largest |u| (the first non-finite one if any).
std::size_t fastest_marker(const Rates& k) {
  std::size_t im = 0;
  double um = -1;
  for (std::size_t i = 0; i < k.ur.size(); ++i) {
    const double u = std::hypot(k.ur[i], k.uz[i]);
    if (!std::isfinite(u)) return i;
    if (u > um) {
      um = u;
      im = i;
    }
  }
  return im;
}

/// Where the surface velocity is largest (for the velocity blow-up stop): marker, position, arc
/// distance from the apex and from the contact line.
std::string describe_fastest(const JetParams& p, const Curve& c, const Rates& k) {
  const std::size_t n = c.size();
  std::size_t im = 0;
  double um = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = std::hypot(k.ur[i], k.uz[i]);
    if (!std::isfinite(u)) {
      im = i;
      um = u;
      break;
    }
    if (u > um) {
      um = u;
      im = i;
    }
  }
  const std::vector<double> s = arclength(c);
  char b[400];
  std::snprintf(b, sizeof b,
                "; largest |u| = %.3g m/s at marker %zu of %zu%s (r = %.3g mm, z = %.4g mm, %.3g R "
                "along the surface from the apex, %.3g R from the contact line)",
                um, im, n, im + 1 == n ? ", the contact line on the wall" : "", c.r[im] * 1e3,
                c.z[im] * 1e3, s[im] / p.R_m, (s.back() - s[im]) / p.R_m);
  return b;
}

/// The state of the contact line at a wall-side stop (docs/cavitation.md, "Runs that stop
/// early"): the angle in the liquid between the wall (downwards) and the last surface element
/// (free-slip potential flow with phi given on the surface is singular above 90 deg, u ~
/// rho^(90/alpha - 1)), the contact line's vertical velocity against the surface's mean at
/// r < R/2, and how often merge_wall and the corner limiter acted.
std::string describe_contact_line(const JetParams& p, const Curve& c, const Rates& k,
                                  const JetResult& res) {
  const std::size_t n = c.size();
  if (n < 3 || k.uz.size() != n) return "";
  const double alpha = contact_line_angle(c) * 180 / std::numbers::pi;
  double sum = 0;
  int m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (c.r[i] < 0.5 * p.R_m && std::isfinite(k.uz[i])) {
      sum += k.uz[i];
      ++m;
    }
  char b[640];
  std::snprintf(b, sizeof b,
                "; contact line: liquid corner angle %.0f deg (singular in free-slip potential "
                "flow above 90 deg), u_z = %.3g m/s against %.3g m/s on the surface at r < R/2, "
                "moved down %ld times where the surface met the wall below it, corner limiter "
                "%ld steps (the inviscid zero-angle contact line keeps sliding at ~U0 while the "
                "bulk moves with the impulse and the cavity piston; a contact-line model limit, "
                "docs/cavitation.md)",
                alpha, k.uz[n - 1], m ? sum / m : 0.0, res.contact_line_moves,
                res.contact_angle_limited);
  return b;
}

/// Empty if the surface is acceptable, else why not.
std::string check_surface(const JetParams& p, const Curve& c, const std::vector<double>& phi,
                          double r_tol = 1e-9) {
  if (!finite(c.r) || !finite(c.z) || !finite(phi))
    return "non_finite_guard: a marker position or potential became non-finite";
  const std::size_t n = c.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (c.r[i] < -1e-12 * p.R_m || c.r[i] > p.R_m * (1 + r_tol))
      return "lost_mesh_quality: marker " + std::to_string(i) + " of " + std::to_string(n) +
             " left the tube (r/R - 1 = " + std::to_string(c.r[i] / p.R_m - 1) + ")";
    if (c.z[i] <= 0) return "surface_reached_bottom: the free surface touched the tube bottom";
  }
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (std::size_t j = i + 2; j + 1 < n; ++j)
      if (segments_cross(c.r[i], c.z[i], c.r[i + 1], c.z[i + 1], c.r[j], c.z[j], c.r[j + 1],
                         c.z[j + 1]))
        return "lost_mesh_quality: the free surface intersects itself (overturning) " +
               describe_fold(p, c, i, j);
  // Neck: an interior local minimum of r with a larger r closer to the tip (a drop forming).
  double rmax_tipward = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    rmax_tipward = std::max(rmax_tipward, c.r[i - 1]);
    if (c.r[i] <= c.r[i - 1] && c.r[i] <= c.r[i + 1] && rmax_tipward > c.r[i] &&
        c.r[i] < p.pinch_over_R * p.R_m)
      return "pinch_off: the jet neck radius fell below jet.pinch_over_R";
  }
  if (static_cast<int>(n) > p.max_markers)
    return "lost_mesh_quality: marker limit jet.max_markers reached (jet too thin to resolve)";
  return "";
}

/// The time step at time t from the state c whose fastest marker moves at umax [m/s]: the CFL
/// limit, the capillary-wave and gravity limits, the forcing and piston limits, and the end of
/// the measurement window.
double time_step(const JetParams& p, const Curve& c, double umax, double t) {
  const double h = min_spacing(c);
  double dt = p.cfl * h / std::max(umax, 1e-12);
  if (p.sigma_N_per_m > 0)
    dt = std::min(dt, p.capillary_factor * std::sqrt(p.rho_kg_per_m3 * h * h * h /
                                                     (std::numbers::pi * p.sigma_N_per_m)));
  if (p.gravity_m_per_s2 > 0) dt = std::min(dt, p.cfl * std::sqrt(h / p.gravity_m_per_s2));
  if (t < p.forcing_end_s) dt = std::min(dt, p.forcing_dt_max_s);
  if (t < p.piston_end_s) dt = std::min(dt, p.piston_dt_max_s);
  if (t + dt > p.t_end_s) dt = p.t_end_s - t;
  return dt;
}

/// An RK4 stage state (cc, pp) = (c, phi) + a k.
void rk_stage(const Curve& c, const std::vector<double>& phi, const Rates& k, double a, Curve& cc,
              std::vector<double>& pp) {
  cc = c;
  pp = phi;
  for (std::size_t i = 0; i < c.size(); ++i) {
    cc.r[i] += a * k.dr[i];
    cc.z[i] += a * k.dz[i];
    pp[i] += a * k.dphi[i];
  }
}

/// Where the interface meets the wall below the contact line (the theta -> 0 cusp closing as the
/// liquid next to the wall keeps its downward velocity), the contact line moves down to that
/// point: the wetting film above it carries no liquid. Counted in moves (contact_line_moves).
void merge_wall(const JetParams& p, const Redistribution& red, Curve& cc, std::vector<double>& pp,
                long& moves) {
  const double r_wall = p.R_m * (1 - std::max(1e-6, p.wall_film_cutoff_over_R));
  for (std::size_t i = 1; i + 1 < cc.size(); ++i)
    if (cc.r[i] >= r_wall) {
      cc.r.resize(i + 1);
      cc.z.resize(i + 1);
      pp.resize(i + 1);
      cc.r[i] = p.R_m;
      // No sliver element at the new contact line: drop the marker before it if too close.
      if (i >= 3 && std::hypot(cc.r[i] - cc.r[i - 1], cc.z[i] - cc.z[i - 1]) < 0.5 * red.h_min_m) {
        cc.r.erase(cc.r.begin() + static_cast<long>(i) - 1);
        cc.z.erase(cc.z.begin() + static_cast<long>(i) - 1);
        pp.erase(pp.begin() + static_cast<long>(i) - 1);
      }
      ++moves;
      return;
    }
}

/// Free-slip potential flow is singular at a contact-line corner whose angle in the liquid
/// exceeds 90 deg (phi ~ rho^(pi / (2 alpha)), Dirichlet-Neumann corner). Such a corner appears
/// where the wetting wedge closes on the wall (merge_wall) and the interface meets the wall from
/// above. For the wetting liquid (theta <= 90 deg) capillarity relaxes it on the time scale of
/// one element; the limiter raises the contact line to the height of its neighbour (corner angle
/// 90 deg) and counts it in limited (contact_angle_limited).
void limit_corner(const JetParams& p, Curve& cc, long& limited) {
  if (!p.limit_corner_angle || cc.size() < 3 || p.contact_line == "pinned") return;
  const std::size_t m = cc.size();
  if (cc.z[m - 2] > cc.z[m - 1]) {
    cc.z[m - 1] = cc.z[m - 2];
    ++limited;
  }
}

/// One RK4 step of length dt_s from (c, phi) at time t, k1 the rates there; returns why the new
/// state is not acceptable (empty: accepted, state in cs / ps, contact-line moves and corner
/// limits of the step in moves / limited).
std::string rk4_step(const JetParams& p, const Redistribution& red, const Curve& c,
                     const std::vector<double>& phi, const Rates& k1, double t, double dt_s,
                     Curve& cs, std::vector<double>& ps, long& moves, long& limited) {
  moves = 0;
  limited = 0;
  std::string bad;
  // Stages may put a near-wall marker up to 1e-3 R beyond the wall (theta -> 0 cusp); the
  // completed step resolves it by moving the contact line (below).
  constexpr double kStageTol = 1e-3;
  rk_stage(c, phi, k1, 0.5 * dt_s, cs, ps);
  bad = check_surface(p, cs, ps, kStageTol);
  Rates k2, k3, k4;
  if (bad.empty()) {
    k2 = rates(p, cs, ps, t + 0.5 * dt_s);
    rk_stage(c, phi, k2, 0.5 * dt_s, cs, ps);
    bad = check_surface(p, cs, ps, kStageTol);
  }
  if (bad.empty()) {
    k3 = rates(p, cs, ps, t + 0.5 * dt_s);
    rk_stage(c, phi, k3, dt_s, cs, ps);
    bad = check_surface(p, cs, ps, kStageTol);
  }
  if (bad.empty()) {
    k4 = rates(p, cs, ps, t + dt_s);
    for (std::size_t i = 0; i < c.size(); ++i) {
      cs.r[i] = c.r[i] + dt_s / 6 * (k1.dr[i] + 2 * k2.dr[i] + 2 * k3.dr[i] + k4.dr[i]);
      cs.z[i] = c.z[i] + dt_s / 6 * (k1.dz[i] + 2 * k2.dz[i] + 2 * k3.dz[i] + k4.dz[i]);
      ps[i] = phi[i] + dt_s / 6 * (k1.dphi[i] + 2 * k2.dphi[i] + 2 * k3.dphi[i] + k4.dphi[i]);
    }
    cs.r[0] = 0;
    merge_wall(p, red, cs, ps, moves);
    limit_corner(p, cs, limited);
    bad = cs.size() < 4 ? "lost_mesh_quality: fewer than 4 surface markers left"
                        : check_surface(p, cs, ps);
  }
  if (bad.empty()) {
    redistribute(cs, {&ps}, red);
    merge_wall(p, red, cs, ps, moves);
    limit_corner(p, cs, limited);
    bad = cs.size() < 4 ? "lost_mesh_quality: fewer than 4 surface markers left"
                        : check_surface(p, cs, ps);
    if (!bad.empty()) bad += " (after redistribution)";
  }
  return bad;
}

}  // namespace

double cox_voinov_speed_m_per_s(double theta_rad, double theta_e_rad, double sigma_N_per_m,
                                double mu_Pa_s, double L_m, double lambda_m) {
  if (!(mu_Pa_s > 0) || !(L_m > lambda_m) || !(lambda_m > 0))
    throw std::invalid_argument(
        "cox_voinov_speed_m_per_s: needs mu > 0 and a contact-line element longer than 2 lambda");
  const double d3 = theta_rad * theta_rad * theta_rad - theta_e_rad * theta_e_rad * theta_e_rad;
  if (d3 <= 0) return 0.0;
  return sigma_N_per_m * d3 / (9 * mu_Pa_s * std::log(L_m / lambda_m));
}

Curve initial_meniscus(const JetParams& p, int n) {
  if (p.meniscus == "flat") {
    Curve c = flat_meniscus(p.R_m, p.fill_height_m, n);
    if (p.initial_mode_amplitude_m != 0) {
      const double k = gsl_sf_bessel_zero_J1(2) / p.R_m;
      for (std::size_t i = 0; i < c.size(); ++i)
        c.z[i] += p.initial_mode_amplitude_m * gsl_sf_bessel_J0(k * c.r[i]);
    }
    return c;
  }
  if (p.meniscus == "spherical_cap") return spherical_cap(p.R_m, p.fill_height_m, p.theta_rad, n);
  if (p.meniscus == "young_laplace")
    return young_laplace(p.R_m, p.fill_height_m, p.theta_rad, p.meniscus_gravity_m_per_s2,
                         p.sigma_N_per_m, p.rho_kg_per_m3, n);
  throw std::invalid_argument("unknown meniscus '" + p.meniscus + "'");
}

double apex_velocity_tube_over_U0(const JetParams& p, const Curve& c) {
  std::vector<double> phi(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) phi[i] = -p.U0_m_per_s * (c.z[i] - c.z[0]);
  const BemSolution s = solve(problem(p, c, phi));
  return s.q_s[0] / p.U0_m_per_s;  // normal at the apex is +e_z
}

VelocityGrid velocity_grid(const JetParams& p, const Curve& c, const std::vector<double>& phi,
                           int nr_cells, double delta_over_R, double bottom_velocity_m_per_s) {
  if (nr_cells < 1) throw std::invalid_argument("velocity_grid: nr_cells >= 1");
  VelocityGrid g;
  const double h = p.R_m / nr_cells, d = delta_over_R * p.R_m;
  const double ztop = *std::max_element(c.z.begin(), c.z.end());
  g.nr = nr_cells;
  g.nz = std::max(1, static_cast<int>(std::ceil(ztop / h)));
  for (int i = 0; i < g.nr; ++i) g.r_m.push_back((i + 0.5) * h);
  for (int j = 0; j < g.nz; ++j) g.z_m.push_back((j + 0.5) * h);
  // Liquid region: the polygon axis -> free surface -> contact line -> (R, 0) -> (0, 0).
  std::vector<double> pr(c.r), pz(c.z);
  pr.insert(pr.end(), {p.R_m, 0.0});
  pz.insert(pz.end(), {0.0, 0.0});
  auto in_liquid = [&](double r, double z) {
    if (r < 0 || r > p.R_m || z < 0) return false;
    bool in = false;
    for (std::size_t a = 0, b = pr.size() - 1; a < pr.size(); b = a++)
      if ((pz[a] > z) != (pz[b] > z) && r < (pr[b] - pr[a]) * (z - pz[a]) / (pz[b] - pz[a]) + pr[a])
        in = !in;
    return in;
  };
  const std::size_t np = static_cast<std::size_t>(g.nr) * static_cast<std::size_t>(g.nz);
  g.phi.assign(np, 0);
  g.ur.assign(np, 0);
  g.uz.assign(np, 0);
  g.inside.assign(np, 0);
  std::vector<Node> pts;
  std::vector<std::size_t> idx;
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nr; ++i) {
      const double r = g.r_m[i], z = g.z_m[j];
      if (!(in_liquid(r, z) && in_liquid(r + d, z) && in_liquid(r - d, z) && in_liquid(r, z + d) &&
            in_liquid(r, z - d)))
        continue;
      idx.push_back(static_cast<std::size_t>(j) * g.nr + i);
      pts.insert(pts.end(), {{r, z}, {r + d, z}, {r - d, z}, {r, z + d}, {r, z - d}});
    }
  if (idx.empty()) return g;
  const double wb = bottom_velocity_m_per_s;
  const BemProblem b = problem(p, c, reduced_phi(c, phi, wb));
  const BemSolution s = solve(b);
  std::vector<double> v = interior_phi(b, s, pts);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] += wb * pts[k].z;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const double* w = &v[5 * k];
    if (!(std::isfinite(w[0]) && std::isfinite(w[1]) && std::isfinite(w[2]) &&
          std::isfinite(w[3]) && std::isfinite(w[4])))
      continue;  // left as outside (never write a NaN)
    g.inside[idx[k]] = 1;
    g.phi[idx[k]] = w[0];
    g.ur[idx[k]] = (w[1] - w[2]) / (2 * d);
    g.uz[idx[k]] = (w[3] - w[4]) / (2 * d);
  }
  return g;
}

JetResult run_jet(const JetParams& p, double snapshot_dt_s, const Snapshot& snap,
                  const std::function<void(long, double)>& progress) {
  JetResult res;
  Curve c = initial_meniscus(p, p.surface_elements);
  if (c.z[0] <= 0) throw std::invalid_argument("meniscus apex below the tube bottom");
  if (p.contact_line == "cox_voinov" && !(p.dynamic_viscosity_Pa_s > 0 && p.slip_length_m > 0 &&
                                          p.slip_length_m < 0.05 * p.h_min_over_R * p.R_m))
    throw std::invalid_argument(
        "cox_voinov contact line: needs mu > 0 and 0 < slip length < 0.05 h_min");
  const Redistribution red{p.R_m * 1.5 / p.surface_elements, p.h_min_over_R * p.R_m,
                           p.points_per_radian};
  res.z_apex0_m = c.z[0];
  res.z_cl_m = c.z.back();
  std::vector<double> phi(c.size());
  const bool forced = static_cast<bool>(p.tube_acceleration);
  for (std::size_t i = 0; i < c.size(); ++i)
    phi[i] = forced ? 0.0 : -p.U0_m_per_s * (c.z[i] - c.z[0]);
  redistribute(c, {&phi}, red);
  res.apex_velocity_tube_over_U0 = p.U0_m_per_s > 0 ? apex_velocity_tube_over_U0(p, c) : 0.0;
  res.apex_jump_over_U0 = 1.0 + res.apex_velocity_tube_over_U0;
  double t = 0, next_snap = 0;
  const double u_ref = p.U0_m_per_s + std::sqrt(p.gravity_m_per_s2 * p.R_m) +
                       std::sqrt(p.sigma_N_per_m / (p.rho_kg_per_m3 * red.h_min_m));
  while (true) {
    Rates k1 = rates(p, c, phi, t);
    if (!finite(k1.dr) || !finite(k1.dz) || !finite(k1.dphi) || k1.umax > 50 * u_ref) {
      res.stop_reason =
          "lost_mesh_quality: surface velocity blew up (> 50 x the velocity scale "
          "U0 + sqrt(g R) + sqrt(sigma/(rho h_min))); the last good state is kept" +
          describe_fastest(p, c, k1);
      if (fastest_marker(k1) + 1 == c.size())
        res.stop_reason += describe_contact_line(p, c, k1, res);
      break;
    }
    res.tip_velocity_max_m_per_s = std::max(res.tip_velocity_max_m_per_s, k1.uz[0]);
    res.history.push_back({t, c.z[0] - res.z_apex0_m, k1.uz[0]});
    if (snap && snapshot_dt_s > 0 && t >= next_snap - 1e-15) {
      snap(t, c, phi, k1.ur, k1.uz, k1.kappa);
      next_snap += snapshot_dt_s;
    }
    if (t >= p.t_end_s * (1 - 1e-12)) {
      res.reached = true;
      res.stop_reason = "reached_measurement_time";
      break;
    }
    if (res.steps >= p.max_steps) {
      res.stop_reason = "step_limit: jet.max_steps reached before the measurement time";
      break;
    }
    double dt = time_step(p, c, k1.umax, t);
    if (!(dt > 1e-14 * std::max(p.t_end_s, 1e-30))) {
      res.stop_reason = "time_step_collapse: dt fell below 1e-14 t_end";
      break;
    }
    // A step whose stage or result puts a marker outside the tube is retried with half the step,
    // up to kMaxRetries times (counted in step_retries): near the wall a large marker
    // displacement per step (the cavitation piston drives the near-wall interface at a few m/s)
    // can carry a marker through the wall within one stage, before the completed step can move
    // the contact line to it (merge_wall). Steps that pass are unchanged.
    Curve cs;
    std::vector<double> ps;
    long moves = 0, limited = 0;
    auto attempt = [&](double dt_s) {
      return rk4_step(p, red, c, phi, k1, t, dt_s, cs, ps, moves, limited);
    };
    constexpr int kMaxRetries = 8;
    std::string bad = attempt(dt);
    for (int retry = 0; retry < kMaxRetries && bad.find("left the tube") != std::string::npos;
         ++retry) {
      dt *= 0.5;
      ++res.step_retries;
      bad = attempt(dt);
    }
    if (!bad.empty()) {
      res.stop_reason = bad;
      // A fold next to the wall: the contact line's state at the last good step.
      if (bad.find("on the wall side") != std::string::npos)
        res.stop_reason += describe_contact_line(p, c, k1, res);
      break;
    }
    res.contact_line_moves += moves;
    res.contact_angle_limited += limited;
    c = std::move(cs);
    phi = std::move(ps);
    t += dt;
    ++res.steps;
    if (progress) progress(res.steps, t);
  }
  res.t_end_s = t;
  res.L_jet_m = c.z[0] - res.z_apex0_m;
  res.markers_final = c.size();
  res.z_cl_final_m = c.z.back();
  return res;
}

}  // namespace fj::liquid::jet
