// focusjet granular/mesh: rigid triangle-mesh walls for the DEM (STL or built geometry).
//
// Contact of a sphere with a triangle mesh, after LIGGGHTS (Kloss et al. 2012, "Models,
// algorithms and validation for opensource DEM and CFD-DEM", Progress in Computational Fluid
// Dynamics 12, 140; source files tri_mesh_I.h and surface_mesh_I.h of LIGGGHTS-PUBLIC 3.8):
//  - the closest point of the sphere centre on each triangle is classified as face, edge or
//    vertex (Voronoi region of the triangle; Ericson 2005, "Real-Time Collision Detection",
//    section 5.1.5);
//  - coplanar triangles sharing an edge are merged into a flat "patch"; edges interior to a patch
//    and vertices interior to a patch are inactive: they never make a contact (as LIGGGHTS'
//    edgeActive/cornerActive flags). The face contact of a patch is computed from ONE plane per
//    patch, so a sphere over a flat surface split into triangles gets exactly the overlap and the
//    normal of the analytic plane wherever it sits (triangle centre, edge, vertex);
//  - one contact per patch (LIGGGHTS' "coplanar contact already" rule of its mesh contact
//    history): hits whose feature belongs to one patch only are reduced to the deepest;
//  - an edge (vertex) contact is kept only if its closest point is also the closest point on every
//    triangle adjacent to that edge (incident to that vertex): a local minimum of the distance to
//    the surface. This is stricter than LIGGGHTS (which activates a non-coplanar shared edge on one
//    of its two triangles only): a sphere over the face of a convex edge gets the face contact and
//    no second contact from the edge, whatever its overlap.
//  - face contacts of two non-coplanar facets (e.g. neighbouring facets of a polygonal tube seen
//    from inside, a concave edge) are both kept: the sphere really touches both planes. For the
//    64-gon tube this happens only within the sagitta band of the shared edge and is the exact
//    contact with the polygon (see docs in the report / tests/granular_mesh/mesh_tube_test.cpp).
//
// Feature ids (stable for the life of the wall, used by the engine to key contact history):
// patch index p for face contacts (all triangles of a flat patch share it), kEdgeFeature | e for
// edge e, kVertexFeature | v for vertex v.
//
// Motion: prescribed translation with a constant (piecewise constant) velocity; the offset is
// evaluated analytically, offset(t) = offset0 + v (t - t0), never accumulated step by step.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "granular/vec3.hpp"
#include "granular/wall.hpp"

namespace fj::granular::mesh {

/// A triangle soup: three corners per triangle [m].
using Triangle = std::array<Vec3, 3>;
using TriangleList = std::vector<Triangle>;

inline constexpr std::uint64_t kEdgeFeature = std::uint64_t{1} << 60;
inline constexpr std::uint64_t kVertexFeature = std::uint64_t{2} << 60;

/// Kind of the closest-point region of a contact.
enum class HitKind : std::uint8_t { kFace, kEdge, kVertex };
/// Classifies a feature id returned in WallHit::feature_id.
HitKind feature_kind(std::uint64_t feature_id);

struct MeshWallOptions {
  std::string name = "mesh";  ///< shown as "mesh:<name>" by name()
  int material = 0;           ///< engine material index of the wall
  /// Vertices closer than this (relative to the bounding-box diagonal) are welded into one [-].
  double weld_tolerance_rel = 1e-9;
  /// Two triangles sharing an edge are coplanar if the angle between their planes is below this
  /// and the far vertex of each lies in the other's plane (relative to the edge length) [rad].
  double coplanar_angle_rad = 1e-8;
  /// Edge of a grid cell [m]; 0 = automatic (half the median triangle extent, at most ~4M
  /// cells). About the grain diameter is a good choice for DEM walls.
  double cell_size_m = 0.0;
  Vec3 velocity_m_per_s{};  ///< initial prescribed translation velocity
};

/// Statistics of the mesh topology (for logs and tests).
struct MeshInfo {
  std::size_t n_triangles = 0, n_vertices = 0, n_edges = 0, n_patches = 0;
  std::size_t n_active_edges = 0, n_active_vertices = 0;
  std::size_t n_boundary_edges = 0, n_nonmanifold_edges = 0;
  std::size_t n_degenerate_dropped = 0;  ///< zero-area triangles removed at construction
  std::array<int, 3> grid_cells{0, 0, 0};
  double cell_size_m = 0.0;
  Vec3 lo_m, hi_m;  ///< bounding box in the mesh frame
};

class TriangleMeshWall final : public Wall {
 public:
  /// Builds topology (welding, patches, active flags) and the query grid. Throws
  /// std::invalid_argument for an empty mesh or non-finite coordinates.
  explicit TriangleMeshWall(const TriangleList& triangles, MeshWallOptions opt = {});

  void contacts(const Vec3& centre_m, double radius_m, double skin_m,
                std::vector<WallHit>& out) const override;
  /// Candidate triangles (indices, increasing): those within radius + reach_skin of the centre.
  bool candidates(const Vec3& centre_m, double radius_m, double reach_skin_m,
                  std::vector<std::uint32_t>& cand) const override;
  /// contacts() restricted to the candidate triangles: the same hits, in the same order (by
  /// feature id), while the centre stays within reach_skin - skin of where they were found.
  void contacts_cached(const Vec3& centre_m, double radius_m, double skin_m,
                       const std::uint32_t* cand, std::size_t n_cand,
                       std::vector<WallHit>& out) const override;
  /// The smallest distance from the centre to the planes of the candidates' patches, less each
  /// patch's largest corner deviation from its plane: every face hit is measured to that plane,
  /// every edge or vertex hit to a point of a candidate triangle (within the deviation of the
  /// plane), and a plane distance is 1-Lipschitz. Tight for a convex container seen from inside
  /// (the tube, its hemispherical bottom), where the planes' distances are the wall's.
  double candidates_distance_bound(const Vec3& centre_m, const std::uint32_t* cand,
                                   std::size_t n_cand) const override;
  void advance(double t_s, double dt_s) override;
  int material() const override { return opt_.material; }
  std::string name() const override { return "mesh:" + opt_.name; }
  std::optional<Vec3> translation_m() const override { return offset_; }

  /// Changes the translation velocity from the current time on (the offset stays continuous).
  void set_velocity(const Vec3& v_m_per_s);
  const Vec3& velocity() const { return vel_; }
  /// Current translation of the mesh from its construction position [m].
  Vec3 offset() const { return offset_; }
  double time_s() const { return time_s_; }

  const MeshInfo& info() const { return info_; }
  /// Triangles in the current (translated) position [m] (for output/inspection).
  TriangleList triangles() const;

 private:
  struct Edge {
    std::uint32_t v0, v1;
    std::int32_t owner_patch;  // patch if every adjacent triangle is in it, else -1
    bool active;
  };
  struct Patch {
    Vec3 normal;     // unit
    double offset;   // normal . x = offset on the plane
    double dev = 0;  // largest |normal . x - offset| of the corners of the patch's triangles [m]
  };

  // Compact per-triangle record for the query loop (one or two cache lines, no indirection).
  struct TriRec {
    Vec3 a, ab, ac;  // corner 0 and the edges to corners 1, 2
    // derived once per triangle, not per query (the same operations as closest(), the same bits):
    // corners 1, 2 as a + ab, a + ac; the normal ab x ac and its squared length
    Vec3 b, c, n;
    double nn;
    Vec3 centre;    // centre of the bounding sphere (centroid)
    double radius;  // radius of the bounding sphere about the centroid
    std::uint32_t patch;
    std::int32_t lo[3];  // lowest grid cell of the triangle's box
  };
  // One candidate before reduction (local to a query).
  struct Cand {
    WallHit hit;
    std::int32_t owner_patch;
  };

  void build_topology(const TriangleList& tris);
  // Phases of build_topology (see the .cpp).
  void weld_vertices(const TriangleList& tris, const Vec3& lo, double diag,
                     std::vector<Vec3>& tri_n, std::vector<double>& tri_area);
  void build_adjacency(const std::vector<Vec3>& tri_n);
  void build_patches(const std::vector<Vec3>& tri_n, const std::vector<double>& tri_area,
                     double diag);
  Patch fit_patch_plane(const std::vector<std::uint32_t>& members, const Vec3& ns, const Vec3& xs,
                        const std::vector<Vec3>& tri_n, const std::vector<double>& tri_area) const;
  void mark_active_features();
  void build_grid();
  bool query_box(const Vec3& p, double reach, std::array<int, 6>& box) const;
  template <class F>
  void for_each_in_box(const std::array<int, 6>& box, F&& f) const;
  void visit(std::uint32_t t, const Vec3& p, double radius_m, double reach,
             std::vector<Cand>& cands) const;
  void reduce(std::vector<Cand>& cands, std::vector<WallHit>& out) const;
  // Closest distance (squared) from p to triangle t, and region code (see .cpp).
  int closest(std::uint32_t t, const Vec3& p, Vec3& q, double& d2) const;
  // q (interior of edge e / vertex v) is the closest point of every adjacent triangle to p
  bool edge_is_local_min(std::uint32_t e, const Vec3& p, const Vec3& q) const;
  bool vertex_is_local_min(std::uint32_t v, const Vec3& p) const;

  MeshWallOptions opt_;
  MeshInfo info_;
  std::vector<Vec3> verts_;
  std::vector<std::array<std::uint32_t, 3>> tri_v_;  // vertex indices
  std::vector<std::array<std::uint32_t, 3>> tri_e_;  // edge k joins corner k and k+1
  std::vector<std::uint32_t> tri_patch_;
  std::vector<Patch> patches_;
  std::vector<Edge> edges_;
  std::vector<std::uint32_t> edge_tri_start_, edge_tri_;  // CSR edge -> triangles
  std::vector<Vec3> edge_tri_in_;  // aligned with edge_tri_: unit in-plane normal of the edge
                                   // pointing into that triangle
  std::vector<std::uint32_t> vert_tri_start_, vert_tri_;  // CSR vertex -> triangles
  std::vector<std::uint8_t> vert_active_;
  std::vector<std::int32_t> vert_owner_patch_;
  // Uniform grid over triangle bounding boxes (mesh frame).
  Vec3 grid_lo_;
  double inv_h_ = 0.0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_start_, cell_tri_;
  std::vector<std::array<std::int32_t, 6>> tri_cells_;  // lo/hi cell index per axis
  std::vector<TriRec> rec_;
  // Lower bound of the distance from any point of a cell to the mesh, in cells: a cell whose
  // Chebyshev index distance to the nearest occupied cell is k is at least (k - 1) h away.
  std::vector<std::uint8_t> cell_clear_;
  // Motion.
  Vec3 vel_, offset_, offset0_;
  double time_s_ = 0.0, t0_s_ = 0.0;
};

}  // namespace fj::granular::mesh
