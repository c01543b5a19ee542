// focusjet granular/protocol: scheduled walls and the hemispherical cap (see schedule_wall.hpp).
#include "granular/protocol/schedule_wall.hpp"

#include <cmath>

namespace fj::granular::protocol {

const MotionSegment* MotionSchedule::at(double t_s) const {
  const MotionSegment* s = nullptr;
  for (const auto& g : segments)
    if (g.t_start_s <= t_s) s = &g;
  return s;
}
Vec3 MotionSchedule::offset(double t_s) const {
  const MotionSegment* s = at(t_s);
  return s ? s->offset_m + (t_s - s->t_start_s) * s->velocity_m_per_s : Vec3{};
}
Vec3 MotionSchedule::velocity(double t_s) const {
  const MotionSegment* s = at(t_s);
  return s ? s->velocity_m_per_s : Vec3{};
}
bool MotionSchedule::enabled(double t_s) const {
  const MotionSegment* s = at(t_s);
  return s ? s->enabled : true;
}
void MotionSchedule::change(double t_s, Vec3 v, bool en) {
  set(t_s, offset(t_s), v, en);
}
void MotionSchedule::set(double t_s, Vec3 off, Vec3 v, bool en) {
  segments.push_back({t_s, off, v, en});
}

void ScheduledWall::contacts(const Vec3& c, double r, double skin,
                             std::vector<WallHit>& out) const {
  const MotionSegment* s = sched_->at(now_s_);
  if (s && !s->enabled) return;
  const Vec3 off = sched_->offset(now_s_);
  const Vec3 vel = sched_->velocity(now_s_);
  const std::size_t n0 = out.size();
  inner_->contacts(c - off, r, skin, out);
  for (std::size_t k = n0; k < out.size(); ++k) {
    out[k].point_m += off;
    out[k].wall_velocity_m_per_s += vel;
  }
}

void HemisphereCap::contacts(const Vec3& c, double r, double skin,
                             std::vector<WallHit>& out) const {
  const Vec3 d = c - c_;
  if (d.z <= 0) {
    const double dist = norm(d);
    if (!(dist > 0)) return;
    const double gap = dist - R_;
    if (gap < 0 || gap >= r + skin) return;  // inside the sphere: not this wall's side
    const Vec3 n = d / dist;
    out.push_back({0, n, r - gap, c_ + R_ * n, {}});
    return;
  }
  // above the equator: the rim circle (radius R in the plane z = c.z)
  const double rho = std::hypot(d.x, d.y);
  if (!(rho > 0)) return;
  const Vec3 q = c_ + Vec3{d.x / rho * R_, d.y / rho * R_, 0};
  const Vec3 e = c - q;
  const double dist = norm(e);
  if (!(dist > 0) || dist >= r + skin) return;
  out.push_back({1, e / dist, r - dist, q, {}});
}

void OpenTubeWall::contacts(const Vec3& c, double r, double skin, std::vector<WallHit>& out) const {
  if (!(c.z > rim_)) {  // below the rim (and NaN-safe): the cylinder's side, bitwise
    side_.contacts(c, r, skin, out);
    return;
  }
  // above the rim: the rim circle (radius R in the plane z = rim), from any side
  const double rho = std::hypot(c.x, c.y);
  if (!(rho > 0)) return;
  const Vec3 q{c.x / rho * R_, c.y / rho * R_, rim_};
  const Vec3 e = c - q;
  const double dist = norm(e);
  if (!(dist > 0) || dist >= r + skin) return;
  out.push_back({kRimFeature, e / dist, r - dist, q, {}});
}

}  // namespace fj::granular::protocol
