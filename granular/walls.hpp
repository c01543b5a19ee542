// focusjet granular: analytic walls (plane, inside of a cylinder) with prescribed velocity.
// Both implement the Wall interface of granular/wall.hpp, the same path the mesh walls use.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "granular/wall.hpp"

namespace fj::granular {

/// An infinite plane through point_m with unit normal n pointing into the granular side. One-sided:
/// a sphere whose centre is behind the plane does not touch it (it has leaked; the leak detector
/// reports it). Translates with a constant velocity.
class PlaneWall : public Wall {
 public:
  PlaneWall(Vec3 point_m, Vec3 normal, Vec3 velocity_m_per_s = {}, int material = 0,
            std::uint64_t feature_id = 0)
      : p_(point_m), p0_(point_m), v_(velocity_m_per_s), mat_(material), feature_(feature_id) {
    const double l = norm(normal);
    if (!(l > 0)) throw std::invalid_argument("PlaneWall: zero normal");
    n_ = normal / l;
  }
  void contacts(const Vec3& c, double r, double skin, std::vector<WallHit>& out) const override {
    const double dist = dot(c - p_, n_);
    if (dist < 0 || dist >= r + skin) return;
    out.push_back({feature_, n_, r - dist, c - dist * n_, v_});
  }
  void advance(double, double dt_s) override { p_ += v_ * dt_s; }
  int material() const override { return mat_; }
  std::string name() const override { return "plane"; }
  std::optional<Vec3> translation_m() const override { return p_ - p0_; }
  const Vec3& point() const { return p_; }
  const Vec3& normal() const { return n_; }
  const Vec3& velocity() const { return v_; }

 private:
  Vec3 p_, p0_, n_, v_;
  int mat_;
  std::uint64_t feature_;
};

/// The inside of an infinite circular cylinder (axis through point_m along axis, radius R):
/// spheres inside touch it when their distance to the axis exceeds R - r. Translates with a
/// constant velocity.
class CylinderWall : public Wall {
 public:
  CylinderWall(Vec3 axis_point_m, Vec3 axis, double radius_m, Vec3 velocity_m_per_s = {},
               int material = 0, std::uint64_t feature_id = 0)
      : p_(axis_point_m),
        p0_(axis_point_m),
        R_(radius_m),
        v_(velocity_m_per_s),
        mat_(material),
        feature_(feature_id) {
    const double l = norm(axis);
    if (!(l > 0) || !(radius_m > 0)) throw std::invalid_argument("CylinderWall: bad axis/radius");
    a_ = axis / l;
  }
  void contacts(const Vec3& c, double r, double skin, std::vector<WallHit>& out) const override {
    const Vec3 d = c - p_;
    const Vec3 radial = d - dot(d, a_) * a_;
    const double rho = norm(radial);
    const double gap = R_ - rho;  // centre-to-wall distance
    if (gap < 0 || gap >= r + skin || !(rho > 0)) return;
    const Vec3 u = radial / rho;  // outward
    out.push_back({feature_, -u, r - gap, c + gap * u, v_});
  }
  void advance(double, double dt_s) override { p_ += v_ * dt_s; }
  int material() const override { return mat_; }
  std::string name() const override { return "cylinder"; }
  std::optional<Vec3> translation_m() const override { return p_ - p0_; }

 private:
  Vec3 p_, p0_, a_;
  double R_;
  Vec3 v_;
  int mat_;
  std::uint64_t feature_;
};

}  // namespace fj::granular
