// focusjet liquid module: case keys and run kinds.
//
// The oil defaults follow the paper (Kobayashi, Pradipto & Tagawa, "Granular focused jet"):
// silicone oil KF-96L-10cs listed at 0.82 g/cm^3 (standard 10 cSt PDMS is about 0.935 g/cm^3).
// Run kind liquid.pressure_impulse: the pressure impulse of the column at the tube's stop
// (Cooker & Peregrine 1995; Antkowiak et al. 2007), see liquid/impulse.hpp and docs/liquid.md.
#include "liquid/module.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/scene.hpp"
#include "liquid/cavitation/check.hpp"
#include "liquid/impulse.hpp"

namespace fj::liquid {

namespace {

void write_fields(RunContext& ctx, const ImpulseCase& ic, const ImpulseSolution& s) {
  const double rhoU0 = ic.density_kg_per_m3 * ic.U0_m_per_s;
  const Mesh& m = s.mesh;
  std::vector<double> pts, P, du;
  for (const Point2& q : m.nodes) pts.insert(pts.end(), {q.r, q.z, 0.0});
  for (double u : s.fem.u) P.push_back(rhoU0 * u);
  for (const auto& g : nodal_gradient(m, s.fem.u))
    du.insert(du.end(), {-ic.U0_m_per_s * g[0], -ic.U0_m_per_s * g[1], 0.0});
  std::vector<std::int64_t> tri;
  const int np = m.nodes_per_tri();
  for (const auto& t : m.tri)
    for (int a = 0; a < np; ++a) tri.push_back(t[a]);
  std::vector<double> sr, sz, sdu, st;
  for (std::size_t i = 0; i < m.surface_nodes.size(); ++i) {
    sr.push_back(m.nodes[m.surface_nodes[i]].r);
    sz.push_back(m.nodes[m.surface_nodes[i]].z);
    sdu.push_back(-s.fem.surface_flux[i]);
    st.push_back(m.surface_t[i]);
  }
  H5Writer h5(ctx.path("fields.h5"));
  h5.write("/mesh/points", pts, 3);
  h5.write("/mesh/triangles", tri, static_cast<std::size_t>(np));
  h5.write("/fields/pressure_impulse_Pa_s", P);
  h5.write("/fields/velocity_jump_m_per_s", du, 3);
  h5.write("/surface/r_m", sr);
  h5.write("/surface/z_m", sz);
  h5.write("/surface/parameter_t", st);
  h5.write("/surface/normal_velocity_jump_over_U0", sdu);
  h5.attribute("U0_m_per_s", ic.U0_m_per_s);
  h5.attribute("density_kg_per_m3", ic.density_kg_per_m3);
  h5.commit();
  XdmfIndex x;
  XdmfIndex::Grid g;
  g.name = "liquid column";
  g.topology = np == 6 ? "Triangle_6" : "Triangle";
  g.topology_h5 = "fields.h5:/mesh/triangles";
  g.n_cells = m.tri.size();
  g.nodes_per_cell = static_cast<std::size_t>(np);
  g.geometry_h5 = "fields.h5:/mesh/points";
  g.n_points = m.nodes.size();
  g.dim = 3;
  g.attributes.push_back({"pressure_impulse_Pa_s", "fields.h5:/fields/pressure_impulse_Pa_s",
                          m.nodes.size(), 1, false});
  g.attributes.push_back({"velocity_jump_m_per_s", "fields.h5:/fields/velocity_jump_m_per_s",
                          m.nodes.size(), 3, false});
  x.add(g);
  x.write(ctx.path("fields.xdmf"));
  std::ostringstream csv;
  csv.precision(12);
  csv << "t,r_m,z_m,normal_velocity_jump_over_U0\n";
  for (std::size_t i = 0; i < sr.size(); ++i)
    csv << st[i] << "," << sr[i] << "," << sz[i] << "," << sdu[i] << "\n";
  atomic_write(ctx.path("surface_profile.csv"), csv.str());
}

void run_impulse(RunContext& ctx) {
  const ImpulseCase ic = impulse_case(ctx.cfg);
  const double R = ic.column.radius_m();
  ctx.log.info("meniscus: " + ic.profile->describe() + "; height " +
               std::to_string(ic.profile->wall_height_m() / R) + " R; liquid under the apex " +
               std::to_string(ic.column.depth_below_apex_m / R) + " R");
  SolverOptions so = ic.solver;
  so.threads = ctx.threads;
  const auto t0 = std::chrono::steady_clock::now();
  const ImpulseSolution s = solve_impulse(ic.column, ic.mesh, so);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ctx.timers.add("assembly", s.fem.assembly_s);
  ctx.timers.add("solve", s.fem.solve_s);
  ctx.timers.add("mesh + flux recovery + energy", total - s.fem.assembly_s - s.fem.solve_s);
  double err = 0;
  if (ctx.cfg.boolean("liquid.error_estimate")) {
    ScopedTimer t(ctx.timers, "error estimate (coarser mesh)");
    MeshParams coarse = ic.mesh;
    coarse.h_over_R *= 2;
    err = std::abs(s.f - solve_impulse(ic.column, coarse, so).f);
  }
  if (!std::isfinite(s.f) || !std::isfinite(s.energy_m3))
    throw RunRefused("non-finite pressure impulse (solver failure)");
  const double rho = ic.density_kg_per_m3, U0 = ic.U0_m_per_s;
  auto& S = ctx.summary;
  S.set("apex_velocity_over_U0", s.f);
  S.set("apex_velocity_tube_frame_over_U0", s.f - 1.0);
  S.set("contact_line_velocity_over_U0", s.contact_line_du_n);
  S.set("impulse_kinetic_energy_J", std::numbers::pi * rho * U0 * U0 * s.energy_m3);
  S.set("fem_dofs", s.fem.dofs);
  S.set("fem_element_order", ic.mesh.order);
  S.set("fem_error_estimate", err);
  S.set("assembly_time_s", s.fem.assembly_s);
  S.set("solve_time_s", s.fem.solve_s);
  S.set("U0_m_per_s", U0);
  S.set("apex_velocity_m_per_s", s.f * U0);
  S.set("apex_velocity_tube_frame_m_per_s", (s.f - 1.0) * U0);
  S.set("depth_below_apex_m", ic.column.depth_below_apex_m);
  S.set("meniscus_height_m", ic.profile->wall_height_m());
  S.set("pressure_impulse_bottom_center_Pa_s", rho * U0 * s.fem.u[0]);
  S.set("column_kinetic_energy_J",
        0.5 * rho * U0 * U0 * std::numbers::pi * R * R * ic.column.depth_below_apex_m);
  S.set("fem_nnz", s.fem.nnz);
  S.set("fem_h_min_m", s.mesh.h_min_m);
  S.set("fem_h_max_m", s.mesh.h_max_m);
  S.set("fem_solver", ic.solver.backend == Backend::Petsc ? "petsc" : "cholmod");
  ctx.log.info("f = du_z(apex)/U0 = " + std::to_string(s.f) + " (error estimate " +
               std::to_string(err) + "), " + std::to_string(s.fem.dofs) + " dofs");
  if (ctx.cfg.boolean("liquid.write_fields")) {
    ScopedTimer t(ctx.timers, "output");
    write_fields(ctx, ic, s);
  }
}

}  // namespace

void register_module(Registry& r) {
  Schema& s = r.schema();
  s.real(
      "liquid.contact_angle_deg", 0.0, Range::closed(0.0, 90.0),
      "static contact angle theta of the meniscus at the wall [deg] (0 = hemisphere, 90 = flat)");
  s.real("liquid.density_kg_per_m3", 820.0, Range::positive(),
         "liquid density [kg/m^3] (paper: 0.82 g/cm^3; standard 10 cSt PDMS ~935)");
  s.real("liquid.surface_tension_N_per_m", 20.1e-3, Range::nonnegative(),
         "surface tension [N/m] (10 cSt PDMS: ~20.1 mN/m)");
  s.real("liquid.kinematic_viscosity_m2_per_s", 10e-6, Range::nonnegative(),
         "kinematic viscosity [m^2/s] (10 cSt)");
  s.string("liquid.meniscus", "spherical_cap", {"spherical_cap", "young_laplace", "table"},
           "free-surface shape at impact: spherical cap of the contact angle (free fall), "
           "Young-Laplace with liquid.effective_gravity_m_per_s2, or a table file");
  s.string("liquid.meniscus_table_file", "", {},
           "profile table for liquid.meniscus = \"table\": lines 'r z' [m], r from 0 to R "
           "(relative paths from the case file)");
  s.real("liquid.effective_gravity_m_per_s2", 0.0, Range::nonnegative(),
         "effective gravity in the tube frame for the Young-Laplace meniscus [m/s^2] (0 in free "
         "fall, 9.81 at rest)");
  s.string("liquid.fill_height_reference", "wall", {"wall", "axis"},
           "where scene.fill_height_m is measured: at the wall (contact line) or on the axis "
           "(apex)");
  s.integer("liquid.fem_order", 2, Range::closed(1, 2), "Lagrange element order (1 or 2)");
  s.real("liquid.mesh_size_over_R", 0.05, Range::left_open(0.0, 0.5),
         "bulk element size h / R (mapped mesh)");
  s.real("liquid.mesh_grading", 0.99, Range::right_open(0.0, 1.0),
         "grading toward the free surface, apex and contact line: cells there are (1 - grading) h");
  s.real("liquid.mesh_grading_length_over_R", 0.15, Range::positive(),
         "distance over which the graded cells grow back to h [R]");
  s.string("liquid.solver", "cholmod", {"cholmod", "petsc"},
           "linear solver: CHOLMOD sparse Cholesky or PETSc KSP (PETSc builds)");
  s.string("liquid.petsc_options", "", {},
           "PETSc options, e.g. \"-ksp_type cg -pc_type gamg\" (default CG + GAMG)");
  s.real("liquid.petsc_rtol", 1e-12, Range::open(0.0, 1.0), "PETSc KSP relative tolerance");
  s.boolean("liquid.error_estimate", true,
            "estimate the error in f by a second solve on the next coarser mesh (2 h)");
  s.boolean("liquid.write_fields", true, "write P and du on the mesh (fields.h5 + fields.xdmf)");
  s.integer("liquid.converge_levels", 3, Range::closed(1, 6),
            "focusjet converge: P2 levels h/R = 0.1 / 2^k (P1 one more); reference one finer");

  Runner ri;
  ri.kind = "liquid.pressure_impulse";
  ri.doc =
      "pressure impulse of the liquid column at the tube's stop (axisymmetric P1/P2 FEM): "
      "focusing factor f, tube-frame apex velocity, kinetic energy";
  ri.validate = [](const Case& c) {
    if (c.str("liquid.meniscus") == "table" && c.str("liquid.meniscus_table_file").empty())
      throw c.error("liquid.meniscus_table_file", "required when liquid.meniscus = \"table\"");
    if (c.str("liquid.meniscus") == "young_laplace" &&
        !(c.real("liquid.surface_tension_N_per_m") > 0))
      throw c.error("liquid.surface_tension_N_per_m", "must be > 0 for the Young-Laplace meniscus");
    if (c.str("liquid.solver") == "petsc" && !petsc_available())
      throw c.error("liquid.solver",
                    "\"petsc\" needs a build with -DFOCUSJET_WITH_PETSC=ON; allowed here: cholmod");
  };
  ri.physics = [](const Case& c) {
    std::vector<PhysicsItem> v{
        {"pressure impulse, incompressible potential flow (Cooker & Peregrine 1995)", true,
         "impact short compared with the flow time"},
        {"meniscus: " + c.str("liquid.meniscus"), true, "shape at impact"},
        {"viscosity", false, "impulse limit: no time for a boundary layer"},
        {"jet evolution after the impulse", false, "see the liquid jet run kinds"}};
    liquid::cavitation::append_incompressible_check(c, v);
    return v;
  };
  ri.run = [](RunContext& ctx) {
    run_impulse(ctx);
    liquid::cavitation::write_check(ctx);
  };
  ri.converge = [](RunContext& ctx) {
    converge(ctx.cfg, ctx.outdir, ctx.log);
    ctx.summary.set("converge_table", "converge.csv");
  };
  r.add(std::move(ri));
}

}  // namespace fj::liquid
