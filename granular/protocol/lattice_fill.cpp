// focusjet granular/protocol: the jittered lattice fill (see lattice_fill.hpp).
#include "granular/protocol/lattice_fill.hpp"

#include <cmath>
#include <random>

namespace fj::granular::protocol {

std::vector<std::pair<double, double>> lattice_layer(double r_max_m, double a) {
  std::vector<std::pair<double, double>> layer;
  const int nside = static_cast<int>(std::floor(r_max_m / a));
  for (int i = -nside; i <= nside; ++i)
    for (int j = -nside; j <= nside; ++j)
      if (std::hypot(i * a, j * a) <= r_max_m) layer.emplace_back(i * a, j * a);
  return layer;
}

LatticeFill lattice_fill(int n, double r_max_m, double a, double jit, double z_first_m,
                         std::uint64_t seed) {
  LatticeFill f;
  const auto layer = lattice_layer(r_max_m, a);
  f.per_layer = layer.size();
  if (layer.empty() || n <= 0) return f;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  f.x_m.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const auto lyr = static_cast<std::size_t>(k) / layer.size();
    const auto& q = layer[static_cast<std::size_t>(k) % layer.size()];
    const double z = z_first_m + static_cast<double>(lyr) * a;
    const double dx = jit * u(rng), dy = jit * u(rng);
    f.x_m.push_back({q.first + dx, q.second + dy, z});
  }
  f.top_centre_m = f.x_m.back().z;
  return f;
}

}  // namespace fj::granular::protocol
