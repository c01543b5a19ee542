// focusjet granular/protocol: walls whose motion follows a piecewise-linear schedule in absolute
// time, so a restarted run (whose engine replays Wall::advance from step 0) finds every wall where
// the uninterrupted run had it. Used for the hemispherical cap (press / hold / withdraw) and for
// the lab-frame variant of the impulsive stop (tube and bottom moving up at U0 after impact).
//
// HemisphereCap: the outer surface of the lower half of a sphere (pole down), the crater former of
// the paper's concave-surface runs (the LIGGGHTS baseline's cap.stl, a hemisphere of 0.98 R_T).
// A grain below the equator plane touches it when |x - c| < R + r; above the equator only the rim
// circle (a torus edge of zero thickness) can be touched.
//
// OpenTubeWall: the tube of the jet protocol, open at the top. Below its rim (z <= rim height in
// its own frame) it is the inside of the circular cylinder of radius R about the z axis (exactly
// granular/walls.hpp's CylinderWall); above the rim only the rim circle (an edge of zero
// thickness) can be touched, so grains thrown above the rim fly free. The distance to the wall is
// the distance to the closed set {side, z <= rim}, continuous and 1-Lipschitz across the rim, as
// the engine's near-wall list needs (granular/wall.hpp). The rim height may be infinite (a sleeve
// that extends the tube upward, used while a lattice taller than the tube settles).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granular/wall.hpp"
#include "granular/walls.hpp"

namespace fj::granular::protocol {

/// One segment of a schedule: from t_start_s on, offset(t) = offset_m + velocity (t - t_start_s).
struct MotionSegment {
  double t_start_s = 0;
  Vec3 offset_m;
  Vec3 velocity_m_per_s;
  bool enabled = true;  ///< a disabled wall makes no contact
};

/// Piecewise-linear translation; segments sorted by t_start_s. Before the first segment: at rest at
/// offset 0, enabled.
class MotionSchedule {
 public:
  std::vector<MotionSegment> segments;
  const MotionSegment* at(double t_s) const;
  Vec3 offset(double t_s) const;
  Vec3 velocity(double t_s) const;
  bool enabled(double t_s) const;
  /// Appends a segment starting at t_s continuing from the current offset (no jump).
  void change(double t_s, Vec3 velocity_m_per_s, bool enabled);
  /// Appends a segment starting at t_s with an explicit offset.
  void set(double t_s, Vec3 offset_m, Vec3 velocity_m_per_s, bool enabled);
};

/// A wall at rest in its own frame, translated by a shared schedule. The engine calls
/// advance(t, dt) after moving the grains to t + dt; the wall then sits at offset(t + dt).
class ScheduledWall final : public Wall {
 public:
  ScheduledWall(std::unique_ptr<Wall> inner, std::shared_ptr<const MotionSchedule> schedule)
      : inner_(std::move(inner)), sched_(std::move(schedule)) {}
  void contacts(const Vec3& centre_m, double radius_m, double skin_m,
                std::vector<WallHit>& out) const override;
  void advance(double t_s, double dt_s) override { now_s_ = t_s + dt_s; }
  int material() const override { return inner_->material(); }
  std::string name() const override { return "scheduled:" + inner_->name(); }
  /// The schedule's offset plus the inner wall's own translation, for the engine's near-wall list
  /// (granular/wall.hpp); nullopt if the inner wall reports none. A disabled wall reports its
  /// offset shifted by kDisabledShift_m, so that enabling or disabling it moves it by far more than
  /// a skin and the engine rebuilds the list (a disabled wall is in no grain's list).
  std::optional<Vec3> translation_m() const override {
    const std::optional<Vec3> t = inner_->translation_m();
    if (!t) return std::nullopt;
    Vec3 o = offset() + *t;
    if (!enabled()) o.z += kDisabledShift_m;
    return o;
  }
  static constexpr double kDisabledShift_m = 1.0;
  void set_time(double t_s) { now_s_ = t_s; }
  double time_s() const { return now_s_; }
  Vec3 offset() const { return sched_->offset(now_s_); }
  bool enabled() const { return sched_->enabled(now_s_); }

 private:
  std::unique_ptr<Wall> inner_;
  std::shared_ptr<const MotionSchedule> sched_;
  double now_s_ = 0;
};

/// Lower hemisphere of radius R about centre (pole at centre - R e_z), touched from outside.
class HemisphereCap final : public Wall {
 public:
  HemisphereCap(Vec3 centre_m, double radius_m, int material = 0)
      : c_(centre_m), R_(radius_m), mat_(material) {}
  void contacts(const Vec3& centre_m, double radius_m, double skin_m,
                std::vector<WallHit>& out) const override;
  int material() const override { return mat_; }
  std::string name() const override { return "hemisphere_cap"; }
  std::optional<Vec3> translation_m() const override { return Vec3{}; }  // never moves itself
  const Vec3& centre() const { return c_; }
  double radius() const { return R_; }

 private:
  Vec3 c_;
  double R_;
  int mat_;
};

/// The tube open at the top (see the header comment): radius R about the z axis, rim at
/// rim_height_m (its own frame; +infinity = no rim).
class OpenTubeWall final : public Wall {
 public:
  OpenTubeWall(double radius_m, double rim_height_m, int material = 0)
      : side_(Vec3{0, 0, 0}, Vec3{0, 0, 1}, radius_m, Vec3{}, material),
        R_(radius_m),
        rim_(rim_height_m),
        mat_(material) {}
  void contacts(const Vec3& centre_m, double radius_m, double skin_m,
                std::vector<WallHit>& out) const override;
  int material() const override { return mat_; }
  std::string name() const override { return "open_tube"; }
  std::optional<Vec3> translation_m() const override { return Vec3{}; }  // never moves itself
  double rim_height_m() const { return rim_; }
  /// Moves the rim (between steps only: the engine's near-wall list was built for the old one;
  /// lowering it from infinity removes contacts only, which the list tolerates).
  void set_rim_height_m(double z) { rim_ = z; }
  /// Feature id of a rim contact (the side is feature 0).
  static constexpr std::uint64_t kRimFeature = 1;

 private:
  CylinderWall side_;
  double R_, rim_;
  int mat_;
};

}  // namespace fj::granular::protocol
