// focusjet bench/jet: a diagnostic driver of the jet solver (liquid/jet/jet.hpp), used to find
// why a run stops (e.g. the U0 = 3 m/s case of docs/jet.md). Paper tube and oil, case defaults;
// key=value arguments override: H_m, U0, L_m, n, cfl, hmin, ppr, wall, sigma, rho, theta_deg,
// t_end, g, lagrangian, limit, cl_ur0. Prints V_jet/U0, stop reason, steps and CPU time; writes the
// last good surface (r, z, phi, u_r, u_z, kappa) of the run to the file `out=` (default
// /tmp/jet_probe_last.csv) and the surfaces every `every=` steps of the last `keep=` steps.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <string>

#include "liquid/jet/jet.hpp"

using namespace fj::liquid::jet;

int main(int argc, char** argv) {
  JetParams p;
  p.surface_elements = 40;
  p.points_per_radian = 6;
  p.h_min_over_R = 0.01;
  p.wall_h_over_R = 0.15;
  p.U0_m_per_s = std::sqrt(2 * 9.81 * 30e-3);
  std::string out = "/tmp/jet_probe_last.csv";
  int keep = 1;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "argument '%s' is not key=value\n", s.c_str());
      return 2;
    }
    const std::string k = s.substr(0, eq), v = s.substr(eq + 1);
    const double x = std::atof(v.c_str());
    if (k == "H_m")
      p.U0_m_per_s = std::sqrt(2 * 9.81 * x);
    else if (k == "U0")
      p.U0_m_per_s = x;
    else if (k == "L_m")
      p.fill_height_m = x;
    else if (k == "n")
      p.surface_elements = static_cast<int>(x);
    else if (k == "cfl")
      p.cfl = x;
    else if (k == "hmin")
      p.h_min_over_R = x;
    else if (k == "ppr")
      p.points_per_radian = x;
    else if (k == "wall")
      p.wall_h_over_R = x;
    else if (k == "sigma")
      p.sigma_N_per_m = x;
    else if (k == "rho")
      p.rho_kg_per_m3 = x;
    else if (k == "theta_deg")
      p.theta_rad = x * 3.14159265358979323846 / 180;
    else if (k == "t_end")
      p.t_end_s = x;
    else if (k == "g")
      p.gravity_m_per_s2 = x;
    else if (k == "lagrangian")
      p.lagrangian = x != 0;
    else if (k == "limit")
      p.limit_corner_angle = x != 0;
    else if (k == "cl_ur0")
      p.wall_tangential_contact_line = x != 0;
    else if (k == "max_markers")
      p.max_markers = static_cast<int>(x);
    else if (k == "out")
      out = v;
    else if (k == "keep")
      keep = static_cast<int>(x);
    else {
      std::fprintf(stderr, "unknown key '%s'\n", k.c_str());
      return 2;
    }
  }
  struct Frame {
    double t;
    Curve c;
    std::vector<double> phi, ur, uz, kappa;
  };
  std::deque<Frame> last;
  const Snapshot snap = [&](double t, const Curve& c, const std::vector<double>& phi,
                            const std::vector<double>& ur, const std::vector<double>& uz,
                            const std::vector<double>& kappa) {
    last.push_back({t, c, phi, ur, uz, kappa});
    while (static_cast<int>(last.size()) > keep) last.pop_front();
  };
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const JetResult r = run_jet(p, 1e-300, snap);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf(
      "U0 = %.4f m/s L_G = %.4g m n = %d cfl = %.3g hmin/R = %.3g: V_jet/U0 = %.6f t_end = %.6g s "
      "steps = %ld markers = %zu tipmax/U0 = %.4f CL moves = %ld limited = %ld retries = %ld z_cl "
      "= %.5g m "
      "wall = %.2f s cpu = %.2f s\nstop: %s\n",
      p.U0_m_per_s, p.fill_height_m, p.surface_elements, p.cfl, p.h_min_over_R,
      r.t_end_s > 0 ? r.L_jet_m / r.t_end_s / p.U0_m_per_s : 0.0, r.t_end_s, r.steps,
      r.markers_final, r.tip_velocity_max_m_per_s / p.U0_m_per_s, r.contact_line_moves,
      r.contact_angle_limited, r.step_retries, r.z_cl_final_m, wall, cpu, r.stop_reason.c_str());
  std::ofstream os(out);
  os.precision(12);
  os << "frame,t_s,i,r_m,z_m,phi,ur,uz,kappa\n";
  int f = 0;
  for (const Frame& fr : last) {
    for (std::size_t i = 0; i < fr.c.size(); ++i)
      os << f << "," << fr.t << "," << i << "," << fr.c.r[i] << "," << fr.c.z[i] << "," << fr.phi[i]
         << "," << fr.ur[i] << "," << fr.uz[i] << "," << fr.kappa[i] << "\n";
    ++f;
  }
  return 0;
}
