// focusjet granular: the impact probe. It follows the first contact of a run (pair or wall) and
// measures the quantities of the Chung & Ooi (2011, Granular Matter 13, 643) impact tests:
// peak normal force, peak overlap, contact duration, normal restitution (relative normal velocity
// out / in), rebound angle atan(|v_t'| / |v_n'|) of the relative centre velocity, and the spin of
// the first particle after the contact. Cost: a scan of the contacts per step until the first
// contact forms, then O(N) per step while it lasts (meant for explicit-particle cases).
#pragma once

#include <cmath>
#include <optional>

#include "granular/system.hpp"

namespace fj::granular {

struct ImpactResult {
  double max_normal_force_N = 0, max_overlap_m = 0, contact_duration_s = 0;
  double restitution_normal = 0, incident_angle_deg = 0, rebound_angle_deg = 0;
  double normal_speed_in_m_per_s = 0, normal_speed_out_m_per_s = 0;
  double tangential_velocity_in_m_per_s = 0;   ///< along the incident tangential direction t
  double tangential_velocity_out_m_per_s = 0;  ///< along t (signed)
  double rebound_angular_velocity_rad_s = 0;   ///< |w'| of the first particle
  double rebound_spin_rad_s = 0;  ///< w' . (n x t) of the first particle (> 0 = forward rolling)
  /// The same in the mean contact frame (normal halfway between first touch and separation):
  /// for two spheres sliding past each other the normal turns during the contact.
  double restitution_normal_mid = 0, tangential_velocity_out_mid_m_per_s = 0;
  double normal_turn_deg = 0;  ///< angle between the normals at touch and at separation
  double start_time_s = 0;
  bool complete = false;
};

class ImpactProbe {
 public:
  /// Call before each step (stores the incoming state cheaply for small systems).
  void before_step(const System& s) {
    if (started_ || s.p.size() > kMaxParticles) return;
    v_prev_ = s.p.v_m_per_s;
    id_prev_ = s.p.id;
  }
  /// Call after each step.
  void after_step(const System& s) {
    if (done_ || s.p.size() > kMaxParticles) return;
    if (!started_) {
      if (!find_first(s)) return;
      started_ = true;
      start_step_ = s.steps() - 1;
      r_.start_time_s = static_cast<double>(start_step_) * s.prm.dt_s;
      const Vec3 vin = rel_velocity(s, true);
      vin_ = vin;
      set_frame(vin);
      r_.normal_speed_in_m_per_s = -dot(vin, n_);
      r_.tangential_velocity_in_m_per_s = dot(vin, t_);
      r_.incident_angle_deg =
          std::atan2(norm(vin - dot(vin, n_) * n_), std::abs(dot(vin, n_))) * 180.0 / kPi;
    }
    const ContactState* st = state(s);
    if (st && (st->flags & ContactState::kActive)) {
      r_.max_normal_force_N = std::max(r_.max_normal_force_N, st->fn_N);
      r_.max_overlap_m = std::max(r_.max_overlap_m, st->delta_m);
      return;
    }
    done_ = true;
    r_.complete = true;
    r_.contact_duration_s = static_cast<double>(s.steps() - 1 - start_step_) * s.prm.dt_s;
    const Vec3 vout = rel_velocity(s, false);
    r_.normal_speed_out_m_per_s = dot(vout, n_);
    r_.restitution_normal = r_.normal_speed_in_m_per_s > 0
                                ? r_.normal_speed_out_m_per_s / r_.normal_speed_in_m_per_s
                                : 0;
    r_.tangential_velocity_out_m_per_s = dot(vout, t_);
    r_.rebound_angle_deg =
        std::atan2(norm(vout - dot(vout, n_) * n_), std::abs(dot(vout, n_))) * 180.0 / kPi;
    if (wall_ < 0) {
      const Vec3 d = s.p.x_m[s.index_of(a_)] - s.p.x_m[s.index_of(b_)];
      const Vec3 n_end = d / norm(d);
      r_.normal_turn_deg = std::acos(std::min(1.0, dot(n_end, n_))) * 180.0 / kPi;
      Vec3 nm = n_ + n_end;
      nm = nm / norm(nm);
      Vec3 tm = t_ - dot(t_, nm) * nm;
      tm = tm / norm(tm);
      const Vec3 vin = vin_;
      const double vn_in = -dot(vin, nm);
      r_.restitution_normal_mid = vn_in > 0 ? dot(vout, nm) / vn_in : 0;
      r_.tangential_velocity_out_mid_m_per_s = dot(vout, tm);
    } else {
      r_.restitution_normal_mid = r_.restitution_normal;
      r_.tangential_velocity_out_mid_m_per_s = r_.tangential_velocity_out_m_per_s;
    }
    const Vec3 w = s.p.w_rad_s[static_cast<std::size_t>(s.index_of(a_))];
    r_.rebound_angular_velocity_rad_s = norm(w);
    r_.rebound_spin_rad_s = dot(w, cross(n_, t_));
  }
  bool started() const { return started_; }
  const ImpactResult& result() const { return r_; }
  static constexpr std::size_t kMaxParticles = 2000;

 private:
  bool find_first(const System& s) {
    const auto pair = [&](std::size_t i, std::size_t j, const ContactState& st) {
      if (!(st.flags & ContactState::kActive)) return false;
      a_ = std::min(s.p.id[i], s.p.id[j]);
      b_ = std::max(s.p.id[i], s.p.id[j]);
      wall_ = -1;
      const Vec3 d = s.p.x_m[s.index_of(a_)] - s.p.x_m[s.index_of(b_)];
      n_ = d / norm(d);
      return true;
    };
    const auto wall = [&](std::size_t i, const WallContact& c) {
      a_ = s.p.id[i];
      wall_ = static_cast<int>(c.wall);
      feature_ = c.feature;
      std::vector<WallHit> hits;
      s.walls[wall_]->contacts(s.p.x_m[i], s.p.r_m[i], 0.0, hits);
      n_ = hits.empty() ? Vec3{0, 0, 1} : hits[0].normal;
      vwall_ = hits.empty() ? Vec3{} : hits[0].wall_velocity_m_per_s;
      return true;
    };
    return s.find_pair_entry(pair) || s.find_wall_contact(wall);
  }
  const ContactState* state(const System& s) const {
    if (wall_ < 0) return s.pair_state(a_, b_);
    const WallSlots& w = s.wall_slots(static_cast<std::size_t>(s.index_of(a_)));
    for (int k = 0; k < w.n; ++k)
      if (static_cast<int>(w.c[k].wall) == wall_ && w.c[k].feature == feature_) return &w.c[k].s;
    return nullptr;
  }
  Vec3 velocity_of(const System& s, std::uint64_t id, bool incoming) const {
    if (incoming)
      for (std::size_t k = 0; k < id_prev_.size(); ++k)
        if (id_prev_[k] == id) return v_prev_[k];
    return s.p.v_m_per_s[static_cast<std::size_t>(s.index_of(id))];
  }
  Vec3 rel_velocity(const System& s, bool incoming) const {
    const Vec3 va = velocity_of(s, a_, incoming);
    return wall_ < 0 ? va - velocity_of(s, b_, incoming) : va - vwall_;
  }
  void set_frame(const Vec3& vin) {
    const Vec3 vt = vin - dot(vin, n_) * n_;
    const double l = norm(vt);
    if (l > 1e-12 * (norm(vin) + 1e-300)) {
      t_ = vt / l;
    } else {  // any unit vector normal to n
      const Vec3 e = std::abs(n_.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      t_ = cross(n_, e);
      t_ = t_ / norm(t_);
    }
  }
  bool started_ = false, done_ = false;
  std::int64_t start_step_ = 0;
  std::uint64_t a_ = 0, b_ = 0, feature_ = 0;
  int wall_ = -1;
  Vec3 n_, t_, vwall_, vin_;
  std::vector<Vec3> v_prev_;
  std::vector<std::uint64_t> id_prev_;
  ImpactResult r_;
};

}  // namespace fj::granular
