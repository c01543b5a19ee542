// focusjet granular: materials and the one place where effective contact properties are formed.
//
// Effective properties follow the LIGGGHTS Hertz-Mindlin conventions (LIGGGHTS-PUBLIC docs,
// gran_model_hertz / normal_model_hertz.h, tangential_model_history.h):
//   Y* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)
//   G* = 1 / (2 (2 - nu1)(1 + nu1)/E1 + 2 (2 - nu2)(1 + nu2)/E2)
//   R* = 1 / (1/R1 + 1/R2),  m* = 1 / (1/m1 + 1/m2)     (a wall has R, m -> infinity: 1/inf = 0)
//   beta = ln e / sqrt(ln^2 e + pi^2)                    (damping from restitution e)
// A rigid material (wall) contributes 0 to the compliances. Friction, rolling friction and
// restitution of two different materials: geometric mean (LIGGGHTS takes them from a per type-pair
// matrix; identical materials give the material's own value). Work of adhesion of two materials:
// W12 = sqrt(W1 W2) (Berthelot / Girifalco-Good rule), energy density likewise.
//
// Surface energy convention (JKR): W is the work of adhesion, W = 2 gamma for identical surfaces
// (gamma = surface energy of one surface). Pull-off force 1.5 pi W R* (Johnson, Kendall & Roberts
// 1971; Eidevag et al. 2019, Powder Technol.), equal to LAMMPS's 3 pi gamma R*.
//
// Rayleigh time (LIGGGHTS fix check/timestep/gran): T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766).
// Hertz contact duration (Johnson, Contact Mechanics 1985): t_H = 2.868 (m*^2 / (R* Y*^2 v))^(1/5).
#pragma once

#include <cmath>
#include <limits>
#include <string>

namespace fj::granular {

inline constexpr double kPi = 3.14159265358979323846;

/// One granular or wall material [SI].
struct Material {
  std::string name = "default";
  double density_kg_per_m3 = 2500.0;
  double youngs_modulus_Pa = 630e6;
  double poisson_ratio = 0.24;
  double restitution = 0.2;                       ///< normal coefficient of restitution e in (0, 1]
  double friction = 0.5;                          ///< sliding friction mu
  double rolling_friction = 0.05;                 ///< rolling friction mu_r
  double work_of_adhesion_J_per_m2 = 0.0;         ///< JKR W = 2 gamma
  double cohesion_energy_density_J_per_m3 = 0.0;  ///< LIGGGHTS sjkr k
  double rolling_viscous_damping = 0.0;  ///< epsd eta_r (LIGGGHTS coefficientRollingViscousDamping)
  bool rigid = false;                    ///< infinitely stiff (compliance 0), e.g. a rigid wall
  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio)); }
};

/// The material-only part of a pair's properties (precomputed per material pair).
struct MaterialPair {
  double Y_Pa = 0;            ///< Y* effective Young's modulus
  double G_Pa = 0;            ///< G* effective shear modulus
  double beta = 0;            ///< ln e / sqrt(ln^2 e + pi^2) (<= 0)
  double restitution = 1;     ///< e of the pair
  double mu = 0;              ///< sliding friction
  double mu_r = 0;            ///< rolling friction
  double W_J_per_m2 = 0;      ///< JKR work of adhesion
  double k_coh_J_per_m3 = 0;  ///< sjkr cohesion energy density
  double eta_r = 0;           ///< epsd rolling viscous damping ratio
};

/// Everything a contact kernel needs for one contact.
struct ContactProps {
  double Y_Pa, G_Pa, R_m, m_kg, beta, mu, mu_r, W_J_per_m2, k_coh_J_per_m3;
  double eta_r;         ///< epsd rolling viscous damping ratio
  double I_roll_kg_m2;  ///< epsd rolling inertia 1/(1/(I1+m1 r1^2) + 1/(I2+m2 r2^2))
};

inline double damping_beta(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + kPi * kPi);
}

/// Material part of mix(): the only place effective moduli, e, mu, mu_r, W, k are formed.
inline MaterialPair mix(const Material& a, const Material& b) {
  MaterialPair p;
  const double ca = a.rigid ? 0.0 : (1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa;
  const double cb = b.rigid ? 0.0 : (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa;
  const double ga =
      a.rigid ? 0.0 : 2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus_Pa;
  const double gb =
      b.rigid ? 0.0 : 2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus_Pa;
  p.Y_Pa = 1.0 / (ca + cb);
  p.G_Pa = 1.0 / (ga + gb);
  p.restitution = std::sqrt(a.restitution * b.restitution);
  p.beta = damping_beta(p.restitution);
  p.mu = std::sqrt(a.friction * b.friction);
  p.mu_r = std::sqrt(a.rolling_friction * b.rolling_friction);
  p.W_J_per_m2 = std::sqrt(a.work_of_adhesion_J_per_m2 * b.work_of_adhesion_J_per_m2);
  p.k_coh_J_per_m3 =
      std::sqrt(a.cohesion_energy_density_J_per_m3 * b.cohesion_energy_density_J_per_m3);
  p.eta_r = std::sqrt(a.rolling_viscous_damping * b.rolling_viscous_damping);
  return p;
}

/// One body of a contact: radius, mass, moment of inertia (infinite for a wall).
struct Body {
  double r_m, m_kg, I_kg_m2;
  static Body wall() {
    const double inf = std::numeric_limits<double>::infinity();
    return {inf, inf, inf};
  }
};

/// Geometric part of mix(): R*, m* and the rolling inertia (a wall: R, m, I -> infinity).
inline ContactProps mix(const MaterialPair& mp, const Body& a, const Body& b) {
  ContactProps c;
  c.Y_Pa = mp.Y_Pa;
  c.G_Pa = mp.G_Pa;
  c.R_m = 1.0 / (1.0 / a.r_m + 1.0 / b.r_m);
  c.m_kg = 1.0 / (1.0 / a.m_kg + 1.0 / b.m_kg);
  c.beta = mp.beta;
  c.mu = mp.mu;
  c.mu_r = mp.mu_r;
  c.W_J_per_m2 = mp.W_J_per_m2;
  c.k_coh_J_per_m3 = mp.k_coh_J_per_m3;
  c.eta_r = mp.eta_r;
  c.I_roll_kg_m2 = 1.0 / (1.0 / (a.I_kg_m2 + a.m_kg * a.r_m * a.r_m) +
                          1.0 / (b.I_kg_m2 + b.m_kg * b.r_m * b.r_m));
  return c;
}

/// Rayleigh time of a sphere of radius r_m of material m [s].
inline double rayleigh_time_s(const Material& m, double r_m) {
  return kPi * r_m * std::sqrt(m.density_kg_per_m3 / m.shear_modulus_Pa()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

/// Elastic Hertz contact duration at normal impact speed v [s].
inline double hertz_contact_time_s(const ContactProps& p, double v_m_per_s) {
  return 2.868 * std::pow(p.m_kg * p.m_kg / (p.R_m * p.Y_Pa * p.Y_Pa * v_m_per_s), 0.2);
}
/// Elastic Hertz maximum overlap at normal impact speed v [m].
inline double hertz_max_overlap_m(const ContactProps& p, double v_m_per_s) {
  return std::pow(15.0 * p.m_kg * v_m_per_s * v_m_per_s / (16.0 * p.Y_Pa * std::sqrt(p.R_m)), 0.4);
}
/// Elastic Hertz peak normal force at normal impact speed v [N].
inline double hertz_max_force_N(const ContactProps& p, double v_m_per_s) {
  return 4.0 / 3.0 * p.Y_Pa * std::sqrt(p.R_m) * std::pow(hertz_max_overlap_m(p, v_m_per_s), 1.5);
}

}  // namespace fj::granular
