// focusjet granular: contact kernels (small stateless functions) and their compile-time
// composition ContactModel<Normal, Tangential, Cohesion, Rolling> (no virtual call per pair).
//
// Formulas (LIGGGHTS-PUBLIC conventions, checked against its documentation and source):
//  * normal_model_hertz: F_n = k_n d - gamma_n v_n, k_n = 4/3 Y* sqrt(R* d),
//    gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 Y* sqrt(R* d). Written here in terms of the
//    contact radius a (a = sqrt(R* d) for Hertz): F_el = 4 Y* a^3 / (3 R*), S_n = 2 Y* a, so the
//    same normal kernel serves JKR, whose a(d) differs.
//  * tangential_model_history (Mindlin): k_t = 8 G* a, gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*),
//    S_t = 8 G* a; shear displacement integrated and rotated into the tangent plane; Coulomb limit
//    |k_t s| <= mu |F_n| (spring truncated, damping dropped while sliding).
//  * rolling_model_epsd2 (Iwashita & Oda 1998 as in LIGGGHTS): k_r = k_t R*^2, M_r -= k_r w_r dt,
//    |M_r| <= mu_r R* |F_n|, no viscous damping. rolling_model_epsd (Ai et al. 2011, Powder
//    Technol. 206, 269): k_r = 2.25 k_n mu_r^2 R*^2 (k_n = 4/3 Y* a), viscous torque -C_r w_r with
//    C_r = eta_r 2 sqrt(I_r k_r), disabled at full mobilisation. w_r = w_i - w_j in the tangent
//    plane (torsion excluded, LIGGGHTS default torsionTorque off).
//  * cohesion_model_sjkr: F = -k A, k [J/m^3], A the sphere-sphere intersection area
//    pi/4 ((Ri+Rj-d)(d+Ri-Rj)(d-Ri+Rj)(d+Ri+Rj))/d^2 (the LIGGGHTS doc writes the first factor
//    as (d-Ri-Rj), which has the wrong sign for d < Ri+Rj; wall: pi d (2R - d)); only in overlap.
//  * JKR (Johnson, Kendall & Roberts 1971; the LIGGGHTS patch of Eidevag et al. 2019; LAMMPS
//    granular jkr): d = a^2/R* - sqrt(2 pi W a / Y*), F = 4 Y* a^3/(3 R*) - sqrt(8 pi W Y* a^3).
//    Pull-off force 1.5 pi W R*; zero-load contact a0 = (9 pi W R*^2 / (2 Y*))^(1/3), d0 =
//    a0^2/(3R*); the contact forms at touch (d = 0) and holds on the stable branch down to the
//    pull-off separation d_c = -3 a_c^2 / R*, a_c = (pi W R*^2 / (8 Y*))^(1/3), where it breaks
//    (hysteresis). Coulomb and rolling limits use |F_n + 2 F_c| (Thornton & Yin 1991, as in
//    LAMMPS). W is the work of adhesion (= 2 gamma), see material.hpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "granular/material.hpp"
#include "granular/vec3.hpp"

namespace fj::granular {

/// The per-contact kernels are forced inline into the force loops (g++ otherwise keeps the
/// tangential and rolling parts as calls with ten arguments each).
#define FJ_DEM_KERNEL [[gnu::always_inline]] inline

/// History of one contact (pair or wall), carried across steps, rebuilds and restarts.
struct alignas(64) ContactState {
  Vec3 shear_m;         ///< tangential spring displacement
  Vec3 roll_torque_Nm;  ///< rolling spring torque (on i)
  double u_coh_J = 0;   ///< energy stored by the non-Hertz part of the normal force
  double f_coh_prev_N = 0;
  double delta_m = 0;  ///< overlap at the last evaluation (cohesion energy, probes)
  double e_el_J = 0;   ///< elastic energy of this contact now (normal + tangential + rolling)
  double fn_N = 0;     ///< last total normal force (for probes)
  std::uint32_t flags = 0;
  /// Contact radius at the last evaluation [m]: the stiffnesses k_t(a), k_r(a) of the springs'
  /// last step, for the stiffness-change work (restart format 2 on; see kRadiusUnknown).
  double a_m = 0;
  /// Tangential damping force of the last evaluation on i, -gamma_t v_t (0 while sliding) [N]:
  /// it owes the work of its second half step, counted at the next evaluation (see Dissipation;
  /// restart format 3 on). (The normal one, -gamma_n v_n, is fn_N minus the elastic force of
  /// the last radius a_m: ContactModel::last_normal_damping. With this field the state is 128 B,
  /// two cache lines.)
  Vec3 fdt_prev_N;
  static constexpr std::uint32_t kActive = 1u;  ///< in contact (incl. a JKR neck at d < 0)
  /// a_m not stored (restored from a format-1 restart): recomputed from delta_m, the radius of
  /// that overlap.
  static constexpr std::uint32_t kRadiusUnknown = 2u;
};

static_assert(sizeof(ContactState) == 128, "ContactState: two cache lines (see fdt_prev_N)");

/// Geometry and kinematics of one contact, computed by the caller (pair loop or wall loop).
struct ContactInput {
  Vec3 n;             ///< unit normal from j (or the wall) toward i
  double delta_m;     ///< overlap r_i + r_j - distance (> 0 compressed)
  Vec3 vc_m_per_s;    ///< velocity of i's contact point minus j's
  Vec3 w_rel_rad_s;   ///< w_i - w_j
  double ri_m, rj_m;  ///< radii (rj = inf for a wall)
  double dt_s;
};

/// Energy dissipated in contacts, by mechanism [J].
///
/// The viscous buckets normal_damping and tangential_damping hold the exact work of the
/// dashpots under the velocity Verlet scheme of System::step. Evaluation n
/// uses the half-step velocities v^{n-1/2}; the kicks around it give v^{n+1/2} - v^{n-1/2} =
/// dt F^n / m, so the half-step kinetic energy changes by K^{n+1/2} - K^{n-1/2} =
/// sum F^n . (v^{n-1/2} + v^{n+1/2}) dt / 2 (rotation alike), and for a contact force with its
/// torques (lever arms -l n) F . (v_i - v_j) + T_i . w_i + T_j . w_j = F . v_c, v_c the contact
/// point velocity of ContactInput. A dashpot force F_d^n therefore dissipates
/// -F_d^n . (v_c^n + v_c^{n+1}) dt / 2, counted half at evaluation n and half at n + 1:
///   dissipated += -(F_d^{n-1} + F_d^n) . v_c^n dt / 2
/// (F_d^{n-1}: ContactState::fdt_prev_N and ContactModel::last_normal_damping along the current
/// normal, 0 for a fresh contact or a sliding step). It is exact when the contact geometry
/// (normal, lever arms) is the same at n and n + 1 (head-on pairs, a grain on a flat wall) and
/// O(dt) otherwise (v_c^{n+1} evaluated with the new geometry); the old count gamma |v^n|^2 dt
/// over-counts a pure dashpot (x = gamma dt / m) by 2 / (2 - x), near the explicit limit where v
/// alternates in sign. A contact that ends at evaluation n + 1 pays F_d^n . v_c^{n+1} there
/// (ContactModel::compute has v_c^{n+1}); one that ends without it (a lost grain, a wall feature
/// that left the hit list) pays the velocity of its last evaluation, -F_d . v_c^n dt / 2 =
/// |F_d|^2 / gamma dt / 2 (ContactModel::end). Not done: the viscous torque of epsd rolling
/// (no case uses epsd) keeps the count C_r |w_r|^2 dt (its exact form would need one more Vec3
/// in ContactState).
///
/// stiffness_change is the work of the overlap-dependent spring stiffnesses: the tangential
/// spring stores 0.5 k_t(a) |s|^2 with k_t = 8 G* a and the rolling spring 0.5 |M_r|^2 / k_r(a);
/// when the contact radius a changes at fixed s (M_r), the stored energy changes although no
/// force did work. Discretely, per step and contact (a_old, s_old, M_old before the update,
/// s_old after the rotation into the new tangent plane, which keeps its length):
///   stiffness_change += 0.5 (k_t(a_old) - k_t(a)) |s_old|^2
///                     + 0.5 |M_old|^2 (1 / k_r(a_old) - 1 / k_r(a)),
/// and, when the contact ends, the springs' remaining energy 0.5 k_t |s|^2 + 0.5 |M_r|^2 / k_r
/// (their stiffness drops to zero). It is negative while contacts load (a grows: the springs
/// gain energy no force supplied) and positive while they unload. This is the energy the
/// Mindlin force form F_t = -k_t(a) s creates or destroys (LIGGGHTS tangential_model_history
/// uses the same incremental form); with it the buckets sum to the loss of mechanical energy
/// up to the integrator's O(dt) error (tests/granular/engine_test.cpp, GranularEnergy).
struct Dissipation {
  double normal_damping = 0, tangential_damping = 0, sliding = 0, rolling = 0, cohesion = 0;
  double stiffness_change = 0;
  Dissipation& operator+=(const Dissipation& o) {
    normal_damping += o.normal_damping;
    tangential_damping += o.tangential_damping;
    sliding += o.sliding;
    rolling += o.rolling;
    cohesion += o.cohesion;
    stiffness_change += o.stiffness_change;
    return *this;
  }
  Dissipation& operator-=(const Dissipation& o) {
    normal_damping -= o.normal_damping;
    tangential_damping -= o.tangential_damping;
    sliding -= o.sliding;
    rolling -= o.rolling;
    cohesion -= o.cohesion;
    stiffness_change -= o.stiffness_change;
    return *this;
  }
  friend Dissipation operator-(Dissipation a, const Dissipation& b) { return a -= b; }
  double total() const {
    return normal_damping + tangential_damping + sliding + rolling + cohesion + stiffness_change;
  }
};

struct ContactOutput {
  Vec3 force_N;         ///< on i (j gets minus)
  Vec3 roll_torque_Nm;  ///< extra torque on i (j gets minus)
  double fn_N = 0;      ///< total normal force, > 0 repulsive
};

// ---------------------------------------------------------------- kernels (pure functions)
inline constexpr double kSqrt56 = 0.91287092917527685576;  // sqrt(5/6)

inline double hertz_force_of_overlap(double d, const ContactProps& p) {
  return d > 0 ? 4.0 / 3.0 * p.Y_Pa * std::sqrt(p.R_m * d) * d : 0.0;
}
inline double hertz_energy_of_overlap(double d, const ContactProps& p) {
  return d > 0 ? 8.0 / 15.0 * p.Y_Pa * std::sqrt(p.R_m) * (d * d * std::sqrt(d)) : 0.0;
}
/// JKR pull-off force magnitude 1.5 pi W R* [N].
inline double jkr_pulloff_force(const ContactProps& p) {
  return 1.5 * kPi * p.W_J_per_m2 * p.R_m;
}
/// JKR contact radius at the pull-off separation, the end of the stable branch [m].
inline double jkr_critical_radius(const ContactProps& p) {
  return std::cbrt(kPi * p.W_J_per_m2 * p.R_m * p.R_m / (8.0 * p.Y_Pa));
}
/// JKR pull-off separation d_c < 0 (overlap at which the neck breaks) [m].
inline double jkr_pulloff_overlap(const ContactProps& p) {
  const double ac = jkr_critical_radius(p);
  return -3.0 * ac * ac / p.R_m;
}
/// JKR overlap of a contact radius a [m].
inline double jkr_overlap(double a, const ContactProps& p) {
  return a * a / p.R_m - std::sqrt(2.0 * kPi * p.W_J_per_m2 * a / p.Y_Pa);
}
/// JKR total elastic normal force at contact radius a (> 0 repulsive) [N].
inline double jkr_force(double a, const ContactProps& p) {
  return 4.0 * p.Y_Pa * a * a * a / (3.0 * p.R_m) -
         std::sqrt(8.0 * kPi * p.W_J_per_m2 * p.Y_Pa * a * a * a);
}
/// JKR contact radius on the stable branch for overlap d >= d_c (Newton on the convex, increasing
/// branch a >= a_c, started to the right of the root so it converges monotonically) [m].
inline double jkr_contact_radius(double d, const ContactProps& p) {
  const double ac = jkr_critical_radius(p);
  if (d <= jkr_pulloff_overlap(p)) return ac;
  const double c = std::sqrt(2.0 * kPi * p.W_J_per_m2 / p.Y_Pa);
  double a = 2.0 * std::max(ac, std::sqrt(p.R_m * std::abs(d)));
  while (a * a / p.R_m - c * std::sqrt(a) - d < 0) a *= 2.0;
  for (int it = 0; it < 60; ++it) {
    const double sa = std::sqrt(a);
    const double f = a * a / p.R_m - c * sa - d;
    const double fp = 2.0 * a / p.R_m - 0.5 * c / sa;
    const double step = f / fp;
    a -= step;
    if (a < ac) a = ac;
    if (std::abs(step) <= 1e-15 * a) break;
  }
  return a;
}

/// sjkr contact area of two spheres with overlap d (rj = inf: a wall) [m^2].
inline double sjkr_area(double d, double ri, double rj) {
  if (d <= 0) return 0.0;
  if (!std::isfinite(rj)) return kPi * d * (2.0 * ri - d);
  const double dist = ri + rj - d;
  // (2 d a_c)^2 = (ri + rj - d)(d + ri - rj)(d - ri + rj)(d + ri + rj), a_c the circle radius
  const double a = (ri + rj - dist) * (dist + ri - rj) * (dist - ri + rj) * (dist + ri + rj);
  return std::max(0.0, kPi / 4.0 * a / (dist * dist));
}

inline double damping_coefficient(double stiffness, const ContactProps& p) {
  return -2.0 * kSqrt56 * p.beta * std::sqrt(stiffness * p.m_kg);
}

// ---------------------------------------------------------------- policies
/// Hertz normal (elastic part written in the contact radius a, damping from restitution).
struct HertzNormal {
  static constexpr const char* kName = "hertz";
  static double elastic(double a, const ContactProps& p) {
    return 4.0 * p.Y_Pa * a * a * a / (3.0 * p.R_m);
  }
  static double damping(double a, const ContactProps& p) {
    return damping_coefficient(2.0 * p.Y_Pa * a, p);
  }
};

struct NoCohesion {
  static constexpr const char* kName = "none";
  static constexpr bool kEnabled = false;
  static constexpr bool kHertzRadius = true;  ///< a = sqrt(R* d)
  static bool in_contact(double d, const ContactProps&, const ContactState&) { return d > 0; }
  static double radius(double d, const ContactProps& p) { return std::sqrt(p.R_m * d); }
  static double extra_force(const ContactInput&, double, const ContactProps&) { return 0.0; }
  static double limit_offset(const ContactProps&) { return 0.0; }
};

struct SjkrCohesion {
  static constexpr const char* kName = "sjkr";
  static constexpr bool kEnabled = true;
  static constexpr bool kHertzRadius = true;
  static bool in_contact(double d, const ContactProps&, const ContactState&) { return d > 0; }
  static double radius(double d, const ContactProps& p) { return std::sqrt(p.R_m * d); }
  static double extra_force(const ContactInput& in, double, const ContactProps& p) {
    return -p.k_coh_J_per_m3 * sjkr_area(in.delta_m, in.ri_m, in.rj_m);
  }
  static double limit_offset(const ContactProps&) { return 0.0; }
};

struct JkrCohesion {
  static constexpr const char* kName = "jkr";
  static constexpr bool kEnabled = true;
  static constexpr bool kHertzRadius = false;
  static bool in_contact(double d, const ContactProps& p, const ContactState& s) {
    return d > 0 || ((s.flags & ContactState::kActive) && d > jkr_pulloff_overlap(p));
  }
  static double radius(double d, const ContactProps& p) { return jkr_contact_radius(d, p); }
  static double extra_force(const ContactInput&, double a, const ContactProps& p) {
    return -std::sqrt(8.0 * kPi * p.W_J_per_m2 * p.Y_Pa * a * a * a);
  }
  static double limit_offset(const ContactProps& p) { return 2.0 * jkr_pulloff_force(p); }
};

/// Mindlin tangential spring with history, viscous damping and the Coulomb limit.
struct MindlinTangential {
  static constexpr const char* kName = "mindlin";
  static double stiffness(double a, const ContactProps& p) { return 8.0 * p.G_Pa * a; }
  /// Viscous coefficient gamma_t at contact radius a [kg/s].
  static double damping(double a, const ContactProps& p) {
    return damping_coefficient(stiffness(a, p), p);
  }
  /// Energy stored in the spring at contact radius a [J].
  static double energy(double a, const ContactProps& p, const ContactState& s) {
    return 0.5 * stiffness(a, p) * norm2(s.shear_m);
  }
  /// a: contact radius now, a_old: at the last step (stiffness-change work, see Dissipation).
  FJ_DEM_KERNEL static void apply(const ContactInput& in, const ContactProps& p, double a,
                                  double a_old, double vn, double fn_ref, ContactState& s,
                                  Vec3& force, Dissipation& e) {
    const Vec3 vt = in.vc_m_per_s - vn * in.n;
    const double kt = stiffness(a, p);
    // rotate the stored displacement into the current tangent plane, keeping its length
    const double s2old = norm2(s.shear_m);
    if (s2old > 0) {
      s.shear_m -= dot(s.shear_m, in.n) * in.n;
      const double s2new = norm2(s.shear_m);
      if (s2new > 0) s.shear_m *= std::sqrt(s2old / s2new);
      e.stiffness_change += 0.5 * (stiffness(a_old, p) - kt) * s2old;
    }
    const Vec3 s_old = s.shear_m;
    s.shear_m += vt * in.dt_s;
    const Vec3 fs = -kt * s.shear_m;
    const double fmax = p.mu * fn_ref;
    const double fs2 = norm2(fs);
    Vec3 fdt;  // the damping force of this evaluation (0 while sliding; see Dissipation)
    if (fs2 > fmax * fmax) {
      // Coulomb truncation. Dissipated: the work put into the spring over the increment
      // ds = s_trial - s_old (trapezoid rule, 0.5 k_t (s_old + s_lim) . ds, the rule under
      // which an untruncated step stores exactly that work) minus the change of the stored
      // energy 0.5 k_t (|s_lim|^2 - |s_old|^2), which is 0.5 k_t (s_trial - s_lim).(s_old + s_lim).
      // Steady sliding: the Coulomb work mu |F_n| |slip|; a limit collapsing in one step
      // (|F_n| -> 0 at the end of a contact) releases the whole spring, 0.5 k_t |s_old|^2.
      const double scale = fmax / std::sqrt(fs2);
      const Vec3 s_trial = s.shear_m;
      s.shear_m *= scale;
      e.sliding += 0.5 * kt * dot(s_trial - s.shear_m, s_old + s.shear_m);
      force += -kt * s.shear_m;
    } else {
      const double gt = damping_coefficient(kt, p);
      force += fs - gt * vt;
      fdt = -(gt * vt);
    }
    e.tangential_damping += -0.5 * in.dt_s * dot(s.fdt_prev_N + fdt, in.vc_m_per_s);
    s.fdt_prev_N = fdt;
    s.e_el_J += 0.5 * kt * norm2(s.shear_m);
  }
};

struct NoRolling {
  static constexpr const char* kName = "none";
  static double energy(double, const ContactProps&, const ContactState&) { return 0.0; }
  static void apply(const ContactInput&, const ContactProps&, double, double, double, ContactState&,
                    Vec3&, Dissipation&) {}
};

/// Elastic-plastic spring-dashpot rolling resistance (epsd2: k_r = k_t R*^2, no damping;
/// epsd: k_r = 2.25 k_n mu_r^2 R*^2 with viscous damping eta_r).
template <bool kEpsd2>
struct EpsdRolling {
  static constexpr const char* kName = kEpsd2 ? "epsd2" : "epsd";
  static double stiffness(double a, const ContactProps& p) {
    const double R2 = p.R_m * p.R_m;
    return kEpsd2 ? 8.0 * p.G_Pa * a * R2 : 2.25 * (4.0 / 3.0 * p.Y_Pa * a) * p.mu_r * p.mu_r * R2;
  }
  /// Energy stored in the spring at contact radius a [J].
  static double energy(double a, const ContactProps& p, const ContactState& s) {
    const double kr = stiffness(a, p);
    return kr > 0 ? 0.5 * norm2(s.roll_torque_Nm) / kr : 0.0;
  }
  /// a: contact radius now, a_old: at the last step (stiffness-change work, see Dissipation).
  FJ_DEM_KERNEL static void apply(const ContactInput& in, const ContactProps& p, double a,
                                  double a_old, double fn_ref, ContactState& s, Vec3& torque,
                                  Dissipation& e) {
    const Vec3 wr = in.w_rel_rad_s - dot(in.w_rel_rad_s, in.n) * in.n;
    const double m2old = norm2(s.roll_torque_Nm);
    if (m2old > 0) {
      s.roll_torque_Nm -= dot(s.roll_torque_Nm, in.n) * in.n;
      const double m2new = norm2(s.roll_torque_Nm);
      if (m2new > 0) s.roll_torque_Nm *= std::sqrt(m2old / m2new);
    }
    const double kr = stiffness(a, p);
    if (m2old > 0) {
      // the spring held M_old at k_r(a_old); at k_r(a) the same torque stores 0.5 M^2 / k_r
      const double kr_old = stiffness(a_old, p);
      if (kr_old > 0)
        e.stiffness_change +=
            kr > 0 ? 0.5 * m2old * (kr - kr_old) / (kr_old * kr) : 0.5 * m2old / kr_old;
    }
    if (!(kr > 0)) {
      s.roll_torque_Nm = {};
      return;
    }
    const Vec3 m_old = s.roll_torque_Nm;
    s.roll_torque_Nm -= kr * in.dt_s * wr;
    const double mmax = p.mu_r * p.R_m * fn_ref;
    const double m2 = norm2(s.roll_torque_Nm);
    if (m2 > mmax * mmax) {
      // as the Coulomb truncation of MindlinTangential: work into the spring over the rotation
      // (M_old - M_trial) / k_r by the trapezoid rule minus the change of 0.5 |M|^2 / k_r, which
      // is 0.5 (M_trial - M_lim).(M_old + M_lim) / k_r (steady rolling: the limiting torque over
      // the plastic rotation (|M_trial| - |M_max|) / k_r)
      const double scale = mmax / std::sqrt(m2);
      const Vec3 m_trial = s.roll_torque_Nm;
      s.roll_torque_Nm *= scale;
      e.rolling += 0.5 * dot(m_trial - s.roll_torque_Nm, m_old + s.roll_torque_Nm) / kr;
      torque += s.roll_torque_Nm;
    } else {
      torque += s.roll_torque_Nm;
      if constexpr (!kEpsd2) {
        const double cr = p.eta_r * 2.0 * std::sqrt(p.I_roll_kg_m2 * kr);
        torque += -cr * wr;
        e.rolling += cr * norm2(wr) * in.dt_s;  // (not the exact form: see Dissipation)
      }
    }
    s.e_el_J += 0.5 * norm2(s.roll_torque_Nm) / kr;
  }
};

/// A contact model composed of policies at compile time.
template <class Normal, class Tangential, class Cohesion, class Rolling>
struct ContactModel {
  using N = Normal;
  using T = Tangential;
  using C = Cohesion;
  using R = Rolling;
  static constexpr bool kCohesive = Cohesion::kEnabled;

  /// Contact radius of the last evaluation of s (recomputed from the overlap for a state restored
  /// from a format-1 restart, which did not store it) [m].
  static double last_radius(const ContactState& s, const ContactProps& p) {
    return (s.flags & ContactState::kRadiusUnknown) ? Cohesion::radius(s.delta_m, p) : s.a_m;
  }

  /// Ends a contact: its remaining stored non-Hertz energy is lost (JKR hysteresis), and so is
  /// the energy of the tangential and rolling springs (stiffness-change work). Resets s.
  /// Used where the contact ends without a next evaluation (a lost grain, a wall feature that
  /// left the hit list): the viscous forces' last half step is closed with the velocity of their
  /// own evaluation, v_c = -F_d / gamma, i.e. |F_d|^2 / gamma dt / 2 (see Dissipation). dt_s:
  /// time step.
  static void end(ContactState& s, const ContactProps& p, Dissipation& e, double dt_s) {
    if (s.flags & ContactState::kActive) {
      const double a = last_radius(s, p);
      const double gn = Normal::damping(a, p), gt = Tangential::damping(a, p);
      const double fdn = last_normal_damping(s, p, a);
      if (gn > 0) e.normal_damping += 0.5 * dt_s * fdn * fdn / gn;
      if (gt > 0) e.tangential_damping += 0.5 * dt_s * norm2(s.fdt_prev_N) / gt;
    }
    end_springs(s, p, e);
  }
  /// Ends a contact found separated at an evaluation with input in: the viscous forces of the
  /// last evaluation pay their second half step with this evaluation's velocities, exactly.
  static void end(ContactState& s, const ContactProps& p, Dissipation& e, const ContactInput& in) {
    const double fdn = last_normal_damping(s, p, last_radius(s, p));
    e.normal_damping += -0.5 * in.dt_s * fdn * dot(in.n, in.vc_m_per_s);
    e.tangential_damping += -0.5 * in.dt_s * dot(s.fdt_prev_N, in.vc_m_per_s);
    end_springs(s, p, e);
  }
  /// The normal damping force -gamma_n v_n of the last evaluation of an active contact s at its
  /// radius a = last_radius(s, p): the stored total fn_N minus the elastic force of that radius
  /// (with cohesion: its stored non-Hertz part f_coh_prev_N) [N, > 0 repulsive]. Exact up to the
  /// rounding of fn_N (eps |fn_N|).
  static double last_normal_damping(const ContactState& s, const ContactProps& p, double a) {
    double f_el;
    if constexpr (!kCohesive)
      f_el = Normal::elastic(a, p);
    else if constexpr (Cohesion::kHertzRadius)
      f_el = Normal::elastic(a, p) + s.f_coh_prev_N;
    else
      f_el = hertz_force_of_overlap(s.delta_m, p) + s.f_coh_prev_N;
    return s.fn_N - f_el;
  }
  /// The non-viscous part of ending a contact (cohesion, springs); resets s.
  static void end_springs(ContactState& s, const ContactProps& p, Dissipation& e) {
    if constexpr (kCohesive) e.cohesion += s.u_coh_J;
    if (s.flags & ContactState::kActive) {
      const double a = last_radius(s, p);
      e.stiffness_change += Tangential::energy(a, p, s) + Rolling::energy(a, p, s);
    }
    s = ContactState{};
  }

  /// Returns false (and ends the contact) when not in contact; else fills out and updates s.
  FJ_DEM_KERNEL static bool compute(const ContactInput& in, const ContactProps& p, ContactState& s,
                                    ContactOutput& out, Dissipation& e) {
    if (!Cohesion::in_contact(in.delta_m, p, s)) {
      if (s.flags & ContactState::kActive) end(s, p, e, in);
      return false;
    }
    const bool fresh = !(s.flags & ContactState::kActive);
    const double a_old = fresh ? 0.0 : last_radius(s, p);
    const double fdn_old = fresh ? 0.0 : last_normal_damping(s, p, a_old);
    s.flags = (s.flags | ContactState::kActive) & ~ContactState::kRadiusUnknown;
    const double a = Cohesion::radius(in.delta_m, p);
    s.a_m = a;
    const double f_coh = Cohesion::extra_force(in, a, p);
    const double f_el = Normal::elastic(a, p) + f_coh;
    // Hertz energy 8/15 Y* sqrt(R*) d^(5/2), = 8/15 Y* d^2 a when a = sqrt(R* d)
    if constexpr (Cohesion::kHertzRadius)
      s.e_el_J = 8.0 / 15.0 * p.Y_Pa * (in.delta_m * in.delta_m) * a;
    else
      s.e_el_J = hertz_energy_of_overlap(in.delta_m, p);
    if constexpr (kCohesive) {
      // energy of the non-Hertz part of the elastic force, trapezoid in the overlap (with the
      // Hertz radius that part is the cohesion force itself)
      const double f_extra =
          Cohesion::kHertzRadius ? f_coh : f_el - hertz_force_of_overlap(in.delta_m, p);
      if (fresh) {
        s.u_coh_J = f_extra * std::max(in.delta_m, 0.0);
      } else {
        s.u_coh_J += 0.5 * (f_extra + s.f_coh_prev_N) * (in.delta_m - s.delta_m);
      }
      s.f_coh_prev_N = f_extra;
      s.e_el_J += s.u_coh_J;
    }
    s.delta_m = in.delta_m;
    const double vn = dot(in.vc_m_per_s, in.n);
    const double gn = Normal::damping(a, p);
    const double fn = f_el - gn * vn;
    // the damping part of fn, and its work with the last one's (see Dissipation)
    e.normal_damping += -0.5 * in.dt_s * ((fdn_old + -(gn * vn)) * vn);
    out.fn_N = fn;
    s.fn_N = fn;
    out.force_N = fn * in.n;
    out.roll_torque_Nm = {};
    const double fn_ref = std::abs(fn + Cohesion::limit_offset(p));
    Tangential::apply(in, p, a, a_old, vn, fn_ref, s, out.force_N, e);
    Rolling::apply(in, p, a, a_old, fn_ref, s, out.roll_torque_Nm, e);
    return true;
  }
};

}  // namespace fj::granular
