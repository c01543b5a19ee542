// focusjet analysis: pressure impulse against coarse-grained DEM (see field_compare.hpp).
#include "analysis/field_compare.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/h5read.hpp"

namespace fj::analysis {

ImpulseField read_impulse_field(const std::filesystem::path& fields_h5) {
  ImpulseField f;
  const H5Array pts = h5_read(fields_h5, "/mesh/points");
  const H5Array du = h5_read(fields_h5, "/fields/velocity_jump_m_per_s");
  const H5Array tri = h5_read(fields_h5, "/mesh/triangles");
  const H5Array sr = h5_read(fields_h5, "/surface/r_m");
  const H5Array sz = h5_read(fields_h5, "/surface/z_m");
  if (pts.cols < 2 || du.rows != pts.rows || du.cols < 2 || tri.cols < 3 || sr.rows != sz.rows)
    throw std::runtime_error(fields_h5.string() + ": unexpected dataset shapes");
  f.U0_m_per_s = h5_attribute(fields_h5, "U0_m_per_s");
  for (std::size_t i = 0; i < pts.rows; ++i) {
    f.node_rz_m.push_back({pts.at(i, 0), pts.at(i, 1)});
    f.du_m_per_s.push_back({du.at(i, 0), du.at(i, 1)});
  }
  for (std::size_t t = 0; t < tri.rows; ++t) {
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) {
      c[a] = static_cast<std::int64_t>(tri.at(t, a));
      if (c[a] < 0 || c[a] >= static_cast<std::int64_t>(pts.rows))
        throw std::runtime_error(fields_h5.string() + ": /mesh/triangles: node index out of range");
    }
    f.corners.push_back(c);
  }
  f.surface_r_m = sr.data;
  f.surface_z_m = sz.data;
  return f;
}

std::vector<Grain> read_grain_snapshot(const std::filesystem::path& h5, double* time_s) {
  const H5Array x = h5_read(h5, "/position_m");
  const H5Array v = h5_read(h5, "/velocity_m_per_s");
  if (x.cols != 3 || v.cols != 3 || v.rows != x.rows)
    throw std::runtime_error(h5.string() + ": position_m / velocity_m_per_s must be N x 3");
  if (time_s) *time_s = h5_attribute(h5, "time_s");
  std::vector<Grain> g(x.rows);
  for (std::size_t i = 0; i < x.rows; ++i)
    g[i] = {x.at(i, 0), x.at(i, 1), x.at(i, 2), v.at(i, 0), v.at(i, 1), v.at(i, 2), 1.0};
  return g;
}

bool interpolate_impulse(const ImpulseField& f, double r, double z, std::array<double, 2>& du) {
  for (const auto& c : f.corners) {
    const auto& a = f.node_rz_m[c[0]];
    const auto& b = f.node_rz_m[c[1]];
    const auto& d = f.node_rz_m[c[2]];
    const double det = (b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]);
    if (det == 0) continue;
    const double l1 = ((r - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (z - a[1])) / det;
    const double l2 = ((b[0] - a[0]) * (z - a[1]) - (r - a[0]) * (b[1] - a[1])) / det;
    const double l0 = 1 - l1 - l2;
    const double eps = -1e-12;
    if (l0 < eps || l1 < eps || l2 < eps) continue;
    for (int k = 0; k < 2; ++k)
      du[k] = l0 * f.du_m_per_s[c[0]][k] + l1 * f.du_m_per_s[c[1]][k] + l2 * f.du_m_per_s[c[2]][k];
    return true;
  }
  return false;
}

namespace {
/// Free-surface height at radius r (piecewise linear through the surface nodes sorted by r).
double surface_height(const ImpulseField& f, double r) {
  std::vector<std::pair<double, double>> s;
  for (std::size_t i = 0; i < f.surface_r_m.size(); ++i)
    s.push_back({f.surface_r_m[i], f.surface_z_m[i]});
  std::sort(s.begin(), s.end());
  if (s.empty()) return 0;
  if (r <= s.front().first) return s.front().second;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (r <= s[i].first) {
      const double t = (r - s[i - 1].first) / std::max(1e-300, s[i].first - s[i - 1].first);
      return s[i - 1].second + t * (s[i].second - s[i - 1].second);
    }
  return s.back().second;
}
}  // namespace

FieldCompareResult compare_impulse_with_dem(const ImpulseField& liq,
                                            const std::vector<Grain>& grains,
                                            const FieldCompareParams& p) {
  if (!(p.liquid_radius_m > 0) || !(p.dem_radius_m > 0) || !(p.U0_m_per_s > 0) || p.n_r < 2 ||
      p.n_z < 2 || !(p.band_over_R > 0))
    throw std::invalid_argument("compare_impulse_with_dem: radii, U0, band and grid must be > 0");
  // Deepest point of the band: the apex depth plus the band.
  double zs_min = 1e300;
  for (double z : liq.surface_z_m) zs_min = std::min(zs_min, z);
  const double zeta_max = (p.liquid_fill_m - zs_min) / p.liquid_radius_m + p.band_over_R;
  FieldCompareResult res;
  std::vector<AxiPoint> pts;
  for (int j = 0; j < p.n_z; ++j)
    for (int i = 0; i < p.n_r; ++i) {
      FieldRow row{};
      row.xi = (i + 0.5) / p.n_r;
      row.zeta = (j + 0.5) / p.n_z * zeta_max;
      res.rows.push_back(row);
      pts.push_back({row.xi * p.dem_radius_m, p.dem_fill_m - row.zeta * p.dem_radius_m});
    }
  const auto cg = coarse_grain_axisymmetric(grains, pts, p.kernel_width_m);
  std::vector<std::array<double, 2>> a, b;
  std::vector<bool> mask;
  const double shift = p.grains_in_tube_frame ? p.U0_m_per_s : 0.0;
  for (std::size_t k = 0; k < res.rows.size(); ++k) {
    FieldRow& row = res.rows[k];
    const double r = row.xi * p.liquid_radius_m;
    const double z = p.liquid_fill_m - row.zeta * p.liquid_radius_m;
    std::array<double, 2> du{NAN, NAN};
    const bool inside = interpolate_impulse(liq, r, z, du);
    row.liq_r = du[0] / p.U0_m_per_s;
    row.liq_z = du[1] / p.U0_m_per_s;
    row.dem_r = cg[k].valid ? cg[k].v_r / p.U0_m_per_s : NAN;
    row.dem_z = cg[k].valid ? (cg[k].v_z + shift) / p.U0_m_per_s : NAN;
    const double depth = (surface_height(liq, r) - z) / p.liquid_radius_m;
    row.in_band = inside && cg[k].valid && depth >= 0 && depth <= p.band_over_R;
    a.push_back({row.dem_r, row.dem_z});
    b.push_back({row.liq_r, row.liq_z});
    mask.push_back(row.in_band);
  }
  res.cmp = compare_fields(a, b, mask);
  return res;
}

}  // namespace fj::analysis
