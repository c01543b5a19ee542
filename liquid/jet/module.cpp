// focusjet liquid jet module: keys jet.* and the run kind liquid.jet (see jet.hpp).
//
// The jet of the paper's falling tube (Kobayashi, Pradipto & Tagawa, Eq. 1-2): U0 from the
// scene, the free-surface potential flow after the stop by the boundary-integral method, and
// V_jet = L_jet / dt at dt = jet.measurement_time_s, relative to the tube.
#include "liquid/jet/module.hpp"
#include "common/format.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <sstream>

#include "common/scene.hpp"
#include "liquid/cavitation/check.hpp"
#include "liquid/cavitation/simulate.hpp"
#include "liquid/jet/jet.hpp"

namespace fj::liquid::jet {

namespace {

JetParams params_from(const Case& c) {
  const Scene sc = scene_from(c);
  JetParams p;
  p.R_m = sc.tube_radius_m();
  p.fill_height_m = sc.fill_height_m;
  p.U0_m_per_s = sc.U0_m_per_s();
  p.gravity_m_per_s2 = c.str("jet.gravity_after_stop") == "floor" ? sc.gravity_m_per_s2 : 0.0;
  p.sigma_N_per_m = c.real("liquid.surface_tension_N_per_m");
  p.rho_kg_per_m3 = c.real("liquid.density_kg_per_m3");
  p.kinematic_viscosity_m2_per_s =
      c.boolean("jet.viscous_normal_stress") ? c.real("liquid.kinematic_viscosity_m2_per_s") : 0.0;
  p.theta_rad = c.real("liquid.contact_angle_deg") * std::numbers::pi / 180;
  p.meniscus = c.str("jet.meniscus");
  p.meniscus_gravity_m_per_s2 = c.real("jet.meniscus_gravity_m_per_s2");
  p.contact_line = c.str("jet.contact_line");
  p.dynamic_viscosity_Pa_s =
      c.real("liquid.kinematic_viscosity_m2_per_s") * c.real("liquid.density_kg_per_m3");
  p.slip_length_m = c.real("jet.slip_length_m");
  p.surface_elements = static_cast<int>(c.integer("jet.surface_elements"));
  p.points_per_radian = c.real("jet.points_per_radian");
  p.h_min_over_R = c.real("jet.min_spacing_over_R");
  p.wall_h_over_R = c.real("jet.wall_spacing_over_R");
  p.wall_far_h_over_R = c.real("jet.wall_far_spacing_over_R");
  p.wall_far_depth_over_R = c.real("jet.wall_far_depth_over_R");
  p.cfl = c.real("jet.cfl");
  p.capillary_factor = c.real("jet.capillary_factor");
  p.t_end_s = c.real("jet.measurement_time_s");
  p.pinch_over_R = c.real("jet.pinch_over_R");
  p.max_markers = static_cast<int>(c.integer("jet.max_markers"));
  p.max_steps = c.integer("jet.max_steps");
  p.image_bottom = c.str("jet.bottom") == "image";
  p.lagrangian = c.str("jet.marker_motion") == "lagrangian";
  p.wall_tangential_contact_line = c.str("jet.contact_line_velocity") != "corner_estimate";
  p.wall_side_contact_line_velocity = c.str("jet.contact_line_velocity") == "wall_side";
  p.wall_film_cutoff_over_R = c.real("jet.wall_film_cutoff_over_R");
  return p;
}

/// An XDMF grid of n_triangles triangles over n_points points stored in interface.h5 under
/// `group` (its /triangles and /points), at time t.
XdmfIndex::Grid triangle_grid(const std::string& name, double t, const std::string& group,
                              std::size_t n_triangles, std::size_t n_points) {
  XdmfIndex::Grid g;
  g.name = name;
  g.time = t;
  g.topology = "Triangle";
  g.topology_h5 = "interface.h5:" + group + "/triangles";
  g.n_cells = n_triangles;
  g.nodes_per_cell = 3;
  g.geometry_h5 = "interface.h5:" + group + "/points";
  g.n_points = n_points;
  return g;
}

/// The tip displacement relative to the initial apex at time t_s [m], linearly interpolated in
/// the tip history; NaN when the history does not reach t_s.
double tip_displacement_at(const std::vector<JetSample>& history, double t_s) {
  if (history.empty() || history.back().t_s < t_s * (1 - 1e-12)) return NAN;
  for (std::size_t i = 1; i < history.size(); ++i)
    if (history[i].t_s >= t_s) {
      const JetSample &a = history[i - 1], &b = history[i];
      const double w = b.t_s > a.t_s ? (t_s - a.t_s) / (b.t_s - a.t_s) : 1.0;
      return a.z_tip_m + w * (b.z_tip_m - a.z_tip_m);
    }
  return history.back().z_tip_m;
}

/// V_jet / U0 over the matched window (common/scene.hpp: the paper's t U0 / R_T in this tube),
/// tube frame, Eq. 2; over the window reached when the run stopped before it (the reached window
/// is written beside it).
void report_matched_window(RunContext& ctx, const JetParams& p, const JetResult& r) {
  const double tw = matched_window_s(2 * p.R_m);
  const double z = tip_displacement_at(r.history, tw);
  ctx.summary.set("matched_window_s", tw);
  if (std::isfinite(z)) {
    ctx.summary.set("vjet_over_U0_matched", z / tw / p.U0_m_per_s);
    ctx.summary.set("matched_window_reached_s", tw);
  } else if (r.t_end_s > 0) {
    ctx.summary.set("vjet_over_U0_matched", r.L_jet_m / r.t_end_s / p.U0_m_per_s);
    ctx.summary.set("matched_window_reached_s", r.t_end_s);
    ctx.log.warn("the run stopped at " + format_number(r.t_end_s, 6) +
                 " s, before the matched window " + format_number(tw, 6) +
                 " s: vjet_over_U0_matched is over the window reached");
  }
}

/// The bottom forcing of jet.bottom_forcing: impulse (phi = -U0 z at 0+),
/// impact (the tube's deceleration a(t) of impact.model, rigid incompressible column) or
/// cavitation (a(t) plus the bottom piston w_b = (dV_cavity/dt) / A of the 1-D column with
/// separation and the nuclei cloud, liquid/cavitation/simulate.hpp; after
/// cavitation.end_time_s the cavity is frozen, w_b = 0). Returns a description for the log.
std::string apply_forcing(RunContext& ctx, JetParams& p) {
  const std::string f = ctx.cfg.str("jet.bottom_forcing");
  if (f == "impulse") return "impulsive stop (phi = -U0 z at t = 0+)";
  auto loading = std::make_shared<liquid::cavitation::ImpactLoading>();
  std::shared_ptr<std::vector<double>> tw, ww;
  double t_cav = 0;
  if (f == "impact") {
    *loading = liquid::cavitation::impact_from(ctx.cfg);
  } else {
    ScopedTimer tm(ctx.timers, "cavitation (1-D column, nuclei)");
    const liquid::cavitation::CavitationRun run =
        liquid::cavitation::simulate_cavitation(ctx.cfg, &ctx.log);
    *loading = run.impact;
    const liquid::cavitation::BottomHistory& b = run.bottom;
    tw = std::make_shared<std::vector<double>>();
    ww = std::make_shared<std::vector<double>>();
    for (std::size_t i = 0; i + 1 < b.t_s.size(); ++i) {
      const double dt = b.t_s[i + 1] - b.t_s[i];
      if (!(dt > 0)) continue;
      const double dV = b.gap_volume_m3[i + 1] + b.cloud_volume_m3[i + 1] - b.gap_volume_m3[i] -
                        b.cloud_volume_m3[i];
      tw->push_back(0.5 * (b.t_s[i] + b.t_s[i + 1]));
      ww->push_back(dV / dt / b.area_m2);
    }
    if (tw->empty()) throw RunRefused("cavitation forcing: the bottom history has < 2 samples");
    t_cav = b.t_s.back();
    double wmax = 0;
    for (double w : *ww) wmax = std::max(wmax, std::abs(w));
    ctx.summary.set("bottom_piston_max_m_per_s", wmax);
    ctx.summary.set("cavity_volume_end_m3", b.cavity_volume_at(t_cav));
    // The column's pressure extremes and the largest bubble in the jet run too.
    ctx.summary.set("peak_pressure_Pa", run.column.peak_pressure_Pa);
    ctx.summary.set("min_pressure_Pa", run.column.min_pressure_Pa);
    if (run.bubbles_included) {
      double vmax = 0, rmax = 0;
      for (const auto& n : run.nuclei) {
        vmax = std::max(vmax, n.r.max_wall_speed_m_per_s);
        rmax = std::max(rmax, n.r.R_max_m);
      }
      ctx.summary.set("bubble_max_radius_m", rmax);
      ctx.summary.set("bubble_model", ctx.cfg.str("bubble.model"));
      ctx.summary.set("bubble_max_wall_speed_m_per_s", vmax);
      ctx.summary.set("bubble_max_wall_mach", vmax / run.check.sound_speed_liquid_m_per_s);
    }
  }
  p.U0_m_per_s = loading->U0_m_per_s();
  p.tube_acceleration = [loading](double t) { return loading->acceleration(t); };
  p.forcing_end_s = loading->duration_s;
  p.forcing_dt_max_s = loading->duration_s / ctx.cfg.real("jet.forcing_steps_per_impact");
  p.piston_end_s = t_cav;
  p.piston_dt_max_s = ctx.cfg.real("jet.piston_max_dt_s");
  if (tw) {
    const double tend = t_cav;
    p.bottom_velocity = [tw, ww, tend](double t) {
      if (t >= tend) return 0.0;
      if (t <= tw->front()) return ww->front();
      const auto it = std::upper_bound(tw->begin(), tw->end(), t);
      if (it == tw->end()) return ww->back();
      const std::size_t k = static_cast<std::size_t>(it - tw->begin());
      const double a = (t - (*tw)[k - 1]) / ((*tw)[k] - (*tw)[k - 1]);
      return (*ww)[k - 1] + a * ((*ww)[k] - (*ww)[k - 1]);
    };
  }
  ctx.summary.set("forcing_impact_duration_s", loading->duration_s);
  return f + ": " + loading->source + ", duration " + format_number(loading->duration_s, 6) +
         " s, U0 = " + format_number(p.U0_m_per_s, 6) + " m/s" +
         (tw ? ", cavity piston to " + format_number(t_cav, 6) + " s (then frozen)" : "");
}

/// One frame of the interface series: the surface of revolution (triangles) with velocity,
/// potential, curvature, and its grid in the XDMF index.
void write_interface_frame(H5Writer& h5, XdmfIndex& xdmf, int frame, double t, const Curve& c,
                           const std::vector<double>& phi, const std::vector<double>& ur,
                           const std::vector<double>& uz, const std::vector<double>& kappa) {
  const int nth = 32;
  std::vector<double> pts, vel, ph, ka, prof;
  std::vector<std::int64_t> tri;
  const std::size_t n = c.size();
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < nth; ++j) {
      const double a = 2 * std::numbers::pi * j / nth, ca = std::cos(a), sa = std::sin(a);
      pts.insert(pts.end(), {c.r[i] * ca, c.r[i] * sa, c.z[i]});
      vel.insert(vel.end(), {ur[i] * ca, ur[i] * sa, uz[i]});
      ph.push_back(phi[i]);
      ka.push_back(kappa[i]);
    }
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (int j = 0; j < nth; ++j) {
      const std::int64_t a = static_cast<std::int64_t>(i) * nth + j;
      const std::int64_t b = static_cast<std::int64_t>(i) * nth + (j + 1) % nth;
      tri.insert(tri.end(), {a, b + nth, b, a, a + nth, b + nth});
    }
  for (std::size_t i = 0; i < n; ++i) prof.insert(prof.end(), {c.r[i], c.z[i], ur[i], uz[i]});
  const std::string g = "/frame_" + std::to_string(frame);
  h5.write(g + "/points", pts, 3);
  h5.write(g + "/triangles", tri, 3);
  h5.write(g + "/velocity_m_per_s", vel, 3);
  h5.write(g + "/phi_m2_per_s", ph);
  h5.write(g + "/curvature_per_m", ka);
  h5.write(g + "/profile_r_z_ur_uz", prof, 4);
  XdmfIndex::Grid gr =
      triangle_grid("interface_" + std::to_string(frame), t, g, tri.size() / 3, pts.size() / 3);
  gr.attributes.push_back(
      {"velocity_m_per_s", "interface.h5:" + g + "/velocity_m_per_s", pts.size() / 3, 3, false});
  gr.attributes.push_back(
      {"phi_m2_per_s", "interface.h5:" + g + "/phi_m2_per_s", ph.size(), 1, false});
  gr.attributes.push_back(
      {"curvature_per_m", "interface.h5:" + g + "/curvature_per_m", ka.size(), 1, false});
  xdmf.add(gr);
}

/// One frame of the velocity grid series: the interior velocity on the regular (r, z) grid of
/// grid_cells cells across the radius, meridian plane x = r, y = z (tube frame = lab frame after
/// the stop; velocity_jump = u + U0 e_z, the change from the pre-impact state, i.e. grad of the
/// pressure impulse / rho at t = 0+). Cells: two triangles each.
void write_velocity_grid_frame(H5Writer& h5, XdmfIndex& grid_xdmf, int frame, const JetParams& p,
                               int grid_cells, double t, const Curve& c,
                               const std::vector<double>& phi) {
  const VelocityGrid vg =
      velocity_grid(p, c, phi, grid_cells, 1e-3, p.bottom_velocity ? p.bottom_velocity(t) : 0.0);
  std::vector<double> gp, gu, gj, gphi, gin;
  std::vector<std::int64_t> gt;
  for (int j = 0; j < vg.nz; ++j)
    for (int i = 0; i < vg.nr; ++i) {
      const std::size_t m = static_cast<std::size_t>(j) * vg.nr + i;
      gp.insert(gp.end(), {vg.r_m[i], vg.z_m[j], 0.0});
      gu.insert(gu.end(), {vg.ur[m], vg.uz[m], 0.0});
      gj.insert(gj.end(), {vg.ur[m], vg.inside[m] ? vg.uz[m] + p.U0_m_per_s : 0.0, 0.0});
      gphi.push_back(vg.phi[m]);
      gin.push_back(vg.inside[m]);
    }
  for (int j = 0; j + 1 < vg.nz; ++j)
    for (int i = 0; i + 1 < vg.nr; ++i) {
      const std::int64_t a = static_cast<std::int64_t>(j) * vg.nr + i, b = a + vg.nr;
      gt.insert(gt.end(), {a, a + 1, b + 1, a, b + 1, b});
    }
  const std::string q = "/velocity_grid_" + std::to_string(frame);
  h5.write(q + "/r_m", vg.r_m);
  h5.write(q + "/z_m", vg.z_m);
  h5.write(q + "/points", gp, 3);
  h5.write(q + "/velocity_m_per_s", gu, 3);
  h5.write(q + "/velocity_jump_m_per_s", gj, 3);
  h5.write(q + "/phi_m2_per_s", gphi);
  h5.write(q + "/inside", gin);
  h5.write(q + "/time_s", std::vector<double>{t});
  if (!gt.empty()) {
    h5.write(q + "/triangles", gt, 3);
    XdmfIndex::Grid vgx =
        triangle_grid("velocity_grid_" + std::to_string(frame), t, q, gt.size() / 3, gp.size() / 3);
    for (const char* a : {"velocity_m_per_s", "velocity_jump_m_per_s"})
      vgx.attributes.push_back({a, "interface.h5:" + q + "/" + a, gp.size() / 3, 3, false});
    for (const char* a : {"phi_m2_per_s", "inside"})
      vgx.attributes.push_back({a, "interface.h5:" + q + "/" + a, gp.size() / 3, 1, false});
    grid_xdmf.add(vgx);
  }
}

/// jet.compare_with_impulse: the same case under the impulsive stop at the scene's U0 (U0_scene)
/// beside the forced run r, over its own window and over the window r reached.
void compare_with_impulsive_run(RunContext& ctx, const JetResult& r, double U0_scene) {
  ScopedTimer tm(ctx.timers, "reference impulsive run (BEM)");
  JetParams q = params_from(ctx.cfg);
  q.U0_m_per_s = U0_scene;
  const JetResult ri = run_jet(q);
  ctx.summary.set("vjet_over_U0_incompressible",
                  ri.t_end_s > 0 ? ri.L_jet_m / ri.t_end_s / q.U0_m_per_s : 0.0);
  ctx.summary.set("stop_reason_incompressible", ri.stop_reason);
  // The same over the window the forced run reached (when it stopped early): z_tip of the
  // impulsive run at that time, linearly interpolated in its tip history.
  if (r.t_end_s > 0) {
    const double z = tip_displacement_at(ri.history, r.t_end_s);
    if (std::isfinite(z))
      ctx.summary.set("vjet_over_U0_incompressible_same_window", z / r.t_end_s / q.U0_m_per_s);
  }
  ctx.log.info("reference impulsive run: V_jet/U0 = " +
               format_number(ri.L_jet_m / ri.t_end_s / q.U0_m_per_s, 6) + " (" + ri.stop_reason +
               ")");
}

void run(RunContext& ctx) {
  JetParams p = params_from(ctx.cfg);
  if (!(p.U0_m_per_s > 0))
    throw RunRefused("U0 = 0 (drop height 0 and no rebound): there is no impulse and no jet");
  const double U0_scene = p.U0_m_per_s;
  ctx.log.info("bottom forcing: " + apply_forcing(ctx, p));
  const double out_dt = ctx.cfg.real("jet.output_interval_s");
  ctx.log.info("liquid.jet: R = " + format_number(p.R_m, 6) + " m, L_G = " +
               format_number(p.fill_height_m, 6) + " m, U0 = " + format_number(p.U0_m_per_s, 6) +
               " m/s, meniscus " + p.meniscus + ", contact line " + p.contact_line +
               ", g after stop = " + format_number(p.gravity_m_per_s2, 6));
  if (p.sigma_N_per_m > 0) {
    const double Bo = p.rho_kg_per_m3 * 9.81 * p.R_m * p.R_m / p.sigma_N_per_m;
    const double We = p.rho_kg_per_m3 * p.U0_m_per_s * p.U0_m_per_s * p.R_m / p.sigma_N_per_m;
    ctx.log.info("Bond (1 g) = " + format_number(Bo, 6) + ", Weber = " + format_number(We, 6));
  }
  // Interface series: the surface of revolution (triangles) with velocity, potential, curvature.
  H5Writer h5(ctx.path("interface.h5"));
  XdmfIndex xdmf;
  xdmf.temporal = true;
  int frame = 0, grid_frames = 0;
  XdmfIndex grid_xdmf;
  grid_xdmf.temporal = true;
  const int grid_cells = static_cast<int>(ctx.cfg.integer("jet.velocity_grid_r_cells"));
  const bool grid_all = ctx.cfg.str("jet.velocity_grid_frames") == "all";
  Snapshot snap = [&](double t, const Curve& c, const std::vector<double>& phi,
                      const std::vector<double>& ur, const std::vector<double>& uz,
                      const std::vector<double>& kappa) {
    ScopedTimer tm(ctx.timers, "output");
    write_interface_frame(h5, xdmf, frame, t, c, phi, ur, uz, kappa);
    if (grid_cells > 0 && (frame == 0 || grid_all)) {
      write_velocity_grid_frame(h5, grid_xdmf, frame, p, grid_cells, t, c, phi);
      ++grid_frames;
    }
    ++frame;
  };
  Progress prog(ctx.log, "liquid.jet", p.t_end_s);
  JetResult r;
  {
    ScopedTimer tm(ctx.timers, "time stepping (BEM)");
    r = run_jet(p, out_dt, snap, [&](long step, double t) { prog.update(step, t); });
  }
  prog.finish(r.steps, r.t_end_s);
  if (ctx.cfg.str("jet.bottom_forcing") != "impulse" &&
      ctx.cfg.boolean("jet.compare_with_impulse")) {
    compare_with_impulsive_run(ctx, r, U0_scene);
  }
  h5.commit();
  xdmf.write(ctx.path("interface.xdmf"));
  if (grid_frames > 0) grid_xdmf.write(ctx.path("velocity_grid.xdmf"));
  atomic_write(ctx.path("tip.csv"), [&](std::ostream& os) {
    os << "t_s,z_tip_m,u_tip_m_per_s,z_tip_over_R,u_tip_over_U0,t_U0_over_R\n";
    os.precision(10);
    for (const auto& h : r.history)
      os << h.t_s << "," << h.z_tip_m << "," << h.u_tip_m_per_s << "," << h.z_tip_m / p.R_m << ","
         << h.u_tip_m_per_s / p.U0_m_per_s << "," << h.t_s * p.U0_m_per_s / p.R_m << "\n";
  });
  const double U0 = p.U0_m_per_s;
  const double vjet = r.t_end_s > 0 ? r.L_jet_m / r.t_end_s : 0.0;
  ctx.summary.set("U0_m_per_s", U0);
  ctx.summary.set("vjet_over_U0", vjet / U0);
  ctx.summary.set("vjet_preimpact_frame_over_U0", vjet / U0 + 1.0);
  ctx.summary.set("vjet_m_per_s", vjet);
  ctx.summary.set("vjet_from_contact_line_level_over_U0",
                  r.t_end_s > 0 ? (r.L_jet_m + r.z_apex0_m - r.z_cl_m) / r.t_end_s / U0 : 0.0);
  ctx.summary.set("apex_velocity_over_U0", r.apex_jump_over_U0);
  ctx.summary.set("apex_velocity_tube_frame_over_U0", r.apex_velocity_tube_over_U0);
  ctx.summary.set("tip_velocity_max_over_U0", r.tip_velocity_max_m_per_s / U0);
  ctx.summary.set("tip_velocity_final_over_U0",
                  r.history.empty() ? 0.0 : r.history.back().u_tip_m_per_s / U0);
  ctx.summary.set("jet_length_m", r.L_jet_m);
  ctx.summary.set("meniscus_depth_m", r.z_cl_m - r.z_apex0_m);
  ctx.summary.set("t_end_s", r.t_end_s);  // the window reached
  ctx.summary.set("measurement_time_s", p.t_end_s);
  ctx.summary.set("reached_measurement_time", r.reached);
  ctx.summary.set("stop_reason", r.stop_reason);
  ctx.summary.set("time_steps", r.steps);
  ctx.summary.set("markers_final", r.markers_final);
  ctx.summary.set("contact_line_moves", r.contact_line_moves);
  ctx.summary.set("contact_line_height_final_m", r.z_cl_final_m);
  ctx.summary.set("output_frames", frame);
  ctx.summary.set("velocity_grid_frames", grid_frames);
  ctx.summary.set("contact_angle_limited_steps", r.contact_angle_limited);
  ctx.summary.set("step_retries", r.step_retries);
  report_matched_window(ctx, p, r);
  ctx.log.info("stop: " + r.stop_reason + " at t = " + format_number(r.t_end_s, 6) + " s after " +
               std::to_string(r.steps) + " steps");
  ctx.log.info("apex jump f = " + format_number(r.apex_jump_over_U0, 6) +
               ", V_jet/U0 = " + format_number(vjet / U0, 6) + " (tube frame), tip max " +
               format_number(r.tip_velocity_max_m_per_s / U0, 6));
  // V_jet is asked for over jet.measurement_time_s: a run that stopped before it (a drop pinching
  // off at the tip, a surface or time step that could not be followed) has it only over the
  // window reached; its summary says so (t_end_s, stop_reason), the status is incomplete
  if (!r.reached)
    throw RunIncomplete(
        "the jet stopped at t = " + format_number(r.t_end_s, 6) +
        " s, before jet.measurement_time_s = " + format_number(p.t_end_s, 6) +
        " s: " + r.stop_reason +
        (r.stop_reason.rfind("pinch_off", 0) == 0
             ? " (a drop pinches off at the tip; the single surface cannot follow it)"
             : "") +
        "; V_jet/U0 = " + format_number(vjet / U0, 6) + " is over the window reached, t_end_s");
}

/// `focusjet converge` on a liquid.jet case: the impulsive-stop jet at the
/// resolution factors f of jet.converge_factors, refined together in space and time (surface
/// elements and points per radian x f; smallest marker spacing, wall spacing and CFL / f), each
/// level's V_jet/U0 against the finest one, with its run time.
void converge_jet(RunContext& ctx) {
  const Case& c = ctx.cfg;
  if (c.str("jet.bottom_forcing") != "impulse")
    throw c.error("jet.bottom_forcing",
                  "focusjet converge studies the jet solver under the impulsive stop; allowed: "
                  "\"impulse\"");
  std::vector<double> f = c.reals("jet.converge_factors");
  std::sort(f.begin(), f.end());
  f.erase(std::unique(f.begin(), f.end()), f.end());
  if (f.size() < 3)
    throw c.error("jet.converge_factors",
                  "needs at least three distinct factors (two errors against the finest)");
  const JetParams base = params_from(c);
  if (!(base.U0_m_per_s > 0))
    throw RunRefused("U0 = 0 (drop height 0 and no rebound): there is no impulse and no jet");
  struct Row {
    double f;
    JetParams p;
    JetResult r;
    double vjet, run_s, err = NAN;
  };
  std::vector<Row> rows;
  Progress prog(ctx.log, "converge", static_cast<double>(f.size()),
                static_cast<std::int64_t>(f.size()));
  for (std::size_t k = 0; k < f.size(); ++k) {
    ScopedTimer tm(ctx.timers, "levels");
    Row row{f[k], base, {}, 0, 0};
    JetParams& p = row.p;
    p.surface_elements = std::max(4, static_cast<int>(std::lround(base.surface_elements * f[k])));
    p.points_per_radian = base.points_per_radian * f[k];
    p.h_min_over_R = base.h_min_over_R / f[k];
    p.wall_h_over_R = base.wall_h_over_R / f[k];
    p.wall_far_h_over_R = base.wall_far_h_over_R / f[k];
    p.cfl = base.cfl / f[k];
    p.max_markers = static_cast<int>(std::lround(base.max_markers * std::max(1.0, f[k])));
    p.max_steps = static_cast<long>(std::llround(base.max_steps * std::max(1.0, f[k])));
    const auto t0 = std::chrono::steady_clock::now();
    row.r = run_jet(p);
    row.run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.vjet = row.r.t_end_s > 0 ? row.r.L_jet_m / row.r.t_end_s / p.U0_m_per_s : NAN;
    ctx.log.info("level f = " + format_number(f[k], 6) +
                 ": V_jet/U0 = " + format_number(row.vjet, 6) + " (" + row.r.stop_reason + ", " +
                 std::to_string(row.r.steps) + " steps, " + format_number(row.run_s, 6) + " s)");
    rows.push_back(std::move(row));
    prog.update(static_cast<std::int64_t>(k + 1), static_cast<double>(k + 1));
  }
  prog.finish(static_cast<std::int64_t>(f.size()), static_cast<double>(f.size()));
  const Row& ref = rows.back();
  if (!ref.r.reached)
    throw RunRefused("focusjet converge: the finest level stopped before the measurement time (" +
                     ref.r.stop_reason + "); no reference V_jet");
  for (std::size_t k = 0; k + 1 < rows.size(); ++k)
    if (rows[k].r.reached) rows[k].err = std::abs(rows[k].vjet - ref.vjet) / std::abs(ref.vjet);
  // observed order from the two coarsest errors that exist: e ~ f^-q
  double order = NAN;
  for (std::size_t k = 0; k + 2 < rows.size(); ++k)
    if (std::isfinite(rows[k].err) && std::isfinite(rows[k + 1].err) && rows[k + 1].err > 0) {
      order = std::log(rows[k].err / rows[k + 1].err) / std::log(rows[k + 1].f / rows[k].f);
      break;
    }
  std::ostringstream csv, tab;
  csv << "factor,surface_elements,cfl,min_spacing_over_R,markers_final,steps,reached,"
         "vjet_over_U0,err_vjet_rel,run_s\n";
  tab << "factor  elements  cfl       h_min/R   markers  steps   V_jet/U0      |dV|/V     run "
         "[s]\n";
  for (const auto& r : rows) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "%.6g,%d,%.6g,%.6g,%zu,%ld,%d,%.12g,%.6e,%.6e\n", r.f,
                  r.p.surface_elements, r.p.cfl, r.p.h_min_over_R, r.r.markers_final, r.r.steps,
                  r.r.reached ? 1 : 0, r.vjet, r.err, r.run_s);
    csv << buf;
    std::snprintf(buf, sizeof buf,
                  "%-6.3g  %-8d  %-8.4g  %-8.4g  %-7zu  %-6ld  %-12.8f  %-9.3e  %.2f\n", r.f,
                  r.p.surface_elements, r.p.cfl, r.p.h_min_over_R, r.r.markers_final, r.r.steps,
                  r.vjet, r.err, r.run_s);
    tab << buf;
  }
  ctx.log.info("V_jet/U0 under combined refinement (errors against the finest level, factor " +
               format_number(ref.f, 6) + "; observed order " + format_number(order, 6) + "):\n" +
               tab.str());
  atomic_write(ctx.path("converge.csv"), csv.str());
  ctx.summary.set("converge_table", "converge.csv");
  ctx.summary.set("reference_vjet_over_U0", ref.vjet);
  if (std::isfinite(order)) ctx.summary.set("order_vjet", order);
  if (rows.size() >= 2 && std::isfinite(rows[rows.size() - 2].err))
    ctx.summary.set("error_vjet_second_finest", rows[rows.size() - 2].err);
}

}  // namespace

void register_module(Registry& r) {
  Schema& s = r.schema();
  s.real("jet.measurement_time_s", 10e-3, Range::positive(),
         "dt of the paper's Eq. 2: V_jet = L_jet / dt [s] (paper: 10 ms)");
  s.string("jet.meniscus", "spherical_cap", {"spherical_cap", "flat", "young_laplace"},
           "meniscus at impact: spherical_cap of the contact angle (zero effective gravity in "
           "free fall), flat, or young_laplace under jet.meniscus_gravity_m_per_s2");
  s.real("jet.meniscus_gravity_m_per_s2", 9.81, Range::nonnegative(),
         "effective gravity of the young_laplace meniscus [m/s^2] (9.81 = static 1 g shape)");
  s.string("jet.gravity_after_stop", "floor", {"floor", "free_flight"},
           "gravity in the tube frame after the stop: floor (tube rests, g acts) or free_flight "
           "(tube rebounds ballistically, zero effective gravity)");
  s.boolean(
      "jet.viscous_normal_stress", false,
      "the viscous normal stress 2 mu du_n/dn of the irrotational flow in the dynamic "
      "boundary condition (viscous potential flow; liquid.kinematic_viscosity_m2_per_s): "
      "damps capillary waves at nu k^2; lowers the impulsive V_jet/U0 at H = 30 mm by 1.45 %, "
      "converged, docs/jet.md)");
  s.string("jet.contact_line", "free_slip", {"pinned", "free_slip", "cox_voinov"},
           "contact line: pinned, free_slip (moves with the liquid along the wall, free angle), "
           "or cox_voinov (advances at the Cox-Voinov speed of its angle with "
           "liquid.kinematic_viscosity_m2_per_s and jet.slip_length_m; the receding liquid "
           "carries it down as free_slip, leaving the wetting film; docs/jet.md)");
  s.real("jet.slip_length_m", 1e-9, Range::positive(),
         "microscopic (slip) length lambda of the Cox-Voinov contact line, "
         "theta^3 - theta_e^3 = 9 Ca ln(L/lambda) [m] (molecular scale, de Gennes 1985)");
  s.string("jet.marker_motion", "normal", {"normal", "lagrangian"},
           "surface markers move with the normal fluid velocity (ALE, default) or the full "
           "fluid velocity (Lagrangian); both use D phi/Dt along the marker path");
  s.string("jet.bottom", "image", {"image", "discretised"},
           "no-flux bottom by the mirror-image Green's function, or discretised (check)");
  s.integer("jet.surface_elements", 40, Range::closed(8, 2000),
            "initial boundary elements on the meniscus (sets the largest spacing ~1.5 R/n)");
  s.real("jet.points_per_radian", 6.0, Range::closed(1.0, 100.0),
         "redistribution: marker spacing <= 1/(this * |curvature|) [-]");
  s.real("jet.min_spacing_over_R", 0.01, Range::open(0.0, 1.0), "smallest marker spacing / R [-]");
  s.real("jet.wall_spacing_over_R", 0.15, Range::left_open(0.0, 1.0),
         "largest wall element / R [-]");
  s.real("jet.wall_far_spacing_over_R", 1.0, Range::closed(0.0, 5.0),
         "largest wall element / R deeper than jet.wall_far_depth_over_R below the contact line, "
         "reached by 15 % growth per node (the free-surface disturbance has decayed there; "
         "<= jet.wall_spacing_over_R: one cap everywhere) [-]");
  s.real("jet.wall_far_depth_over_R", 2.0, Range::positive(),
         "depth below the contact line / R from which wall elements may grow to "
         "jet.wall_far_spacing_over_R [-]");
  s.real("jet.cfl", 0.25, Range::left_open(0.0, 2.0), "dt <= cfl * h_min / |u|_max [-]");
  s.string("jet.contact_line_velocity", "corner_estimate",
           {"corner_estimate", "wall_tangential", "wall_side"},
           "fluid velocity at the contact-line marker: the one-sided corner estimate (default), "
           "its wall-tangential part only (u_r = 0, the wall is impermeable), or wall_side (u_r "
           "= 0 and u_z from the solved wall potential along the wall below the line; "
           "docs/cavitation.md)");
  s.real("jet.wall_film_cutoff_over_R", 0.0, Range::closed(0.0, 0.2),
         "experimental (0 = off): the wetting film next to the wall thinner than this / R is "
         "taken as stuck to the wall (viscous: thinner than sqrt(nu t)) and cut off; the contact "
         "line moves to the film's foot [-]");
  s.real("jet.capillary_factor", 0.5, Range::left_open(0.0, 5.0),
         "dt <= factor * sqrt(rho h_min^3 / (pi sigma)) (capillary-wave limit) [-]");
  s.real("jet.pinch_over_R", 0.01, Range::open(0.0, 1.0),
         "jet neck radius / R at which the run stops with stop_reason pinch_off [-]");
  s.integer("jet.max_markers", 1500, Range::closed(10, 100000),
            "largest number of surface markers before stopping (lost_mesh_quality)");
  s.integer("jet.max_steps", 200000, Range::closed(1, 100000000), "time-step limit");
  s.real("jet.output_interval_s", 0.5e-3, Range::nonnegative(),
         "interval of interface frames in interface.h5/.xdmf [s] (0 = none)");
  s.string("jet.bottom_forcing", "impulse", {"impulse", "impact", "cavitation"},
           "bottom forcing: impulse (instantaneous stop, phi = -U0 z at t = 0+), impact (the "
           "tube deceleration a(t) of impact.model over its duration, rigid column) or cavitation "
           "(a(t) plus the bottom cavity/cloud volume history of the 1-D column as a piston)");
  s.real("jet.forcing_steps_per_impact", 40.0, Range::closed(4.0, 1e6),
         "time steps per impact duration while the forcing acts [-]");
  s.real("jet.piston_max_dt_s", 5e-6, Range::positive(),
         "largest time step while the cavity piston of bottom_forcing = cavitation acts [s]");
  s.boolean("jet.compare_with_impulse", true,
            "with a non-impulsive forcing, also run the impulsive stop and write "
            "vjet_over_U0_incompressible");
  s.integer("jet.velocity_grid_r_cells", 12, Range::closed(0, 200),
            "interior velocity grad(phi) on a regular (r, z) grid of this many cells across R "
            "(square cells), in interface.h5 /velocity_grid_<frame> and velocity_grid.xdmf "
            "(0 = none)");
  s.reals("jet.converge_factors", std::vector<double>{0.5, 1.0, 2.0}, Range::closed(0.1, 16), 0,
          "focusjet converge: resolution factors f (elements and points per radian x f; "
          "spacings and CFL / f); errors against the largest [-]");
  s.string("jet.velocity_grid_frames", "initial", {"initial", "all"},
           "velocity grid at t = 0+ only (initial) or at every interface frame (all)");

  Runner run_kind;
  run_kind.kind = "liquid.jet";
  run_kind.doc =
      "focused jet after the stop: free-surface potential flow (axisymmetric BEM), V_jet (Eq. 2)";
  run_kind.validate = [](const Case& c) {
    const Scene sc = scene_from(c);
    liquid::cavitation::validate_bubble_keys(c);
    if (c.str("jet.contact_line") == "cox_voinov") {
      if (!(c.real("liquid.kinematic_viscosity_m2_per_s") > 0))
        throw c.error("liquid.kinematic_viscosity_m2_per_s",
                      "jet.contact_line = \"cox_voinov\" needs a viscous liquid; allowed > 0");
      const double h_min = c.real("jet.min_spacing_over_R") * sc.tube_radius_m();
      if (!(c.real("jet.slip_length_m") < 0.05 * h_min))
        throw c.error("jet.slip_length_m",
                      "the Cox-Voinov slip length must be far below the smallest marker "
                      "spacing (jet.min_spacing_over_R R = " +
                          format_number(h_min, 6) + " m); allowed < " +
                          format_number(0.05 * h_min, 6) + " m");
    }
    if (c.str("jet.meniscus") == "young_laplace" && !(c.real("liquid.surface_tension_N_per_m") > 0))
      throw c.error("jet.meniscus", "young_laplace needs liquid.surface_tension_N_per_m > 0");
    const double theta = c.real("liquid.contact_angle_deg") * std::numbers::pi / 180;
    const double depth = c.str("jet.meniscus") == "spherical_cap" && theta < std::numbers::pi / 2
                             ? sc.tube_radius_m() / std::cos(theta) * (1 - std::sin(theta))
                             : 0.0;
    if (depth >= sc.fill_height_m)
      throw c.error("scene.fill_height_m", "the meniscus (depth " + format_number(depth, 6) +
                                               " m) reaches the tube bottom; allowed "
                                               "L_G > meniscus depth");
  };
  run_kind.physics = [](const Case& c) {
    std::vector<PhysicsItem> v;
    const std::string forcing = c.str("jet.bottom_forcing");
    v.push_back({"pressure impulse at the stop (incompressible, instantaneous)",
                 forcing == "impulse", "phi = -U0 z on the surface at t = 0+ in the tube frame"});
    v.push_back({"the tube's deceleration over the impact (" + c.str("impact.model") + ")",
                 forcing != "impulse", "jet.bottom_forcing = impact or cavitation"});
    v.push_back({"free-surface potential flow (BEM, Lagrangian markers, RK4)", true, ""});
    v.push_back({"surface tension", c.real("liquid.surface_tension_N_per_m") > 0, ""});
    v.push_back({"gravity after the stop", c.str("jet.gravity_after_stop") == "floor",
                 "tube frame at rest on the floor"});
    v.push_back({"viscous normal stress at the free surface (viscous potential flow)",
                 c.boolean("jet.viscous_normal_stress"),
                 "no vorticity: wall boundary layer and viscous jet deceleration left out"});
    v.push_back({"contact-line " + c.str("jet.contact_line"), true,
                 "marker velocity " + c.str("jet.contact_line_velocity")});
    if (forcing == "cavitation") {
      v.push_back(liquid::cavitation::cavitation_physics(c).front());
      v.push_back({"compressibility / cavitation below the jet", true,
                   "the 1-D column's compressible history and bottom cavity (liquid.cavitation) "
                   "as a piston; the free-surface flow incompressible"});
    } else {
      liquid::cavitation::append_incompressible_check(c, v);
    }
    return v;
  };
  run_kind.run = [](RunContext& ctx) {
    try {
      run(ctx);
    } catch (const RunIncomplete&) {
      liquid::cavitation::write_check(ctx);  // an early stop keeps the whole summary
      throw;
    }
    liquid::cavitation::write_check(ctx);
  };
  run_kind.converge = converge_jet;
  run_kind.cost = [](const Case& c) {
    RunCost cost;  // one run over the paper's 10 ms = 1; a cavitating run carries its twin
    const bool twin =
        c.str("jet.bottom_forcing") != "impulse" && c.boolean("jet.compare_with_impulse");
    cost.liquid_runs = c.real("jet.measurement_time_s") / kPaperWindow_s * (twin ? 2.0 : 1.0);
    return cost;
  };
  r.add(std::move(run_kind));
}

}  // namespace fj::liquid::jet
