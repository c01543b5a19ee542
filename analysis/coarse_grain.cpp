// focusjet analysis: coarse-graining and field comparison (see coarse_grain.hpp).
#include "analysis/coarse_grain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

namespace fj::analysis {

std::vector<AxiVelocity> coarse_grain_axisymmetric(const std::vector<Grain>& grains,
                                                   const std::vector<AxiPoint>& points, double w_m,
                                                   double min_weight_fraction) {
  if (!(w_m > 0)) throw std::invalid_argument("coarse_grain_axisymmetric: width must be > 0");
  std::vector<AxiVelocity> out(points.size());
  if (grains.empty()) return out;
  const double cut = 3 * w_m, cut2 = cut * cut;
  // Fold into the (r, z) half-plane and bin into cells of size `cut`.
  struct Folded {
    double r, z, vr, vt, vz, m;
  };
  std::vector<Folded> f(grains.size());
  double m_sum = 0;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const Grain& g = grains[i];
    const double r = std::hypot(g.x_m, g.y_m);
    double c = 1, s = 0;
    if (r > 0) {
      c = g.x_m / r;
      s = g.y_m / r;
    }
    f[i] = {r, g.z_m, c * g.vx + s * g.vy, -s * g.vx + c * g.vy, g.vz, g.mass_kg};
    m_sum += g.mass_kg;
  }
  const double m_mean = m_sum / static_cast<double>(grains.size());
  auto cell = [&](double r, double z) {
    return (static_cast<long long>(std::floor(r / cut)) << 32) ^
           static_cast<long long>(std::floor(z / cut) + (1LL << 30));
  };
  std::unordered_map<long long, std::vector<std::size_t>> bins;
  for (std::size_t i = 0; i < f.size(); ++i) bins[cell(f[i].r, f[i].z)].push_back(i);
  // Folded weights are a 2-D Gaussian in (r, z); dividing by the ring length 2 pi r (floored at
  // w near the axis) gives an approximate 3-D number density for the validity mask.
  const double norm2d = 1.0 / (2 * std::numbers::pi * w_m * w_m);
  for (std::size_t j = 0; j < points.size(); ++j) {
    const double pr = points[j].r_m, pz = points[j].z_m;
    double wsum = 0, pr_sum = 0, pz_sum = 0;
    const long long cr = static_cast<long long>(std::floor(pr / cut));
    const long long cz = static_cast<long long>(std::floor(pz / cut));
    for (long long a = cr - 1; a <= cr + 1; ++a)
      for (long long b = cz - 1; b <= cz + 1; ++b) {
        auto it = bins.find((a << 32) ^ (b + (1LL << 30)));
        if (it == bins.end()) continue;
        for (std::size_t i : it->second) {
          // distance in 3-D between (pr, 0, pz) and the folded grain (r, 0, z)
          const double dr = f[i].r - pr, dz = f[i].z - pz;
          const double d2 = dr * dr + dz * dz;
          if (d2 > cut2) continue;
          const double w = f[i].m * std::exp(-d2 / (2 * w_m * w_m));
          wsum += w;
          pr_sum += w * f[i].vr;
          pz_sum += w * f[i].vz;
        }
      }
    out[j].weight = wsum * norm2d / (2 * std::numbers::pi * std::max(pr, w_m)) / m_mean;
    if (wsum > 0) {
      out[j].v_r = pr_sum / wsum;
      out[j].v_z = pz_sum / wsum;
    }
  }
  std::vector<double> wts;
  for (const auto& o : out)
    if (o.weight > 0) wts.push_back(o.weight);
  if (wts.empty()) return out;
  std::nth_element(wts.begin(), wts.begin() + static_cast<long>(wts.size() / 2), wts.end());
  const double thr = min_weight_fraction * wts[wts.size() / 2];
  for (auto& o : out) o.valid = o.weight > thr;
  return out;
}

FieldComparison compare_fields(const std::vector<std::array<double, 2>>& a,
                               const std::vector<std::array<double, 2>>& b,
                               const std::vector<bool>& mask) {
  if (a.size() != b.size() || a.size() != mask.size())
    throw std::invalid_argument("compare_fields: sizes differ");
  FieldComparison c;
  double sa = 0, sb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (mask[i]) {
      ++c.n_points;
      for (int k = 0; k < 2; ++k) {
        sa += a[i][k];
        sb += b[i][k];
      }
    }
  if (c.n_points == 0) return c;
  const double n = 2.0 * static_cast<double>(c.n_points);
  const double ma = sa / n, mb = sb / n;
  double cab = 0, caa = 0, cbb = 0, d2 = 0, b2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (mask[i])
      for (int k = 0; k < 2; ++k) {
        cab += (a[i][k] - ma) * (b[i][k] - mb);
        caa += (a[i][k] - ma) * (a[i][k] - ma);
        cbb += (b[i][k] - mb) * (b[i][k] - mb);
        d2 += (a[i][k] - b[i][k]) * (a[i][k] - b[i][k]);
        b2 += b[i][k] * b[i][k];
      }
  c.correlation = (caa > 0 && cbb > 0) ? cab / std::sqrt(caa * cbb) : 0.0;
  for (int k = 0; k < 2; ++k) {
    double ma_k = 0, mb_k = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (mask[i]) {
        ma_k += a[i][k];
        mb_k += b[i][k];
      }
    ma_k /= static_cast<double>(c.n_points);
    mb_k /= static_cast<double>(c.n_points);
    double sab = 0, saa = 0, sbb = 0, a2 = 0, b2k = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (mask[i]) {
        sab += (a[i][k] - ma_k) * (b[i][k] - mb_k);
        saa += (a[i][k] - ma_k) * (a[i][k] - ma_k);
        sbb += (b[i][k] - mb_k) * (b[i][k] - mb_k);
        a2 += a[i][k] * a[i][k];
        b2k += b[i][k] * b[i][k];
      }
    // a field constant to roundoff has no correlation (its variations are rounding noise)
    const double tiny = 1e-20;
    const bool varies = saa > tiny * a2 && sbb > tiny * b2k && saa > 0 && sbb > 0;
    const double rk = varies ? sab / std::sqrt(saa * sbb) : 0.0;
    (k == 0 ? c.correlation_r : c.correlation_z) = rk;
  }
  c.relative_l2 = b2 > 0 ? std::sqrt(d2 / b2) : std::sqrt(d2);
  return c;
}

}  // namespace fj::analysis
