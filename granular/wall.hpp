// focusjet granular: the abstract wall interface of the DEM engine (analytic walls implement it
// here; triangle-mesh walls implement it in granular/mesh/, library focusjet_granular_mesh).
//
// A wall is queried once per sphere per step (virtual call per sphere, never inside the pair
// loop). Each hit carries a stable feature id: the engine keys the tangential/rolling history of a
// wall contact by (particle id, wall index, feature_id), so a feature id must stay the same from
// step to step for the same geometric feature. Coplanar triangles of one flat patch share one id,
// so history carries across them (a sphere rolling over a split plane feels an analytic plane).
//
// Stable interface: granular/mesh codes against it. Every virtual beyond contacts() and name()
// has a default (a fixed wall without a candidate cache or distance bound), so a wall implements
// only what it can offer.
//
// Near-wall list: the engine queries a wall only for the grains found within reach of it at the
// last list build (built with the neighbour list, same skin). A wall that reports its rigid
// translation lets the engine refresh that list when the wall has moved by a skin relative to a
// grain; a wall that reports nothing (the default) is queried by every grain on every step.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "granular/vec3.hpp"

namespace fj::granular {

/// One contact (or contact candidate) of a sphere with a wall [SI units].
struct WallHit {
  std::uint64_t feature_id = 0;  ///< stable id of the wall feature (see above)
  Vec3 normal;                   ///< unit normal from the wall toward the sphere centre [-]
  double overlap_m = 0.0;        ///< radius - distance from centre to the wall (> 0 in contact) [m]
  Vec3 point_m;                  ///< contact point on the wall surface [m]
  Vec3 wall_velocity_m_per_s;    ///< velocity of the wall at the contact point [m/s]
};

/// A wall the spheres collide with. Walls are treated as rigid bodies of infinite mass and radius
/// of curvature (the engine's mix() takes R, m -> infinity for the wall side).
class Wall {
 public:
  virtual ~Wall() = default;
  /// Appends to `out` every hit of the sphere (centre, radius) with overlap > -skin_m; hits with
  /// overlap <= 0 are candidates only (the engine ignores them for forces). Must not clear `out`.
  /// Must be thread-safe for concurrent calls (const, no mutable state).
  virtual void contacts(const Vec3& centre_m, double radius_m, double skin_m,
                        std::vector<WallHit>& out) const = 0;
  /// Prescribed motion: move the wall from time t_s to t_s + dt_s (default: a fixed wall).
  virtual void advance(double t_s, double dt_s) {
    (void)t_s;
    (void)dt_s;
  }
  /// Index of the material of the wall in the engine's material table (default 0).
  virtual int material() const { return 0; }
  /// Short human name for logs, e.g. "plane", "cylinder", "mesh:tube.stl".
  virtual std::string name() const = 0;
  /// Translation of the wall from its construction position [m], if the wall only ever moves by
  /// rigid translation and its set of contacts changes only with the distance to it. std::nullopt
  /// (the default): unknown motion, the wall is queried by every grain on every step.
  virtual std::optional<Vec3> translation_m() const { return std::nullopt; }

  /// Candidate cache (optional, for walls with many features such as meshes).
  /// candidates() appends opaque feature-candidate ids (a mesh: triangles) that can touch a
  /// sphere of radius_m whose centre lies within reach_skin_m - skin_m of centre_m, and returns
  /// true; contacts_cached() with those ids then returns exactly what contacts() would (same hits,
  /// same order) for such a centre and skin_m. The default has no cache: candidates() returns
  /// false and the engine calls contacts().
  virtual bool candidates(const Vec3& centre_m, double radius_m, double reach_skin_m,
                          std::vector<std::uint32_t>& cand) const {
    (void)centre_m;
    (void)radius_m;
    (void)reach_skin_m;
    (void)cand;
    return false;
  }
  virtual void contacts_cached(const Vec3& centre_m, double radius_m, double skin_m,
                               const std::uint32_t* cand, std::size_t n_cand,
                               std::vector<WallHit>& out) const {
    (void)cand;
    (void)n_cand;
    contacts(centre_m, radius_m, skin_m, out);
  }
  /// Distance bound of a candidate cache (optional): B [m] such that, for the wall in
  /// its current position and any centre c, every hit of contacts_cached(c, ...) with these
  /// candidates lies at distance radius - overlap >= B - |c - centre_m - dT| from c, dT the
  /// wall's translation from now until then (B is a lower bound of a 1-Lipschitz distance). The
  /// engine skips the query of a grain without wall history while B - (its displacement) exceeds
  /// its radius (no hit can then overlap). Default: -infinity (no bound, never skipped).
  virtual double candidates_distance_bound(const Vec3& centre_m, const std::uint32_t* cand,
                                           std::size_t n_cand) const {
    (void)centre_m;
    (void)cand;
    (void)n_cand;
    return -std::numeric_limits<double>::infinity();
  }
};

}  // namespace fj::granular
