// focusjet granular/protocol: observables of the impact-induced granular jet (pure functions on
// particle arrays, no engine dependency), after Kobayashi, Pradipto & Tagawa, "Granular focused
// jet" (Figs. 4-8 and Eq. 2).
//
//  * Jet tip (robust): grains whose centre lies within `axis_radius_m` of the tube axis form the
//    axial column; sorted by height and walked upward from the lowest, the column is cut at the
//    first vertical gap larger than `max_gap_m` (grains above it are isolated ejecta, ignored);
//    the tip is the mean centre height of the `top_count` highest grains of the connected column,
//    and its velocity the mean v_z of the same grains. This is the protocol's one tip (V_jet, the
//    matched window, the tip history). Not the highest axial grain: the experiment images the front
//    of a dense jet hundreds of grains across, not one grain; a single grain's height jumps when
//    another overtakes it and runs ahead of the column once the jet thins (its V_jet then
//    depends on the window: 0.824 against 0.734 U0 for the column on the same grains over 3 ms,
//    docs/granular_jet.md "One tip estimator"); and the maximum picks up detached ejecta.
//  * V_jet (the paper's Eq. 2): V_jet = [z_tip(t0 + dt) - z_tip(t0)] / dt, the tip displacement
//    relative to the tube over the window dt after impact (t0 = 0 the impact). In the tube frame
//    the trajectory is already relative to the tube; the speed in the pre-impact frame (the frame
//    falling with the tube and the grains before the stop) is V_jet + U0.
//  * Plane-averaged force |F|(z, t): mean contact-force magnitude of the grains whose centres lie
//    in each horizontal slab (Fig. 7). Impulse I(z) (Fig. 8): the integral of the slab's force
//    excess over its static value across the passage of the front, [t_a(z), t_a(z) + tau] from
//    the slab's own arrival time t_a(z) (see docs/granular_jet.md, "Impulse"); the older
//    definition integrates the force from the impact to the arrival at the meniscus. Trapezoid
//    rule on the sampled series (integrate_between, integrate_to).
//  * Surface profile: the cross-section is cut into square cells of side d (a grid offset by d/2
//    from the axis, cells whose centre lies within R_T - d/2); the surface height of a cell is the
//    highest grain top in it, and h(r) is the mean over the cells whose centre falls in each radial
//    bin of width d. Cells of equal area make the estimator's upward bias (the maximum of more
//    grains is higher) the same at every radius, so a flat rough surface gives a flat h(r); the
//    older "highest grain top per annulus" (surface_profile) takes the maximum over an area that
//    grows with r and makes a flat surface look concave (test Meniscus.FlatRoughSurface*).
//  * Jet width: the full width at half maximum of the rise v_z(r) (tube frame) across a slab 2 d
//    thick half-way between the crater's pole at the stop and the tip at the end of the window,
//    from ring means of width d (jet_width_half_max): the jet's width in grains, and 2 R_T when
//    the whole cross-section rises alike.
//  * Meniscus contact angle: a circle with its centre on the axis fitted (linear least squares,
//    r^2 + z^2 = 2 z_c z + c) to the surface profile h(r) (surface_profile_cells); the
//    angle between the wall and the surface measured through the grains is acos(R_T / R_s) for a
//    concave circle reaching the wall (R_s > R_T), 90 deg for a flat surface, 0 deg when the fitted
//    crater is narrower than the tube (its flank meets the wall vertically).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "granular/vec3.hpp"

namespace fj::granular::protocol {

struct TipParams {
  double axis_radius_m = 3 * 45e-6;  ///< column radius about the axis [m]
  double max_gap_m = 2 * 45e-6;      ///< vertical gap that detaches ejecta [m]
  int top_count = 5;                 ///< grains averaged at the top of the column [-]
};

struct TipResult {
  bool found = false;
  double z_m = 0;          ///< tip height (mean centre height of the top grains) [m]
  double vz_m_per_s = 0;   ///< mean v_z of the same top grains (when velocities are given) [m/s]
  std::size_t column = 0;  ///< grains in the connected axial column
  std::size_t ejecta = 0;  ///< axial grains above the first large gap (ignored)
};

/// The jet tip of grains at x (skipping lost[i] != 0; lost may be empty). Axis: x = y = 0.
/// With velocities v (same indexing), also the mean v_z of the grains that form the tip.
TipResult jet_tip(const std::vector<Vec3>& x, const std::vector<std::uint8_t>& lost,
                  const TipParams& prm, const std::vector<Vec3>* v = nullptr);

/// Linear interpolation of a sampled series y(t) (t increasing) at time tq; throws
/// std::out_of_range if tq is outside [t.front(), t.back()].
double interpolate(const std::vector<double>& t, const std::vector<double>& y, double tq);

/// V_jet of the paper's Eq. 2: [z(t0 + window) - z(t0)] / window [m/s]. Throws std::out_of_range
/// if the trajectory does not cover [t0, t0 + window].
double vjet_displacement(const std::vector<double>& t, const std::vector<double>& z, double t0_s,
                         double window_s);

/// Least-squares slope of z(t) over [t_a, t_b] [m/s] (NaN with fewer than two samples).
double slope_fit(const std::vector<double>& t, const std::vector<double>& z, double t_a,
                 double t_b);

/// Horizontal slabs [z_lo + k dz, z_lo + (k+1) dz), k < n.
struct Slabs {
  double z_lo_m = 0, dz_m = 1;
  int n = 1;
  double centre(int k) const { return z_lo_m + (k + 0.5) * dz_m; }
  int index(double z) const;  ///< -1 outside
};

/// Mean of value[i] over the grains whose z lies in each slab (0 for an empty slab); counts out.
std::vector<double> slab_mean(const std::vector<Vec3>& x, const std::vector<double>& value,
                              const std::vector<std::uint8_t>& lost, const Slabs& s,
                              std::vector<std::size_t>* counts = nullptr);

/// First time at which series[k] >= threshold (linear interpolation between samples), or NaN.
double first_crossing(const std::vector<double>& t, const std::vector<double>& series,
                      double threshold);

/// The stress front's arrival at each slab, bottom (slab 0) to top. rise[s][k] is slab s's force
/// at sample k minus its value at the stop, F_s(t_k) - F_s(t_0). The front reaches slab s when its
/// rise first exceeds `fraction` of the slab's own peak rise, searched from the front's arrival at
/// the slab below (causality: a fluctuation above a slab before the front has reached the slab
/// under it is not the front). NaN for a slab whose force never rose (peak <= 0) or whose lower
/// neighbour was never reached. A slab's own peak sets its threshold, so the criterion holds for
/// a front that weakens with height (loose, wide or tall beds), where a threshold taken from the
/// bottom slab's impact spike is never reached at the top.
std::vector<double> front_arrivals(const std::vector<double>& t,
                                   const std::vector<std::vector<double>>& rise, double fraction);

/// Trapezoid integral of y(t) from t.front() to t_end (interpolated at t_end) [y s].
double integrate_to(const std::vector<double>& t, const std::vector<double>& y, double t_end);

/// Trapezoid integral of y(t) over [t_a, t_b] (y interpolated at both ends) [y s]; NaN unless
/// t.front() <= t_a <= t_b <= t.back().
double integrate_between(const std::vector<double>& t, const std::vector<double>& y, double t_a,
                         double t_b);

/// Surface profile h(r): highest grain top (z + r_grain) per radial bin of width dr over
/// [0, r_max); bins without grains are skipped. Returns (r_centre, h) pairs.
std::vector<std::pair<double, double>> surface_profile(const std::vector<Vec3>& x,
                                                       const std::vector<double>& radius,
                                                       const std::vector<std::uint8_t>& lost,
                                                       double dr_m, double r_max_m);

/// The equal-area surface profile (see the header comment): cells of side cell_m, mean of the
/// cell maxima per radial bin of width cell_m over [0, r_max_m). Returns (r_centre, h) pairs;
/// `cell_heights` (optional) receives every cell's (r_cell, h_cell).
std::vector<std::pair<double, double>> surface_profile_cells(
    const std::vector<Vec3>& x, const std::vector<double>& radius,
    const std::vector<std::uint8_t>& lost, double cell_m, double r_max_m,
    std::vector<std::pair<double, double>>* cell_heights = nullptr);

/// Robust bed-top height: the median over the equal-area cells of the highest grain top [m].
double surface_height_median(const std::vector<Vec3>& x, const std::vector<double>& radius,
                             const std::vector<std::uint8_t>& lost, double cell_m, double r_max_m);

struct MeniscusFit {
  double contact_angle_deg = 90;  ///< see the header comment
  double sphere_radius_m = 0;     ///< fitted R_s (inf for a flat surface)
  double centre_z_m = 0;          ///< fitted z_c
  double axis_height_m = 0;       ///< surface height at the axis (lowest point of the profile fit)
  double wall_height_m = 0;       ///< surface height in the outermost bin
};
/// Fits the circle to a surface profile (needs >= 3 bins) for a tube of radius R_T.
MeniscusFit fit_meniscus(const std::vector<std::pair<double, double>>& profile,
                         double tube_radius_m);

/// Packing fraction of a bed of spheres in a cylinder of radius R_T about the z axis, counting
/// centres in the core r < R_T - wall_band and z in [z_a, z_b] (grain volume from each radius).
double packing_fraction_core(const std::vector<Vec3>& x, const std::vector<double>& radius,
                             double tube_radius_m, double wall_band_m, double z_a, double z_b);

/// The jet's width from the radial profile of its rise: the grains with centres in the
/// horizontal slab |z - z_m| <= d are binned in rings of width d about the axis, and the mean v_z
/// of each ring (tube frame) is taken at the ring's mid-radius; the half-width r_half is where
/// that profile first falls to half the axial ring's (linear interpolation between ring
/// mid-radii). full_width_m = 2 r_half; 2 R_T when the profile never falls to half inside the tube
/// (the whole cross-section rises alike: no focused jet); NaN when the axial ring is empty or not
/// rising.
struct JetWidth {
  double full_width_m = std::numeric_limits<double>::quiet_NaN();
  int slab_grains = 0;  ///< grains in the slab
};
JetWidth jet_width_half_max(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                            const std::vector<std::uint8_t>& lost, double z_m, double d_m,
                            double tube_radius_m);

/// One grain on the axial slice |y| < half_thickness: id, x, z, v_x, v_z (Fig. 5a).
struct SliceRow {
  std::uint64_t id;
  double x_m, z_m, vx_m_per_s, vz_m_per_s;
};
std::vector<SliceRow> velocity_slice(const std::vector<std::uint64_t>& id,
                                     const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                                     const std::vector<std::uint8_t>& lost,
                                     double half_thickness_m);

}  // namespace fj::granular::protocol
