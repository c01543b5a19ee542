// Unit tests of the jet observables on synthetic particle arrays (granular/protocol/observables).
#include "granular/protocol/observables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "granular/protocol/schedule_wall.hpp"

using namespace fj::granular;
using namespace fj::granular::protocol;

namespace {
constexpr double kD = 45e-6;
}

TEST(JetTip, ColumnCutAtGapIgnoresEjecta) {
  std::vector<Vec3> x;
  for (int k = 0; k < 20; ++k) x.push_back({0, 0, k * kD});  // column 0..19 d
  x.push_back({0.5 * kD, 0, 19.5 * kD});                     // still connected
  x.push_back({0, 0, 30 * kD});                              // ejecta (gap 10.5 d)
  x.push_back({10 * kD, 0, 40 * kD});                        // off axis: ignored
  TipParams p;
  p.axis_radius_m = 3 * kD;
  p.max_gap_m = 2 * kD;
  p.top_count = 2;
  const TipResult t = jet_tip(x, {}, p);
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.column, 21u);
  EXPECT_EQ(t.ejecta, 1u);
  EXPECT_NEAR(t.z_m, 0.5 * (19.5 + 19) * kD, 1e-15);
  // a lost grain is skipped: mark the top one lost
  std::vector<std::uint8_t> lost(x.size(), 0);
  lost[20] = 1;
  EXPECT_NEAR(jet_tip(x, lost, p).z_m, 0.5 * (19 + 18) * kD, 1e-15);
  // with velocities: the mean v_z of the same top grains (the tip's velocity)
  std::vector<Vec3> v(x.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {0, 0, 0.01 * static_cast<double>(i)};
  EXPECT_NEAR(jet_tip(x, {}, p, &v).vz_m_per_s, 0.5 * (0.20 + 0.19), 1e-15);
  EXPECT_NEAR(jet_tip(x, lost, p, &v).vz_m_per_s, 0.5 * (0.19 + 0.18), 1e-15);
  EXPECT_EQ(jet_tip(x, {}, p, &v).z_m, t.z_m);  // the height does not depend on them
}

TEST(Vjet, DisplacementOverWindowOfLinearMotion) {
  std::vector<double> t, z;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(k * 1e-5);
    z.push_back(1e-3 + 0.5 * t.back() - 20.0 * t.back() * t.back());  // decelerating
  }
  // exact for the quadratic: [z(w) - z(0)]/w = 0.5 - 20 w
  EXPECT_NEAR(vjet_displacement(t, z, 0, 5e-4), 0.5 - 20 * 5e-4, 1e-9);
  EXPECT_NEAR(vjet_displacement(t, z, 0, 1e-3), 0.5 - 20 * 1e-3, 1e-9);
  EXPECT_THROW(vjet_displacement(t, z, 0, 2e-3), std::out_of_range);
  // least squares slope over [a, b] of a quadratic = slope at the midpoint
  EXPECT_NEAR(slope_fit(t, z, 2e-4, 8e-4), 0.5 - 40 * 5e-4, 1e-9);
}

TEST(Slabs, MeanAndImpulse) {
  Slabs s{0, 2 * kD, 3};
  std::vector<Vec3> x = {{0, 0, 0.5 * kD}, {0, 0, 1.5 * kD}, {0, 0, 2.5 * kD}, {0, 0, 9 * kD}};
  std::vector<double> f = {1, 3, 5, 100};
  std::vector<std::size_t> cnt;
  const auto m = slab_mean(x, f, {}, s, &cnt);
  EXPECT_DOUBLE_EQ(m[0], 2);
  EXPECT_DOUBLE_EQ(m[1], 5);
  EXPECT_DOUBLE_EQ(m[2], 0);
  EXPECT_EQ(cnt[0], 2u);
  EXPECT_EQ(cnt[2], 0u);
  // impulse of a ramp y = t to t_end = 0.5 (interpolated inside a sample interval): 0.125
  std::vector<double> t = {0, 0.2, 0.4, 0.6, 0.8}, y = t;
  EXPECT_NEAR(integrate_to(t, y, 0.5), 0.125, 1e-14);
  EXPECT_NEAR(first_crossing(t, y, 0.3), 0.3, 1e-14);
  EXPECT_TRUE(std::isnan(first_crossing(t, y, 2.0)));
}

TEST(Observables, ImpulseOverTheFrontsPassage) {
  // y = t^2 sampled every 0.1: the trapezoid rule over [a, b] with interpolated ends is exact for
  // the piecewise-linear interpolant; for [0.15, 0.55] it is the integral of the interpolant:
  // 0.05 * (0.025 + 0.04) / 2 (0.15..0.2, y(0.15) interpolated = 0.025) + sum over 0.2..0.5 of
  // 0.1 * (y_k + y_k+1) / 2 + 0.05 * (0.25 + 0.305) / 2 (0.5..0.55, y(0.55) = 0.305)
  std::vector<double> t, y;
  for (int k = 0; k <= 10; ++k) {
    t.push_back(0.1 * k);
    y.push_back(0.01 * k * k);
  }
  const double expect = 0.05 * (0.025 + 0.04) / 2 + 0.1 * (0.04 + 0.09) / 2 +
                        0.1 * (0.09 + 0.16) / 2 + 0.1 * (0.16 + 0.25) / 2 +
                        0.05 * (0.25 + 0.305) / 2;
  EXPECT_NEAR(integrate_between(t, y, 0.15, 0.55), expect, 1e-14);
  // a window inside one sample interval (y(0.31) = 0.097, y(0.33) = 0.111), and one starting on
  // the first sample: the same as integrate_to
  EXPECT_NEAR(integrate_between(t, y, 0.31, 0.33), 0.02 * (0.097 + 0.111) / 2, 1e-14);
  EXPECT_NEAR(integrate_between(t, y, 0.0, 0.55), integrate_to(t, y, 0.55), 1e-14);
  // an empty window, and windows outside the series: 0 and NaN
  EXPECT_DOUBLE_EQ(integrate_between(t, y, 0.4, 0.4), 0.0);
  EXPECT_TRUE(std::isnan(integrate_between(t, y, 0.9, 1.1)));
  EXPECT_TRUE(std::isnan(integrate_between(t, y, -0.1, 0.5)));
  // a square pulse of height 2 moving past: the same impulse 2 * width in every window that holds
  // it, whatever its arrival
  std::vector<double> tp, yp;
  for (int k = 0; k <= 1000; ++k) tp.push_back(1e-7 * k);
  for (double arrival : {1e-5, 4e-5}) {
    yp.clear();
    for (double tk : tp) yp.push_back(tk >= arrival && tk < arrival + 5e-6 ? 2.0 : 0.0);
    EXPECT_NEAR(integrate_between(tp, yp, arrival, arrival + 2e-5), 2 * 5e-6, 2 * 1e-7);
  }
}

TEST(Meniscus, CircleFitGivesContactAngle) {
  const double RT = 450e-6;
  for (double theta_deg : {20.0, 30.0, 60.0}) {
    const double Rs = RT / std::cos(theta_deg * M_PI / 180);
    std::vector<std::pair<double, double>> prof;
    for (int b = 0; b < 10; ++b) {
      const double r = (b + 0.5) * RT / 10;
      prof.emplace_back(r, 2e-3 - std::sqrt(Rs * Rs - r * r));
    }
    const MeniscusFit f = fit_meniscus(prof, RT);
    EXPECT_NEAR(f.sphere_radius_m, Rs, 1e-9 * Rs);
    EXPECT_NEAR(f.contact_angle_deg, theta_deg, 1e-6);
  }
  std::vector<std::pair<double, double>> flat;
  for (int b = 0; b < 10; ++b) flat.emplace_back((b + 0.5) * RT / 10, 1e-3);
  EXPECT_DOUBLE_EQ(fit_meniscus(flat, RT).contact_angle_deg, 90);
}

namespace {
// A flat but rough surface at height H in a tube of radius R_T: a bulk below H - d and a top layer
// of grains at uniformly random xy (one per d^2) and z = H - d U(0, 1): statistically the same at
// every radius, so an unbiased profile estimator must give a flat h(r).
void rough_flat_bed(double RT, double H, unsigned seed, std::vector<Vec3>& x,
                    std::vector<double>& rad) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  x.clear();
  const double rin = RT - 0.5 * kD;
  const auto n_top = static_cast<int>(M_PI * rin * rin / (kD * kD));
  for (int layer = 0; layer < 3; ++layer)  // bulk: three lower layers, not touching the top
    for (int k = 0; k < n_top; ++k) {
      double px, py;
      do {
        px = rin * (2 * u(rng) - 1), py = rin * (2 * u(rng) - 1);
      } while (px * px + py * py > rin * rin);
      x.push_back({px, py, H - kD * (2.5 + layer)});
    }
  for (int k = 0; k < n_top; ++k) {
    double px, py;
    do {
      px = rin * (2 * u(rng) - 1), py = rin * (2 * u(rng) - 1);
    } while (px * px + py * py > rin * rin);
    x.push_back({px, py, H - 0.5 * kD - kD * u(rng)});
  }
  rad.assign(x.size(), 0.5 * kD);
}
}  // namespace

// A flat rough surface measured with the "highest grain top per annulus" estimator looks concave
// (52.7 deg on a 10 d tube): that estimator takes the maximum over an area growing with r, so the
// outer bins of a flat rough surface are higher by a fraction of d (E[max of n uniform] = 1 -
// 1/(n+1)) and the surface looks concave; the equal-area cells remove that bias. Measured over 40
// beds: the rise from the axis bin to the wall bin is ~0 (within the sampling error) for the cells,
// clearly positive for the annuli.
TEST(Meniscus, FlatRoughSurfaceIsFlatWithEqualAreaCells) {
  const double RT = 5 * kD, H = 1e-3;  // the 10 d tube of the small validation runs
  const int n = 40;
  double rise_cells = 0, rise_annuli = 0, rise_cells2 = 0;
  std::vector<std::pair<double, double>> mean_cells;
  for (int s = 0; s < n; ++s) {
    std::vector<Vec3> x;
    std::vector<double> rad;
    rough_flat_bed(RT, H, 100u + static_cast<unsigned>(s), x, rad);
    const auto pc = surface_profile_cells(x, rad, {}, kD, RT);
    const auto pa = surface_profile(x, rad, {}, kD, RT);
    const double rc = pc.back().second - pc.front().second;
    rise_cells += rc / n;
    rise_cells2 += rc * rc / n;
    rise_annuli += (pa.back().second - pa.front().second) / n;
    if (mean_cells.empty()) mean_cells.assign(pc.size(), {0, 0});
    ASSERT_EQ(mean_cells.size(), pc.size());
    for (std::size_t b = 0; b < pc.size(); ++b) {
      mean_cells[b].first = pc[b].first;
      mean_cells[b].second += pc[b].second / n;
    }
    // the median cell height is the top layer's upper part: within [H - d, H]
    const double hm = surface_height_median(x, rad, {}, kD, RT);
    EXPECT_GT(hm, H - kD);
    EXPECT_LE(hm, H);
  }
  const double sd = std::sqrt((rise_cells2 - rise_cells * rise_cells) * n / (n - 1));
  const double sem = sd / std::sqrt(static_cast<double>(n));  // standard error of the mean rise
  std::printf(
      "flat rough surface, 10 d tube: rise axis->wall %.3f d (cells, +-%.3f) %.3f d (annuli)\n",
      rise_cells / kD, sem / kD, rise_annuli / kD);
  EXPECT_LT(std::abs(rise_cells), 3 * sem + 0.02 * kD);  // flat within the sampling error
  EXPECT_GT(rise_annuli, 0.2 * kD);                      // the old estimator's bias
  EXPECT_GT(fit_meniscus(mean_cells, RT).contact_angle_deg, 75.0);
}

TEST(Packing, CoreFractionOfASimpleCubicLattice) {
  // simple cubic lattice of spacing d in a big cylinder: phi = pi/6
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int i = -30; i <= 30; ++i)
    for (int j = -30; j <= 30; ++j)
      for (int k = 0; k < 40; ++k) {
        x.push_back({i * kD, j * kD, (k + 0.5) * kD});
        r.push_back(0.5 * kD);
      }
  const double phi = packing_fraction_core(x, r, 30 * kD, 2 * kD, 10 * kD, 30 * kD);
  EXPECT_NEAR(phi, M_PI / 6, 0.02);  // lattice-disk counting error ~ perimeter / area
}

TEST(Slice, OneGrainThick) {
  std::vector<std::uint64_t> id = {3, 1, 2};
  std::vector<Vec3> x = {{0, 0.1 * kD, 0}, {0, 0.6 * kD, 0}, {1e-4, -0.2 * kD, 1e-4}};
  std::vector<Vec3> v = {{1, 2, 3}, {0, 0, 0}, {4, 5, 6}};
  const auto s = velocity_slice(id, x, v, {}, 0.5 * kD);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].id, 2u);
  EXPECT_DOUBLE_EQ(s[0].vz_m_per_s, 6);
  EXPECT_EQ(s[1].id, 3u);
}

TEST(ScheduledWall, PiecewiseMotionAndCap) {
  auto sched = std::make_shared<MotionSchedule>();
  sched->set(0, {0, 0, 1e-3}, {0, 0, -0.1}, true);
  sched->change(1e-3, {}, true);
  EXPECT_NEAR(sched->offset(5e-4).z, 1e-3 - 5e-5, 1e-18);
  EXPECT_NEAR(sched->offset(2e-3).z, 1e-3 - 1e-4, 1e-18);
  ScheduledWall w(std::make_unique<HemisphereCap>(Vec3{}, 400e-6), sched);
  w.set_time(2e-3);  // cap centre at z = 0.9 mm
  std::vector<WallHit> hits;
  // a grain under the pole, touching with overlap 1 um
  w.contacts({0, 0, 0.9e-3 - 400e-6 - 22.5e-6 + 1e-6}, 22.5e-6, 0, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].overlap_m, 1e-6, 1e-15);
  EXPECT_NEAR(hits[0].normal.z, -1, 1e-12);
  sched->change(3e-3, {}, false);
  w.set_time(3e-3);
  hits.clear();
  w.contacts({0, 0, 0.9e-3 - 400e-6 - 22.5e-6 + 1e-6}, 22.5e-6, 0, hits);
  EXPECT_TRUE(hits.empty());
}

// The open-top tube: exactly the cylinder below its rim, only the rim edge above it (grains over
// the rim fly free), continuous across the rim; an infinite rim is the cylinder everywhere.
TEST(OpenTubeWall, CylinderBelowTheRimAndOnlyTheRimEdgeAboveIt) {
  const double R = 180e-6, r = 22.5e-6, rim = 250e-6;
  const OpenTubeWall tube(R, rim, 1);
  const CylinderWall cyl(Vec3{0, 0, 0}, Vec3{0, 0, 1}, R, Vec3{}, 1);
  auto hits_of = [&](const Wall& w, Vec3 c, double skin) {
    std::vector<WallHit> h;
    w.contacts(c, r, skin, h);
    return h;
  };
  // below the rim: bitwise the cylinder's hits
  for (const Vec3 c : {Vec3{R - 0.5 * r, 0, 100e-6}, Vec3{0.3 * R, -(R - 0.9 * r), rim},
                       Vec3{-(R - 0.2 * r) / std::sqrt(2.0), (R - 0.2 * r) / std::sqrt(2.0), 0}}) {
    const auto a = hits_of(tube, c, 0.1 * r), b = hits_of(cyl, c, 0.1 * r);
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(a[0].overlap_m, b[0].overlap_m);
    EXPECT_EQ(a[0].normal.x, b[0].normal.x);
    EXPECT_EQ(a[0].normal.y, b[0].normal.y);
    EXPECT_EQ(a[0].point_m.z, b[0].point_m.z);
    EXPECT_EQ(a[0].feature_id, b[0].feature_id);
  }
  // above the rim, against the wall's line: free (the cylinder would push it)
  const Vec3 high{R - 0.5 * r, 0, rim + 2 * r};
  EXPECT_TRUE(hits_of(tube, high, 0).empty());
  EXPECT_EQ(hits_of(cyl, high, 0).size(), 1u);
  // just above the rim: the rim edge, overlap r - distance to the rim circle
  const Vec3 edge{R - 0.3 * r, 0, rim + 0.4 * r};
  const auto h = hits_of(tube, edge, 0);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].feature_id, OpenTubeWall::kRimFeature);
  EXPECT_NEAR(h[0].overlap_m, r - 0.5 * r, 1e-15);
  EXPECT_NEAR(h[0].normal.x, -0.6, 1e-12);
  EXPECT_NEAR(h[0].normal.z, 0.8, 1e-12);
  EXPECT_NEAR(h[0].point_m.z, rim, 1e-18);
  // continuous across the rim
  const Vec3 below{R - 0.3 * r, 0, rim}, above{R - 0.3 * r, 0, rim + 1e-12};
  EXPECT_NEAR(hits_of(tube, below, 0)[0].overlap_m, hits_of(tube, above, 0)[0].overlap_m, 1e-11);
  // an infinite rim (the sleeve of a tall fill) is the cylinder at any height
  OpenTubeWall sleeve(R, std::numeric_limits<double>::infinity(), 1);
  EXPECT_EQ(hits_of(sleeve, high, 0).size(), 1u);
  sleeve.set_rim_height_m(rim);
  EXPECT_TRUE(hits_of(sleeve, high, 0).empty());
}

// The front's arrival at each slab relative to the slab's own peak, searched from the arrival at
// the slab below: a front that weakens 0.3x per slab is followed to the top (a threshold of 10 %
// of the bottom slab's peak loses it after two slabs), a bump above before the front has reached
// the slab below is not taken for it, and a slab whose force never rises breaks the chain.
TEST(Observables, FrontArrivalsFollowAWeakeningFrontSlabBySlab) {
  const double w = 0.4e-6, step = 1e-6, dt = 1e-8;
  const int nslab = 10, nfront = 8;  // slabs 8 and 9: never reached
  std::vector<double> t;
  for (int k = 0; k <= 1200; ++k) t.push_back(k * dt);
  std::vector<std::vector<double>> rise(nslab, std::vector<double>(t.size(), 0.0));
  for (int s = 0; s < nfront; ++s) {
    const double A = std::pow(0.3, s), ts = s * step;
    for (std::size_t k = 0; k < t.size(); ++k)
      rise[s][k] = A * std::max(0.0, 1 - std::abs(t[k] - ts - w) / w);
  }
  // a bump on slab 7 at 0.5 us (half its own peak), long before the front reaches slab 6
  for (std::size_t k = 0; k < t.size(); ++k)
    rise[7][k] += 0.5 * std::pow(0.3, 7) * std::max(0.0, 1 - std::abs(t[k] - 0.5e-6) / 0.1e-6);
  const auto ta = front_arrivals(t, rise, 0.1);
  ASSERT_EQ(ta.size(), static_cast<std::size_t>(nslab));
  for (int s = 0; s < nfront; ++s) EXPECT_NEAR(ta[s], s * step + 0.1 * w, 1e-3 * dt) << s;
  EXPECT_TRUE(std::isnan(ta[8]));
  EXPECT_TRUE(std::isnan(ta[9]));
  // the criterion relative to the bottom slab's peak loses the front after slab 1
  EXPECT_TRUE(std::isnan(first_crossing(t, rise[2], 0.1 * 1.0)));
  // a slab that never rises ends the chain: nothing above it arrives
  auto broken = rise;
  std::fill(broken[3].begin(), broken[3].end(), -1e-3);
  const auto tb = front_arrivals(t, broken, 0.1);
  EXPECT_NEAR(tb[2], 2 * step + 0.1 * w, 1e-3 * dt);
  for (int s = 3; s < nslab; ++s) EXPECT_TRUE(std::isnan(tb[s])) << s;
}

namespace {
/// Grains on a square grid of spacing d / 10 in the plane z = 0 inside radius R, rising at
/// v_z = exp(-r^2 / (2 sigma^2)): the jet width of that profile with rings of width d.
double gaussian_jet_width(double d, double sigma, double R) {
  std::vector<Vec3> x, v;
  const double h = d / 10;
  for (double gx = -R; gx <= R; gx += h)
    for (double gy = -R; gy <= R; gy += h) {
      const double r2 = gx * gx + gy * gy;
      if (r2 >= R * R) continue;
      x.push_back({gx, gy, 0});
      v.push_back({0, 0, std::exp(-r2 / (2 * sigma * sigma))});
    }
  return jet_width_half_max(x, v, {}, 0.0, d, R).full_width_m;
}
}  // namespace

// The jet width of a Gaussian rise converges to its FWHM, 2 sigma sqrt(2 ln 2), at second order
// in the ring width (the ring means against the profile at their mid-radii, and the linear
// interpolation between them); a uniform rise gives the tube's diameter, a bed at rest none.
TEST(JetWidth, GaussianRiseConvergesToItsFullWidthAtHalfMaximumAtSecondOrder) {
  const double sigma = 1e-3, R = 3e-3, exact = 2 * sigma * std::sqrt(2 * std::log(2.0));
  double err[3];
  const double d[3] = {0.4e-3, 0.2e-3, 0.1e-3};
  for (int k = 0; k < 3; ++k) {
    err[k] = std::abs(gaussian_jet_width(d[k], sigma, R) - exact);
    std::printf("ring width %.2g m: width error %.3g m (%.3g of the FWHM)\n", d[k], err[k],
                err[k] / exact);
  }
  EXPECT_GT(std::log2(err[0] / err[1]), 1.8);
  EXPECT_GT(std::log2(err[1] / err[2]), 1.8);
  EXPECT_LT(err[2] / exact, 5e-3);
  std::vector<Vec3> x = {{0, 0, 0}, {1.5e-3, 0, 0}, {0, 2.5e-3, 0}}, up(3, Vec3{0, 0, 1});
  EXPECT_EQ(jet_width_half_max(x, up, {}, 0.0, 1e-3, R).full_width_m, 2 * R);
  const std::vector<Vec3> rest(3, Vec3{});
  EXPECT_TRUE(std::isnan(jet_width_half_max(x, rest, {}, 0.0, 1e-3, R).full_width_m));
  // grains outside the slab |z - z_m| <= d do not count
  std::vector<Vec3> above = {{0, 0, 5e-3}};
  EXPECT_EQ(jet_width_half_max(above, up, {}, 0.0, 1e-3, R).slab_grains, 0);
}
