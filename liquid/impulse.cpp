// focusjet liquid: pressure-impulse solve, case setup and the convergence study (impulse.hpp).
#include "liquid/impulse.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "common/scene.hpp"
#include "liquid/series.hpp"

namespace fj::liquid {

LaplaceSolution solve_column(const Column& col, const MeshParams& mp, const LaplaceData& data,
                             const SolverOptions& so) {
  LaplaceSolution s;
  s.mesh = build_mesh(col, mp);
  s.fem = solve_laplace(s.mesh, data, so);
  return s;
}

ImpulseSolution solve_impulse(const Column& col, const MeshParams& mp, const SolverOptions& so) {
  ImpulseSolution s;
  s.mesh = build_mesh(col, mp);
  LaplaceData d;
  d.bottom_flux = [](double, double) { return 1.0; };
  s.fem = solve_laplace(s.mesh, d, so);
  s.f = -s.fem.surface_flux.front();
  s.contact_line_du_n = -s.fem.surface_flux.back();
  s.energy_m3 = energy_integral(s.mesh, s.fem.u);
  return s;
}

ImpulseCase impulse_case(const Case& c) {
  ImpulseCase ic;
  const Scene sc = scene_from(c);
  const double R = sc.tube_radius_m();
  const double theta = c.real("liquid.contact_angle_deg") * std::numbers::pi / 180.0;
  const std::string kind = c.str("liquid.meniscus");
  if (kind == "spherical_cap") {
    ic.profile = spherical_cap(R, theta);
  } else if (kind == "young_laplace") {
    const auto yl =
        young_laplace(R, theta, c.real("liquid.effective_gravity_m_per_s2"),
                      c.real("liquid.density_kg_per_m3"), c.real("liquid.surface_tension_N_per_m"));
    ic.profile = tabulated(R, yl.points);
  } else {
    std::filesystem::path f = c.str("liquid.meniscus_table_file");
    if (f.is_relative()) f = c.file.parent_path() / f;
    try {
      ic.profile = tabulated(R, read_profile_table(f));
    } catch (const std::invalid_argument& e) {
      throw c.error("liquid.meniscus_table_file", e.what());
    }
  }
  ic.fill_height_m = sc.fill_height_m;
  ic.fill_reference = c.str("liquid.fill_height_reference");
  const double depth = ic.fill_reference == "axis" ? sc.fill_height_m
                                                   : sc.fill_height_m - ic.profile->wall_height_m();
  if (!(depth > 0))
    throw RunRefused("the meniscus touches the tube bottom: meniscus height " +
                     std::to_string(ic.profile->wall_height_m()) +
                     " m >= fill height at the wall " + std::to_string(sc.fill_height_m) +
                     " m (scene.fill_height_m); fill higher");
  ic.column = Column{ic.profile.get(), depth};
  ic.mesh.order = static_cast<int>(c.integer("liquid.fem_order"));
  ic.mesh.h_over_R = c.real("liquid.mesh_size_over_R");
  ic.mesh.grading = c.real("liquid.mesh_grading");
  ic.mesh.grading_length_over_R = c.real("liquid.mesh_grading_length_over_R");
  ic.solver.backend = c.str("liquid.solver") == "petsc" ? Backend::Petsc : Backend::Cholmod;
  ic.solver.petsc_options = c.str("liquid.petsc_options");
  ic.solver.rtol = c.real("liquid.petsc_rtol");
  ic.density_kg_per_m3 = c.real("liquid.density_kg_per_m3");
  ic.U0_m_per_s = sc.U0_m_per_s();
  return ic;
}

namespace {
// Surface samples, uniform in the profile parameter t over the whole surface (apex to contact
// line).
std::vector<double> profile_samples() {
  std::vector<double> t;
  for (int i = 0; i <= 2000; ++i) t.push_back(i / 2000.0);
  return t;
}
// du_n / U0 = -grad P . n (n the outward normal, out of the liquid) of the collocation solution at
// profile parameter t; the tangent by a one-sided/central difference of the profile.
double collocation_du_n(const MeniscusCollocation& mc, const Column& col, double t) {
  const double dt = 1e-6;
  const double ta = std::max(0.0, t - dt), tb = std::min(1.0, t + dt);
  const Point2 pa = col.profile->at(ta), pb = col.profile->at(tb), p = col.profile->at(t);
  const double Tr = pb.r - pa.r, Tz = pb.z - pa.z, T = std::hypot(Tr, Tz);
  const auto g = mc.grad(p.r, col.depth_below_apex_m + p.z);
  return -(g[0] * (-Tz / T) + g[1] * (Tr / T));
}
}  // namespace

std::vector<ConvergeRow> converge_study(const Column& col, const MeshParams& base,
                                        const SolverOptions& so, int levels_p1, int levels_p2,
                                        double* f_reference, std::string* reference) {
  const double h0 = base.h_over_R;
  const double R = col.radius_m();
  const auto ts = profile_samples();
  std::vector<double> pref;
  double fref = 0;
  // Reference: the independent Bessel collocation (liquid/series.hpp) when it resolves the
  // meniscus (P = 0 residual below 1e-9 of the depth), else P2 one level finer than the finest row.
  const MeniscusCollocation mc(col, 200);
  std::string what;
  if (mc.residual_rms() < 1e-9) {
    fref = mc.focusing_factor();
    for (double t : ts) pref.push_back(collocation_du_n(mc, col, t));
    what = "Bessel collocation (200 modes)";
  } else {
    MeshParams ref = base;
    ref.order = 2;
    ref.h_over_R = h0 / std::pow(2.0, levels_p2);
    const ImpulseSolution rs = solve_impulse(col, ref, so);
    fref = rs.f;
    for (double t : ts) pref.push_back(rs.surface_du_n(t));
    std::ostringstream o;
    o << "P2 at h/R = " << ref.h_over_R << " (collocation residual " << mc.residual_rms() << ")";
    what = o.str();
  }
  if (f_reference) *f_reference = fref;
  if (reference) *reference = what;
  std::vector<ConvergeRow> rows;
  for (int order : {1, 2}) {
    const int L = order == 1 ? levels_p1 : levels_p2;
    for (int l = 0; l < L; ++l) {
      MeshParams mp = base;
      mp.order = order;
      mp.h_over_R = h0 / std::pow(2.0, l);
      const ImpulseSolution s = solve_impulse(col, mp, so);
      ConvergeRow r;
      r.order = order;
      r.h_over_R = mp.h_over_R;
      r.dofs = s.fem.dofs;
      r.f = s.f;
      r.err_f = std::abs(s.f - fref);
      for (std::size_t i = 0; i < ts.size(); ++i) {
        const double e = std::abs(s.surface_du_n(ts[i]) - pref[i]);
        r.err_profile = std::max(r.err_profile, e);
        if (col.profile->at(ts[i]).r <= 0.9 * R)
          r.err_profile_inner = std::max(r.err_profile_inner, e);
      }
      r.assembly_s = s.fem.assembly_s;
      r.solve_s = s.fem.solve_s;
      rows.push_back(r);
    }
  }
  return rows;
}

int converge(const Case& c, const std::filesystem::path& outdir, Log& log) {
  const ImpulseCase ic = impulse_case(c);
  const int L = static_cast<int>(c.integer("liquid.converge_levels"));
  MeshParams base = ic.mesh;
  base.h_over_R = 0.1;
  double fref = 0;
  std::string what;
  const auto rows = converge_study(ic.column, base, ic.solver, L + 1, L, &fref, &what);
  std::ostringstream csv, tab;
  csv << "order,h_over_R,dofs,f,err_f,err_profile,err_profile_r_below_0.9R,assembly_s,solve_s\n";
  tab << "order  h/R       dofs        f               |f - f_ref|  max|du_n - ref|/U0  "
         "(r <= 0.9 R)  assembly_s  solve_s\n";
  for (const auto& r : rows) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%d,%.6g,%zu,%.12f,%.6e,%.6e,%.6e,%.6e,%.6e\n", r.order,
                  r.h_over_R, r.dofs, r.f, r.err_f, r.err_profile, r.err_profile_inner,
                  r.assembly_s, r.solve_s);
    csv << buf;
    std::snprintf(buf, sizeof buf,
                  "P%d     %-8.5g  %-10zu  %.12f  %.3e    %.3e           %.3e     %.4f      %.4f\n",
                  r.order, r.h_over_R, r.dofs, r.f, r.err_f, r.err_profile, r.err_profile_inner,
                  r.assembly_s, r.solve_s);
    tab << buf;
  }
  std::ostringstream head;
  head << std::setprecision(12) << "convergence of the pressure impulse: " << ic.profile->describe()
       << ", liquid under the apex " << ic.column.depth_below_apex_m / ic.column.radius_m()
       << " R; reference: " << what << ", f_ref = " << fref
       << "; profile error = max over the whole surface (apex to contact line) and over r <= 0.9 R";
  log.info(head.str());
  log.info(tab.str());
  atomic_write(outdir / "converge.csv", csv.str());
  return 0;
}

}  // namespace fj::liquid
