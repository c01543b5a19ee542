// focusjet granular/protocol: jet observables (see observables.hpp).
#include "granular/protocol/observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fj::granular::protocol {

namespace {
bool is_lost(const std::vector<std::uint8_t>& lost, std::size_t i) {
  return !lost.empty() && lost[i] != 0;
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPiObs = 3.14159265358979323846;
}  // namespace

TipResult jet_tip(const std::vector<Vec3>& x, const std::vector<std::uint8_t>& lost,
                  const TipParams& prm, const std::vector<Vec3>* v) {
  std::vector<std::pair<double, std::size_t>> z;  // (height, grain) of the axial grains
  const double r2 = prm.axis_radius_m * prm.axis_radius_m;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (is_lost(lost, i)) continue;
    if (x[i].x * x[i].x + x[i].y * x[i].y < r2) z.emplace_back(x[i].z, i);
  }
  TipResult res;
  if (z.empty()) return res;
  std::sort(z.begin(), z.end());
  std::size_t top = 0;  // last index of the connected column
  while (top + 1 < z.size() && z[top + 1].first - z[top].first <= prm.max_gap_m) ++top;
  res.found = true;
  res.column = top + 1;
  res.ejecta = z.size() - res.column;
  const std::size_t k =
      std::min<std::size_t>(res.column, static_cast<std::size_t>(std::max(1, prm.top_count)));
  double s = 0, sv = 0;
  for (std::size_t j = 0; j < k; ++j) {
    s += z[top - j].first;
    if (v) sv += (*v)[z[top - j].second].z;
  }
  res.z_m = s / static_cast<double>(k);
  res.vz_m_per_s = sv / static_cast<double>(k);
  return res;
}

double interpolate(const std::vector<double>& t, const std::vector<double>& y, double tq) {
  if (t.empty() || t.size() != y.size()) throw std::invalid_argument("interpolate: bad series");
  const double eps = 1e-9 * std::max(std::abs(t.back() - t.front()), 1e-300);
  if (tq < t.front() - eps || tq > t.back() + eps)
    throw std::out_of_range("time " + std::to_string(tq) + " s outside the sampled range [" +
                            std::to_string(t.front()) + ", " + std::to_string(t.back()) + "] s");
  if (tq <= t.front()) return y.front();
  if (tq >= t.back()) return y.back();
  const auto it = std::upper_bound(t.begin(), t.end(), tq);
  const std::size_t k = static_cast<std::size_t>(it - t.begin());
  const double a = (tq - t[k - 1]) / (t[k] - t[k - 1]);
  return y[k - 1] + a * (y[k] - y[k - 1]);
}

double vjet_displacement(const std::vector<double>& t, const std::vector<double>& z, double t0_s,
                         double window_s) {
  if (!(window_s > 0)) throw std::invalid_argument("vjet window must be > 0");
  return (interpolate(t, z, t0_s + window_s) - interpolate(t, z, t0_s)) / window_s;
}

double slope_fit(const std::vector<double>& t, const std::vector<double>& z, double t_a,
                 double t_b) {
  double n = 0, st = 0, sz = 0, stt = 0, stz = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t_a || t[k] > t_b) continue;
    n += 1;
    st += t[k];
    sz += z[k];
    stt += t[k] * t[k];
    stz += t[k] * z[k];
  }
  const double den = n * stt - st * st;
  if (n < 2 || !(den > 0)) return kNaN;
  return (n * stz - st * sz) / den;
}

int Slabs::index(double z) const {
  const double f = (z - z_lo_m) / dz_m;
  if (!(f >= 0) || f >= n) return -1;
  return static_cast<int>(f);
}

std::vector<double> slab_mean(const std::vector<Vec3>& x, const std::vector<double>& value,
                              const std::vector<std::uint8_t>& lost, const Slabs& s,
                              std::vector<std::size_t>* counts) {
  std::vector<double> sum(static_cast<std::size_t>(s.n), 0.0);
  std::vector<std::size_t> cnt(static_cast<std::size_t>(s.n), 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (is_lost(lost, i)) continue;
    const int k = s.index(x[i].z);
    if (k < 0) continue;
    sum[static_cast<std::size_t>(k)] += value[i];
    ++cnt[static_cast<std::size_t>(k)];
  }
  for (std::size_t k = 0; k < sum.size(); ++k)
    sum[k] = cnt[k] ? sum[k] / static_cast<double>(cnt[k]) : 0.0;
  if (counts) *counts = cnt;
  return sum;
}

double first_crossing(const std::vector<double>& t, const std::vector<double>& series,
                      double threshold) {
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (series[k] >= threshold) {
      if (k == 0) return t[0];
      const double a = (threshold - series[k - 1]) / (series[k] - series[k - 1]);
      return t[k - 1] + a * (t[k] - t[k - 1]);
    }
  }
  return kNaN;
}

std::vector<double> front_arrivals(const std::vector<double>& t,
                                   const std::vector<std::vector<double>>& rise, double fraction) {
  std::vector<double> ta(rise.size(), kNaN);
  double from = t.empty() ? kNaN : t.front();
  for (std::size_t s = 0; s < rise.size(); ++s) {
    const std::vector<double>& y = rise[s];
    if (!std::isfinite(from) || y.size() != t.size()) break;
    double peak = 0;
    for (double v : y) peak = std::max(peak, v);
    if (!(peak > 0)) break;
    const double thr = fraction * peak;
    std::size_t k = 0;
    while (k < t.size() && t[k] < from) ++k;
    for (; k < t.size(); ++k)
      if (y[k] >= thr) break;
    if (k == t.size()) break;
    // interpolated between the samples around the crossing, not before `from`
    double a = t[k];
    if (k > 0 && y[k - 1] < thr) {
      a = t[k - 1] + (thr - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]);
      a = std::max(a, from);
    }
    ta[s] = a;
    from = a;
  }
  return ta;
}

double integrate_to(const std::vector<double>& t, const std::vector<double>& y, double t_end) {
  double s = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k - 1] >= t_end) break;
    if (t[k] <= t_end) {
      s += 0.5 * (y[k] + y[k - 1]) * (t[k] - t[k - 1]);
    } else {
      const double ye = interpolate(t, y, t_end);
      s += 0.5 * (ye + y[k - 1]) * (t_end - t[k - 1]);
      break;
    }
  }
  return s;
}

double integrate_between(const std::vector<double>& t, const std::vector<double>& y, double t_a,
                         double t_b) {
  if (t.size() < 2 || !(t.front() <= t_a && t_a <= t_b && t_b <= t.back())) return kNaN;
  double s = 0, tp = t_a, yp = interpolate(t, y, t_a);
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] <= t_a) continue;
    if (t[k] >= t_b) break;
    s += 0.5 * (y[k] + yp) * (t[k] - tp);
    tp = t[k];
    yp = y[k];
  }
  return s + 0.5 * (interpolate(t, y, t_b) + yp) * (t_b - tp);
}

std::vector<std::pair<double, double>> surface_profile(const std::vector<Vec3>& x,
                                                       const std::vector<double>& radius,
                                                       const std::vector<std::uint8_t>& lost,
                                                       double dr_m, double r_max_m) {
  const int nb = std::max(1, static_cast<int>(std::ceil(r_max_m / dr_m)));
  std::vector<double> h(static_cast<std::size_t>(nb), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (is_lost(lost, i)) continue;
    const double r = std::hypot(x[i].x, x[i].y);
    const int b = static_cast<int>(r / dr_m);
    if (b < 0 || b >= nb) continue;
    h[static_cast<std::size_t>(b)] = std::max(h[static_cast<std::size_t>(b)], x[i].z + radius[i]);
  }
  std::vector<std::pair<double, double>> out;
  for (int b = 0; b < nb; ++b)
    if (std::isfinite(h[static_cast<std::size_t>(b)]))
      out.emplace_back((b + 0.5) * dr_m, h[static_cast<std::size_t>(b)]);
  return out;
}

std::vector<std::pair<double, double>> surface_profile_cells(
    const std::vector<Vec3>& x, const std::vector<double>& radius,
    const std::vector<std::uint8_t>& lost, double cell_m, double r_max_m,
    std::vector<std::pair<double, double>>* cell_heights) {
  // cells [i d, (i+1) d) x [j d, (j+1) d), i, j in [-n, n): the grid is offset by d/2 from the
  // axis, so four cells share the axis bin
  const int n = std::max(1, static_cast<int>(std::ceil(r_max_m / cell_m)));
  const auto side = static_cast<std::size_t>(2 * n);
  std::vector<double> h(side * side, -std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (is_lost(lost, k)) continue;
    const int i = static_cast<int>(std::floor(x[k].x / cell_m)) + n;
    const int j = static_cast<int>(std::floor(x[k].y / cell_m)) + n;
    if (i < 0 || j < 0 || i >= 2 * n || j >= 2 * n) continue;
    double& c = h[static_cast<std::size_t>(i) * side + static_cast<std::size_t>(j)];
    c = std::max(c, x[k].z + radius[k]);
  }
  const int nb = n;
  std::vector<double> sum(static_cast<std::size_t>(nb), 0.0);
  std::vector<int> cnt(static_cast<std::size_t>(nb), 0);
  if (cell_heights) cell_heights->clear();
  for (int i = 0; i < 2 * n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double v = h[static_cast<std::size_t>(i) * side + static_cast<std::size_t>(j)];
      if (!std::isfinite(v)) continue;
      const double rc = std::hypot((i - n + 0.5) * cell_m, (j - n + 0.5) * cell_m);
      if (rc > r_max_m - 0.5 * cell_m) continue;  // cells cut by the wall hold fewer grains
      const int b = static_cast<int>(rc / cell_m);
      if (b >= nb) continue;
      sum[static_cast<std::size_t>(b)] += v;
      ++cnt[static_cast<std::size_t>(b)];
      if (cell_heights) cell_heights->emplace_back(rc, v);
    }
  std::vector<std::pair<double, double>> out;
  for (int b = 0; b < nb; ++b)
    if (cnt[static_cast<std::size_t>(b)] > 0)
      out.emplace_back((b + 0.5) * cell_m,
                       sum[static_cast<std::size_t>(b)] / cnt[static_cast<std::size_t>(b)]);
  return out;
}

double surface_height_median(const std::vector<Vec3>& x, const std::vector<double>& radius,
                             const std::vector<std::uint8_t>& lost, double cell_m, double r_max_m) {
  std::vector<std::pair<double, double>> cells;
  surface_profile_cells(x, radius, lost, cell_m, r_max_m, &cells);
  if (cells.empty()) return kNaN;
  std::vector<double> h;
  for (const auto& c : cells) h.push_back(c.second);
  const auto mid = h.begin() + static_cast<std::ptrdiff_t>(h.size() / 2);
  std::nth_element(h.begin(), mid, h.end());
  return *mid;
}

MeniscusFit fit_meniscus(const std::vector<std::pair<double, double>>& profile,
                         double tube_radius_m) {
  if (profile.size() < 3) throw std::invalid_argument("fit_meniscus: fewer than 3 profile bins");
  MeniscusFit f;
  f.axis_height_m = profile.front().second;
  f.wall_height_m = profile.back().second;
  // Circle: r^2 + z^2 = 2 zc z + c  (unknowns zc, c), linear least squares; shift z by the mean
  // height for conditioning.
  double zm = 0;
  for (const auto& [r, h] : profile) zm += h;
  zm /= static_cast<double>(profile.size());
  double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
  for (const auto& [r, h] : profile) {
    const double z = h - zm;
    const double rhs = r * r + z * z;
    s11 += 4 * z * z;
    s12 += 2 * z;
    s22 += 1;
    b1 += 2 * z * rhs;
    b2 += rhs;
  }
  const double det = s11 * s22 - s12 * s12;
  const double scale = tube_radius_m * tube_radius_m;
  if (!(std::abs(det) > 1e-12 * scale * static_cast<double>(profile.size() * profile.size()))) {
    f.sphere_radius_m = std::numeric_limits<double>::infinity();
    f.centre_z_m = std::numeric_limits<double>::infinity();
    f.contact_angle_deg = 90;
    return f;
  }
  const double zc = (b1 * s22 - b2 * s12) / det;
  const double c = (s11 * b2 - s12 * b1) / det;
  const double R2 = c + zc * zc;
  f.centre_z_m = zc + zm;
  f.sphere_radius_m = R2 > 0 ? std::sqrt(R2) : 0.0;
  // concave (centre above the surface) and wide: angle acos(R_T / R_s)
  if (zc <= 0 || f.sphere_radius_m > 1e3 * tube_radius_m) {
    f.contact_angle_deg = 90;  // flat or convex: the surface meets the wall horizontally
  } else if (f.sphere_radius_m <= tube_radius_m) {
    f.contact_angle_deg = 0;
  } else {
    f.contact_angle_deg = std::acos(tube_radius_m / f.sphere_radius_m) * 180.0 / kPiObs;
  }
  return f;
}

double packing_fraction_core(const std::vector<Vec3>& x, const std::vector<double>& radius,
                             double tube_radius_m, double wall_band_m, double z_a, double z_b) {
  const double rc = tube_radius_m - wall_band_m;
  if (!(rc > 0) || !(z_b > z_a)) return kNaN;
  double v = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i].z < z_a || x[i].z > z_b) continue;
    if (x[i].x * x[i].x + x[i].y * x[i].y >= rc * rc) continue;
    v += 4.0 / 3.0 * kPiObs * radius[i] * radius[i] * radius[i];
  }
  return v / (kPiObs * rc * rc * (z_b - z_a));
}

JetWidth jet_width_half_max(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                            const std::vector<std::uint8_t>& lost, double z_m, double d_m,
                            double tube_radius_m) {
  JetWidth w;
  const int rings = std::max(1, static_cast<int>(std::ceil(tube_radius_m / d_m)));
  std::vector<double> sum(static_cast<std::size_t>(rings), 0.0);
  std::vector<int> count(static_cast<std::size_t>(rings), 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (is_lost(lost, i) || std::abs(x[i].z - z_m) > d_m) continue;
    const int k = static_cast<int>(std::hypot(x[i].x, x[i].y) / d_m);
    if (k >= rings) continue;
    sum[static_cast<std::size_t>(k)] += v[i].z;
    ++count[static_cast<std::size_t>(k)];
    ++w.slab_grains;
  }
  if (count[0] == 0 || !(sum[0] > 0)) return w;
  const double half = 0.5 * sum[0] / count[0];
  double r_prev = 0.5 * d_m, v_prev = 2 * half;
  for (int k = 1; k < rings; ++k) {
    if (count[static_cast<std::size_t>(k)] == 0) continue;
    const double r_k = (k + 0.5) * d_m,
                 v_k = sum[static_cast<std::size_t>(k)] / count[static_cast<std::size_t>(k)];
    if (v_k <= half) {
      w.full_width_m = 2 * (r_prev + (v_prev - half) / (v_prev - v_k) * (r_k - r_prev));
      return w;
    }
    r_prev = r_k;
    v_prev = v_k;
  }
  w.full_width_m = 2 * tube_radius_m;
  return w;
}

std::vector<SliceRow> velocity_slice(const std::vector<std::uint64_t>& id,
                                     const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                                     const std::vector<std::uint8_t>& lost,
                                     double half_thickness_m) {
  std::vector<SliceRow> out;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (is_lost(lost, i) || std::abs(x[i].y) >= half_thickness_m) continue;
    out.push_back({id[i], x[i].x, x[i].z, v[i].x, v[i].z});
  }
  std::sort(out.begin(), out.end(),
            [](const SliceRow& a, const SliceRow& b) { return a.id < b.id; });
  return out;
}

}  // namespace fj::granular::protocol
