// focusjet granular/mesh: geometry builders (see builders.hpp).
#include "granular/mesh/builders.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fj::granular::mesh {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("mesh builder: " + what);
}
constexpr double kPi = std::numbers::pi;
}  // namespace

TriangleList tube(double inner_radius_m, double z_lo_m, double z_hi_m, int n_segments, int n_z) {
  require(inner_radius_m > 0.0, "tube radius must be > 0");
  require(z_hi_m > z_lo_m, "tube z range must be increasing");
  require(n_segments >= 3 && n_z >= 1, "tube needs n_segments >= 3 and n_z >= 1");
  const double rv = inner_radius_m / std::cos(kPi / n_segments);
  TriangleList out;
  out.reserve(2 * static_cast<std::size_t>(n_segments) * n_z);
  auto corner = [&](int i, double z) {
    const double th = 2.0 * kPi * (i % n_segments) / n_segments + kPi / n_segments;
    return Vec3{rv * std::cos(th), rv * std::sin(th), z};
  };
  for (int k = 0; k < n_z; ++k) {
    const double z0 = z_lo_m + (z_hi_m - z_lo_m) * k / n_z;
    const double z1 = k + 1 == n_z ? z_hi_m : z_lo_m + (z_hi_m - z_lo_m) * (k + 1) / n_z;
    for (int i = 0; i < n_segments; ++i) {
      const Vec3 p00 = corner(i, z0), p10 = corner(i + 1, z0), p01 = corner(i, z1),
                 p11 = corner(i + 1, z1);
      out.push_back({p00, p10, p11});
      out.push_back({p00, p11, p01});
    }
  }
  return out;
}

TriangleList disk(double rim_radius_m, double z_m, int n_segments, int n_rings) {
  require(rim_radius_m > 0.0, "disk radius must be > 0");
  require(n_segments >= 3 && n_rings >= 1, "disk needs n_segments >= 3 and n_rings >= 1");
  TriangleList out;
  auto pt = [&](int i, int k) {
    const double r = rim_radius_m * k / n_rings;
    const double th = 2.0 * kPi * (i % n_segments) / n_segments + kPi / n_segments;
    return Vec3{r * std::cos(th), r * std::sin(th), z_m};
  };
  const Vec3 c{0.0, 0.0, z_m};
  for (int i = 0; i < n_segments; ++i)
    for (int k = 0; k < n_rings; ++k) {
      if (k == 0) {
        out.push_back({c, pt(i, 1), pt(i + 1, 1)});
      } else {
        out.push_back({pt(i, k), pt(i, k + 1), pt(i + 1, k + 1)});
        out.push_back({pt(i, k), pt(i + 1, k + 1), pt(i + 1, k)});
      }
    }
  return out;
}

TriangleList rectangle(const Vec3& corner_m, const Vec3& e1_m, const Vec3& e2_m, int n1, int n2,
                       bool alternate) {
  require(n1 >= 1 && n2 >= 1, "rectangle needs n1, n2 >= 1");
  require(norm(cross(e1_m, e2_m)) > 0.0, "rectangle edges must not be parallel");
  TriangleList out;
  auto pt = [&](int i, int j) {
    return corner_m + e1_m * (static_cast<double>(i) / n1) + e2_m * (static_cast<double>(j) / n2);
  };
  for (int j = 0; j < n2; ++j)
    for (int i = 0; i < n1; ++i) {
      const Vec3 a = pt(i, j), b = pt(i + 1, j), c = pt(i + 1, j + 1), d = pt(i, j + 1);
      if (alternate && (i + j) % 2 == 1) {
        out.push_back({a, b, d});
        out.push_back({b, c, d});
      } else {
        out.push_back({a, b, c});
        out.push_back({a, c, d});
      }
    }
  return out;
}

TriangleList box(const Vec3& lo, const Vec3& hi, int n) {
  require(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z, "box needs lo < hi on every axis");
  require(n >= 1, "box needs n >= 1");
  // grid coordinates that end exactly on hi (no lo + (hi - lo) roundoff): each face is exactly
  // planar at its nominal coordinate
  auto c = [n](double l, double h, int i) { return i == n ? h : l + (h - l) * i / n; };
  TriangleList out;
  const double lov[3] = {lo.x, lo.y, lo.z}, hiv[3] = {hi.x, hi.y, hi.z};
  for (int ax = 0; ax < 3; ++ax)
    for (int side = 0; side < 2; ++side) {
      const int a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
      auto pt = [&](int i, int j) {
        double v[3];
        v[ax] = side ? hiv[ax] : lov[ax];
        v[a1] = c(lov[a1], hiv[a1], i);
        v[a2] = c(lov[a2], hiv[a2], j);
        return Vec3{v[0], v[1], v[2]};
      };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3 p00 = pt(i, j), p10 = pt(i + 1, j), p11 = pt(i + 1, j + 1), p01 = pt(i, j + 1);
          out.push_back({p00, p10, p11});
          out.push_back({p00, p11, p01});
        }
    }
  return out;
}

TriangleList hemisphere(const Vec3& centre_m, double radius_m, int n_segments, int n_lat,
                        bool pole_down) {
  require(radius_m > 0.0, "hemisphere radius must be > 0");
  require(n_segments >= 3 && n_lat >= 1, "hemisphere needs n_segments >= 3 and n_lat >= 1");
  // latitude phi from -pi/2 (pole) to 0 (equator), as gen_geometry.py
  const double zsign = pole_down ? 1.0 : -1.0;
  auto P = [&](int k, int i) {
    const double phi = -0.5 * kPi + 0.5 * kPi * k / n_lat;
    const double th = 2.0 * kPi * (i % n_segments) / n_segments;
    if (k == 0) return centre_m + Vec3{0.0, 0.0, -zsign * radius_m};
    return centre_m + Vec3{radius_m * std::cos(phi) * std::cos(th),
                           radius_m * std::cos(phi) * std::sin(th),
                           zsign * radius_m * std::sin(phi)};
  };
  TriangleList out;
  for (int k = 0; k < n_lat; ++k)
    for (int i = 0; i < n_segments; ++i) {
      if (k == 0) {
        out.push_back({P(0, 0), P(1, i), P(1, i + 1)});
      } else {
        out.push_back({P(k, i), P(k + 1, i), P(k + 1, i + 1)});
        out.push_back({P(k, i), P(k + 1, i + 1), P(k, i + 1)});
      }
    }
  return out;
}

TriangleList round_bottom(double inner_radius_m, double z_joint_m, int n_segments, int n_lat) {
  require(inner_radius_m > 0.0, "round bottom radius must be > 0");
  require(n_segments >= 3 && n_lat >= 1, "round bottom needs n_segments >= 3 and n_lat >= 1");
  const double rv = inner_radius_m / std::cos(kPi / n_segments);
  const Vec3 c{0.0, 0.0, z_joint_m};
  auto P = [&](int k, int i) {  // k = 0 pole, n_lat equator (on the tube's polygon corners)
    if (k == 0) return c - Vec3{0.0, 0.0, inner_radius_m};
    const double phi = -0.5 * kPi + 0.5 * kPi * k / n_lat;
    const double th = 2.0 * kPi * (i % n_segments) / n_segments + kPi / n_segments;
    const double cr = k == n_lat ? rv : inner_radius_m * std::cos(phi);
    const double z = k == n_lat ? 0.0 : inner_radius_m * std::sin(phi);
    return c + Vec3{cr * std::cos(th), cr * std::sin(th), z};
  };
  TriangleList out;
  for (int k = 0; k < n_lat; ++k)
    for (int i = 0; i < n_segments; ++i) {
      if (k == 0) {
        out.push_back({P(0, 0), P(1, i), P(1, i + 1)});
      } else {
        out.push_back({P(k, i), P(k + 1, i), P(k + 1, i + 1)});
        out.push_back({P(k, i), P(k + 1, i + 1), P(k, i + 1)});
      }
    }
  return out;
}

TriangleList hemispherical_cap(const Vec3& pole_m, double radius_m, int n_segments, int n_lat) {
  return hemisphere(pole_m + Vec3{0.0, 0.0, radius_m}, radius_m, n_segments, n_lat, true);
}

TriangleList join(const TriangleList& a, const TriangleList& b) {
  TriangleList out(a);
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

TriangleList translated(const TriangleList& t, const Vec3& by_m) {
  TriangleList out(t);
  for (Triangle& tri : out)
    for (Vec3& v : tri) v += by_m;
  return out;
}

}  // namespace fj::granular::mesh
