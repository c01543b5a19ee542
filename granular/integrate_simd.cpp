// focusjet granular: the velocity-Verlet grain loops as vector loops (see integrate_simd.hpp).
#include "granular/integrate_simd.hpp"

namespace fj::granular {

#define FJ_DEM_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))

namespace {
/// Grain i's half kick v += (h / m) f, w += (h / I) t (unchanged where lost); a lane of the loops
/// below.
[[gnu::always_inline]] inline void kick_grain(double* v, double* w, const double* f,
                                              const double* t, const double* m_kg,
                                              const double* I_kg_m2, const std::uint8_t* lost,
                                              std::size_t i, double h_s) {
  const bool frozen = lost[i] != 0;  // (left the domain: unchanged)
  const double sm = h_s / m_kg[i], si = h_s / I_kg_m2[i];
  const std::size_t a = 3 * i;
  const double vx = v[a] + sm * f[a], vy = v[a + 1] + sm * f[a + 1], vz = v[a + 2] + sm * f[a + 2];
  const double wx = w[a] + si * t[a], wy = w[a + 1] + si * t[a + 1], wz = w[a + 2] + si * t[a + 2];
  v[a] = frozen ? v[a] : vx;
  v[a + 1] = frozen ? v[a + 1] : vy;
  v[a + 2] = frozen ? v[a + 2] : vz;
  w[a] = frozen ? w[a] : wx;
  w[a + 1] = frozen ? w[a + 1] : wy;
  w[a + 2] = frozen ? w[a + 2] : wz;
}
}  // namespace

FJ_DEM_CLONES void kick_drift(Vec3* x_m, Vec3* v_m_per_s, Vec3* w_rad_s, const Vec3* f_N,
                              const Vec3* t_Nm, const double* m_kg, const double* I_kg_m2,
                              const std::uint8_t* lost, std::size_t i0, std::size_t i1, double h_s,
                              double dt_s) {
  double* const x = &x_m->x;
  double* const v = &v_m_per_s->x;
#pragma omp simd
  for (std::size_t i = i0; i < i1; ++i) {
    kick_grain(v, &w_rad_s->x, &f_N->x, &t_Nm->x, m_kg, I_kg_m2, lost, i, h_s);
    const bool frozen = lost[i] != 0;
    const std::size_t a = 3 * i;
    x[a] = frozen ? x[a] : x[a] + dt_s * v[a];
    x[a + 1] = frozen ? x[a + 1] : x[a + 1] + dt_s * v[a + 1];
    x[a + 2] = frozen ? x[a + 2] : x[a + 2] + dt_s * v[a + 2];
  }
}

FJ_DEM_CLONES void half_kick(Vec3* v_m_per_s, Vec3* w_rad_s, const Vec3* f_N, const Vec3* t_Nm,
                             const double* m_kg, const double* I_kg_m2, const std::uint8_t* lost,
                             std::size_t i0, std::size_t i1, double h_s) {
#pragma omp simd
  for (std::size_t i = i0; i < i1; ++i)
    kick_grain(&v_m_per_s->x, &w_rad_s->x, &f_N->x, &t_Nm->x, m_kg, I_kg_m2, lost, i, h_s);
}

FJ_DEM_CLONES double max_displacement2(const Vec3* x_m, const Vec3* x_ref_m,
                                       const std::uint8_t* lost, std::size_t i0, std::size_t i1,
                                       const std::uint32_t* skip, std::size_t n_skip) {
  const double* const x = &x_m->x;
  const double* const r = &x_ref_m->x;
  double m2 = 0;
  if (n_skip == 0) {
#pragma omp simd reduction(max : m2)
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t a = 3 * i;
      const double dx = x[a] - r[a], dy = x[a + 1] - r[a + 1], dz = x[a + 2] - r[a + 2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      const double c = lost[i] != 0 ? 0.0 : d2;
      m2 = m2 < c ? c : m2;
    }
    return m2;
  }
  std::size_t s = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    if (s < n_skip && skip[s] == i) {
      ++s;
      continue;
    }
    if (lost[i]) continue;
    const std::size_t a = 3 * i;
    const double dx = x[a] - r[a], dy = x[a + 1] - r[a + 1], dz = x[a + 2] - r[a + 2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    m2 = m2 < d2 ? d2 : m2;
  }
  return m2;
}

#undef FJ_DEM_CLONES

}  // namespace fj::granular
