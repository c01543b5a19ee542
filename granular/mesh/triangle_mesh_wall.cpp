// focusjet granular/mesh: triangle-mesh wall (see the header for the contact rules and sources).
#include "granular/mesh/triangle_mesh_wall.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace fj::granular::mesh {

namespace {

// Region codes returned by TriangleMeshWall::closest().
constexpr int kRegionFace = 0;
constexpr int kRegionEdge0 = 1;  // edges 0,1,2 join corners (0,1), (1,2), (2,0)
constexpr int kRegionVert0 = 4;  // vertices 0,1,2

// Relative tolerance of the inclusive face test (barycentric weights >= -kFaceTol): a centre
// whose projection lies on a shared edge is claimed as face by both triangles (then reduced to
// one per patch) rather than by neither.
constexpr double kFaceTol = 1e-12;

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
Vec3 vmin(const Vec3& a, const Vec3& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
Vec3 vmax(const Vec3& a, const Vec3& b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}

struct KeyHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::int64_t x : k) {
      h ^= static_cast<std::uint64_t>(x);
      h *= 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

HitKind feature_kind(std::uint64_t feature_id) {
  if (feature_id & kVertexFeature) return HitKind::kVertex;
  if (feature_id & kEdgeFeature) return HitKind::kEdge;
  return HitKind::kFace;
}

TriangleMeshWall::TriangleMeshWall(const TriangleList& triangles, MeshWallOptions opt)
    : opt_(std::move(opt)), vel_(opt_.velocity_m_per_s) {
  if (triangles.empty())
    throw std::invalid_argument("triangle mesh wall '" + opt_.name + "': no triangles");
  for (const Triangle& t : triangles)
    for (const Vec3& v : t)
      if (!finite(v))
        throw std::invalid_argument("triangle mesh wall '" + opt_.name +
                                    "': non-finite vertex coordinate");
  if (!(opt_.weld_tolerance_rel >= 0.0) || !(opt_.coplanar_angle_rad >= 0.0) ||
      !(opt_.cell_size_m >= 0.0) || !finite(opt_.velocity_m_per_s))
    throw std::invalid_argument("triangle mesh wall '" + opt_.name + "': invalid options");
  build_topology(triangles);
  build_grid();
}

void TriangleMeshWall::build_topology(const TriangleList& tris) {
  Vec3 lo = tris[0][0], hi = tris[0][0];
  for (const Triangle& t : tris)
    for (const Vec3& v : t) {
      lo = vmin(lo, v);
      hi = vmax(hi, v);
    }
  const double diag = norm(hi - lo);
  if (!(diag > 0.0))
    throw std::invalid_argument("triangle mesh wall '" + opt_.name + "': all vertices coincide");
  info_.lo_m = lo;
  info_.hi_m = hi;
  std::vector<Vec3> tri_n;  // unit normals
  std::vector<double> tri_area;
  weld_vertices(tris, lo, diag, tri_n, tri_area);
  build_adjacency(tri_n);
  build_patches(tri_n, tri_area, diag);
  mark_active_features();
  info_.n_triangles = tri_v_.size();
  info_.n_vertices = verts_.size();
  info_.n_edges = edges_.size();
  info_.n_patches = patches_.size();
}

// Welds vertices closer than tol (hash grid of cell tol, 27-neighbour search) and keeps the
// triangles of non-zero area, with their unit normals and areas.
void TriangleMeshWall::weld_vertices(const TriangleList& tris, const Vec3& lo, double diag,
                                     std::vector<Vec3>& tri_n, std::vector<double>& tri_area) {
  const double tol = std::max(opt_.weld_tolerance_rel * diag, 1e-300);
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>, KeyHash> buckets;
  auto key = [&](const Vec3& v) {
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor((v.x - lo.x) / tol)),
                                       static_cast<std::int64_t>(std::floor((v.y - lo.y) / tol)),
                                       static_cast<std::int64_t>(std::floor((v.z - lo.z) / tol))};
  };
  auto weld = [&](const Vec3& v) -> std::uint32_t {
    const auto k = key(v);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = buckets.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == buckets.end()) continue;
          for (std::uint32_t i : it->second)
            if (norm2(verts_[i] - v) <= tol * tol) return i;
        }
    verts_.push_back(v);
    const auto id = static_cast<std::uint32_t>(verts_.size() - 1);
    buckets[k].push_back(id);
    return id;
  };
  for (const Triangle& t : tris) {
    std::array<std::uint32_t, 3> ids{weld(t[0]), weld(t[1]), weld(t[2])};
    if (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2]) {
      ++info_.n_degenerate_dropped;
      continue;
    }
    const Vec3 a = verts_[ids[0]], b = verts_[ids[1]], c = verts_[ids[2]];
    const Vec3 n = cross(b - a, c - a);
    const double l2 = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
    const double nn = norm(n);
    if (!(nn > 1e-14 * l2)) {  // zero area (collinear corners)
      ++info_.n_degenerate_dropped;
      continue;
    }
    tri_v_.push_back(ids);
    tri_n.push_back(n / nn);
    tri_area.push_back(0.5 * nn);
  }
  if (tri_v_.empty())
    throw std::invalid_argument("triangle mesh wall '" + opt_.name +
                                "': every triangle is degenerate (zero area)");
}

// Edges (unique vertex pairs), the edge -> triangle adjacency with the in-plane edge normals, and
// the vertex -> triangle adjacency.
void TriangleMeshWall::build_adjacency(const std::vector<Vec3>& tri_n) {
  const std::size_t nt = tri_v_.size();
  std::unordered_map<std::uint64_t, std::uint32_t> edge_of;
  tri_e_.resize(nt);
  std::vector<std::uint32_t> edge_count;
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = tri_v_[t][k], b = tri_v_[t][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      const std::uint64_t ek = (static_cast<std::uint64_t>(a) << 32) | b;
      auto [it, fresh] = edge_of.try_emplace(ek, static_cast<std::uint32_t>(edges_.size()));
      if (fresh) {
        edges_.push_back({a, b, -1, true});
        edge_count.push_back(0);
      }
      tri_e_[t][k] = it->second;
      ++edge_count[it->second];
    }
  const std::size_t ne = edges_.size();
  edge_tri_start_.assign(ne + 1, 0);
  for (std::size_t e = 0; e < ne; ++e) edge_tri_start_[e + 1] = edge_tri_start_[e] + edge_count[e];
  edge_tri_.resize(edge_tri_start_[ne]);
  {
    std::vector<std::uint32_t> fill(edge_tri_start_.begin(), edge_tri_start_.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) edge_tri_[fill[tri_e_[t][k]]++] = static_cast<std::uint32_t>(t);
  }
  edge_tri_in_.resize(edge_tri_.size());
  for (std::size_t e = 0; e < ne; ++e)
    for (std::uint32_t j = edge_tri_start_[e]; j < edge_tri_start_[e + 1]; ++j) {
      const std::uint32_t t = edge_tri_[j];
      const Vec3 a = verts_[edges_[e].v0], ev = verts_[edges_[e].v1] - a;
      std::uint32_t third = tri_v_[t][0];
      for (std::uint32_t v : tri_v_[t])
        if (v != edges_[e].v0 && v != edges_[e].v1) third = v;
      Vec3 u = cross(tri_n[t], ev);
      u = u / norm(u);
      if (dot(verts_[third] - a, u) < 0.0) u = -u;
      edge_tri_in_[j] = u;
    }
  const std::size_t nv = verts_.size();
  vert_tri_start_.assign(nv + 1, 0);
  for (const auto& tv : tri_v_)
    for (std::uint32_t v : tv) ++vert_tri_start_[v + 1];
  for (std::size_t v = 0; v < nv; ++v) vert_tri_start_[v + 1] += vert_tri_start_[v];
  vert_tri_.resize(vert_tri_start_[nv]);
  {
    std::vector<std::uint32_t> fill(vert_tri_start_.begin(), vert_tri_start_.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (std::uint32_t v : tri_v_[t]) vert_tri_[fill[v]++] = static_cast<std::uint32_t>(t);
  }
}

// Flat patches: grown from a seed triangle over manifold edges to neighbours coplanar with the
// SEED's plane (no drift along a gently curved surface).
void TriangleMeshWall::build_patches(const std::vector<Vec3>& tri_n,
                                     const std::vector<double>& tri_area, double diag) {
  const std::size_t nt = tri_v_.size();
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  tri_patch_.assign(nt, kNone);
  const double sin_tol = opt_.coplanar_angle_rad;
  std::vector<std::uint32_t> stack;
  for (std::size_t s = 0; s < nt; ++s) {
    if (tri_patch_[s] != kNone) continue;
    const auto p = static_cast<std::uint32_t>(patches_.size());
    const Vec3 ns = tri_n[s];
    const Vec3 xs = verts_[tri_v_[s][0]];
    tri_patch_[s] = p;
    stack.assign(1, static_cast<std::uint32_t>(s));
    std::vector<std::uint32_t> members;
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      members.push_back(t);
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t e = tri_e_[t][k];
        if (edge_tri_start_[e + 1] - edge_tri_start_[e] != 2) continue;  // boundary/non-manifold
        for (std::uint32_t j = edge_tri_start_[e]; j < edge_tri_start_[e + 1]; ++j) {
          const std::uint32_t u = edge_tri_[j];
          if (tri_patch_[u] != kNone) continue;
          if (norm(cross(ns, tri_n[u])) > sin_tol) continue;
          const double len = std::sqrt(norm2(verts_[edges_[e].v1] - verts_[edges_[e].v0]));
          bool in_plane = true;
          for (std::uint32_t v : tri_v_[u])
            if (std::abs(dot(ns, verts_[v] - xs)) > sin_tol * len + 1e-15 * diag) in_plane = false;
          if (!in_plane) continue;
          tri_patch_[u] = p;
          stack.push_back(u);
        }
      }
    }
    patches_.push_back(fit_patch_plane(members, ns, xs, tri_n, tri_area));
  }
}

// Patch plane: area-weighted normal (oriented like the seed's normal ns), area-weighted offset.
TriangleMeshWall::Patch TriangleMeshWall::fit_patch_plane(
    const std::vector<std::uint32_t>& members, const Vec3& ns, const Vec3& xs,
    const std::vector<Vec3>& tri_n, const std::vector<double>& tri_area) const {
  Vec3 nsum{};
  double asum = 0.0, osum = 0.0;
  for (std::uint32_t t : members) {
    const double w = tri_area[t] * (dot(tri_n[t], ns) >= 0.0 ? 1.0 : -1.0);
    nsum += tri_n[t] * w;
  }
  // offset: n . (seed vertex xs) plus the area-weighted mean deviation of the patch corners
  // (exactly n . x when the patch is exactly planar, e.g. axis-aligned)
  const Vec3 pn = nsum / norm(nsum);
  const double o0 = dot(pn, xs);
  for (std::uint32_t t : members) {
    double dev = 0.0;
    for (std::uint32_t v : tri_v_[t]) dev += dot(pn, verts_[v]) - o0;
    osum += tri_area[t] * dev / 3.0;
    asum += tri_area[t];
  }
  const double off = o0 + osum / asum;
  double dev = 0.0;
  for (std::uint32_t t : members)
    for (std::uint32_t v : tri_v_[t]) dev = std::max(dev, std::abs(dot(pn, verts_[v]) - off));
  return {pn, off, dev};
}

// Active flags and owner patches of the edges and vertices.
void TriangleMeshWall::mark_active_features() {
  const std::size_t nt = tri_v_.size(), ne = edges_.size(), nv = verts_.size();
  for (std::size_t e = 0; e < ne; ++e) {
    const std::uint32_t b = edge_tri_start_[e], n = edge_tri_start_[e + 1] - b;
    const std::uint32_t p0 = tri_patch_[edge_tri_[b]];
    bool same = true;
    for (std::uint32_t j = b; j < b + n; ++j) same = same && tri_patch_[edge_tri_[j]] == p0;
    edges_[e].owner_patch = same ? static_cast<std::int32_t>(p0) : -1;
    edges_[e].active = !(same && n == 2);  // inactive: interior edge of a flat patch
    if (n == 1) ++info_.n_boundary_edges;
    if (n > 2) ++info_.n_nonmanifold_edges;
    if (edges_[e].active) ++info_.n_active_edges;
  }
  vert_active_.assign(nv, 0);
  vert_owner_patch_.assign(nv, -1);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      // a vertex is active iff one of its edges is active
      if (edges_[tri_e_[t][k]].active) {
        vert_active_[edges_[tri_e_[t][k]].v0] = 1;
        vert_active_[edges_[tri_e_[t][k]].v1] = 1;
      }
    }
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t p0 = tri_patch_[vert_tri_[vert_tri_start_[v]]];
    bool same = true;
    for (std::uint32_t j = vert_tri_start_[v]; j < vert_tri_start_[v + 1]; ++j)
      same = same && tri_patch_[vert_tri_[j]] == p0;
    vert_owner_patch_[v] = same ? static_cast<std::int32_t>(p0) : -1;
    if (vert_active_[v]) ++info_.n_active_vertices;
  }
}

void TriangleMeshWall::build_grid() {
  const std::size_t nt = tri_v_.size();
  std::vector<double> ext(nt);
  Vec3 lo = verts_[0], hi = verts_[0];
  for (const Vec3& v : verts_) {
    lo = vmin(lo, v);
    hi = vmax(hi, v);
  }
  for (std::size_t t = 0; t < nt; ++t) {
    const Vec3 a = verts_[tri_v_[t][0]], b = verts_[tri_v_[t][1]], c = verts_[tri_v_[t][2]];
    const Vec3 d = vmax(a, vmax(b, c)) - vmin(a, vmin(b, c));
    ext[t] = std::max({d.x, d.y, d.z});
  }
  double h = opt_.cell_size_m;
  if (h <= 0.0) {
    std::nth_element(ext.begin(), ext.begin() + static_cast<std::ptrdiff_t>(nt / 2), ext.end());
    h = 0.5 * ext[nt / 2];
  }
  const Vec3 span = hi - lo;
  const double maxspan = std::max({span.x, span.y, span.z});
  h = std::max(h, maxspan * 1e-6);
  auto ncell = [&](double s) { return std::max(1, static_cast<int>(std::ceil(s / h)) + 1); };
  while (static_cast<double>(ncell(span.x)) * ncell(span.y) * ncell(span.z) > 4.0e6) h *= 1.25;
  nx_ = ncell(span.x);
  ny_ = ncell(span.y);
  nz_ = ncell(span.z);
  // centre the grid on the bounding box (half a cell of margin each side at least)
  grid_lo_ =
      lo - Vec3{0.5 * (nx_ * h - span.x), 0.5 * (ny_ * h - span.y), 0.5 * (nz_ * h - span.z)};
  inv_h_ = 1.0 / h;
  info_.grid_cells = {nx_, ny_, nz_};
  info_.cell_size_m = h;

  auto cell = [&](double x, double x0, int n) {
    const int i = static_cast<int>(std::floor((x - x0) * inv_h_));
    return std::clamp(i, 0, n - 1);
  };
  tri_cells_.resize(nt);
  const std::size_t ncells = static_cast<std::size_t>(nx_) * ny_ * nz_;
  cell_start_.assign(ncells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
      cell_tri_.resize(cell_start_[ncells]);
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (std::size_t t = 0; t < nt; ++t) {
      const Vec3 a = verts_[tri_v_[t][0]], b = verts_[tri_v_[t][1]], c = verts_[tri_v_[t][2]];
      const Vec3 tlo = vmin(a, vmin(b, c)), thi = vmax(a, vmax(b, c));
      auto& tc = tri_cells_[t];
      tc = {cell(tlo.x, grid_lo_.x, nx_), cell(tlo.y, grid_lo_.y, ny_),
            cell(tlo.z, grid_lo_.z, nz_), cell(thi.x, grid_lo_.x, nx_),
            cell(thi.y, grid_lo_.y, ny_), cell(thi.z, grid_lo_.z, nz_)};
      for (int k = tc[2]; k <= tc[5]; ++k)
        for (int j = tc[1]; j <= tc[4]; ++j)
          for (int i = tc[0]; i <= tc[3]; ++i) {
            const std::size_t ci = (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
            if (pass == 0)
              ++cell_start_[ci + 1];
            else
              cell_tri_[fill[ci]++] = static_cast<std::uint32_t>(t);
          }
    }
  }
  rec_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const Vec3 a = verts_[tri_v_[t][0]], b = verts_[tri_v_[t][1]], c = verts_[tri_v_[t][2]];
    const Vec3 g = (a + b + c) / 3.0;
    const double r2 =
        std::sqrt(std::max({norm2(a - g), norm2(b - g), norm2(c - g)})) * (1.0 + 1e-12);
    TriRec& r = rec_[t];
    r.a = a;
    r.ab = b - a;
    r.ac = c - a;
    r.b = r.a + r.ab;
    r.c = r.a + r.ac;
    r.n = cross(r.ab, r.ac);
    r.nn = dot(r.n, r.n);
    r.centre = g;
    r.radius = r2;
    r.patch = tri_patch_[t];
    r.lo[0] = tri_cells_[t][0];
    r.lo[1] = tri_cells_[t][1];
    r.lo[2] = tri_cells_[t][2];
  }
  // Chebyshev distance transform (26-neighbour BFS) from the occupied cells, capped at 255.
  cell_clear_.assign(ncells, 255);
  std::vector<std::size_t> front;
  for (std::size_t c = 0; c < ncells; ++c)
    if (cell_start_[c + 1] > cell_start_[c]) {
      cell_clear_[c] = 0;
      front.push_back(c);
    }
  for (int level = 1; level < 255 && !front.empty(); ++level) {
    std::vector<std::size_t> next;
    for (std::size_t c : front) {
      const int i = static_cast<int>(c % nx_), j = static_cast<int>((c / nx_) % ny_),
                k = static_cast<int>(c / (static_cast<std::size_t>(nx_) * ny_));
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj, cc = k + dk;
            if (a < 0 || b < 0 || cc < 0 || a >= nx_ || b >= ny_ || cc >= nz_) continue;
            const std::size_t n = (static_cast<std::size_t>(cc) * ny_ + b) * nx_ + a;
            if (cell_clear_[n] != 255) continue;
            cell_clear_[n] = static_cast<std::uint8_t>(level);
            next.push_back(n);
          }
    }
    front.swap(next);
  }
}

// Closest point q of triangle t to p (squared distance d2) and its region: kRegionFace,
// kRegionEdge0 + k (edge k from corner k to k+1), kRegionVert0 + k. The face test comes first and
// is inclusive (barycentric weights >= -kFaceTol); the rest follows Ericson (2005) 5.1.5.
int TriangleMeshWall::closest(std::uint32_t t, const Vec3& p, Vec3& q, double& d2) const {
  const TriRec& r = rec_[t];
  const Vec3 a = r.a, ab = r.ab, ac = r.ac, ap = p - a;
  const Vec3 b = r.b, c = r.c;
  const Vec3 n = r.n;
  const double nn = r.nn;
  const double wc = dot(n, cross(ab, ap));  // barycentric weight of c, times nn
  const double wb = dot(n, cross(ap, ac));  // of b
  const double wa = nn - wb - wc;           // of a
  const double ftol = -kFaceTol * nn;
  if (wa >= ftol && wb >= ftol && wc >= ftol) {
    q = p - n * (dot(n, ap) / nn);
    d2 = norm2(p - q);
    return kRegionFace;
  }
  auto done = [&](const Vec3& x, int region) {
    q = x;
    d2 = norm2(p - q);
    return region;
  };
  const double d1 = dot(ab, ap), d2_ = dot(ac, ap);
  if (d1 <= 0.0 && d2_ <= 0.0) return done(a, kRegionVert0 + 0);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return done(b, kRegionVert0 + 1);
  const double vc = d1 * d4 - d3 * d2_;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return done(a + ab * (d1 / (d1 - d3)), kRegionEdge0);
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return done(c, kRegionVert0 + 2);
  const double vb = d5 * d2_ - d1 * d6;
  if (vb <= 0.0 && d2_ >= 0.0 && d6 <= 0.0)
    return done(a + ac * (d2_ / (d2_ - d6)), kRegionEdge0 + 2);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return done(b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), kRegionEdge0 + 1);
  // inside by Ericson's test though outside the tolerant one: only by roundoff
  q = p - n * (dot(n, ap) / nn);
  d2 = norm2(p - q);
  return kRegionFace;
}

// The closest point of triangle T to p is the interior edge point q iff p - q does not point
// into T: (p - q) . u_T <= 0 with u_T T's in-plane inward normal of the edge (p - q is then
// normal to the edge, q being the closest point of the segment).
bool TriangleMeshWall::edge_is_local_min(std::uint32_t e, const Vec3& p, const Vec3& q) const {
  const Vec3 d = p - q;
  const double slack = 1e-9 * norm(d);
  for (std::uint32_t j = edge_tri_start_[e]; j < edge_tri_start_[e + 1]; ++j)
    if (dot(d, edge_tri_in_[j]) > slack) return false;
  return true;
}

// The closest point of triangle T to p is its corner v iff p - v makes an angle >= 90 degrees
// with both edges of T leaving v (Ericson 2005, the vertex Voronoi region).
bool TriangleMeshWall::vertex_is_local_min(std::uint32_t v, const Vec3& p) const {
  const Vec3 x = verts_[v], d = p - x;
  for (std::uint32_t j = vert_tri_start_[v]; j < vert_tri_start_[v + 1]; ++j) {
    const auto& tv = tri_v_[vert_tri_[j]];
    const int k = tv[0] == v ? 0 : tv[1] == v ? 1 : 2;
    const Vec3 ea = verts_[tv[(k + 1) % 3]] - x, eb = verts_[tv[(k + 2) % 3]] - x;
    const double sa = 1e-9 * norm(d) * norm(ea), sb = 1e-9 * norm(d) * norm(eb);
    if (dot(d, ea) > sa || dot(d, eb) > sb) return false;
  }
  return true;
}

// Grid range of the query box of p +- reach; false if it misses the grid or the centre's cell is
// provably farther than reach from every triangle.
bool TriangleMeshWall::query_box(const Vec3& p, double reach, std::array<int, 6>& box) const {
  auto cell_lo = [&](double x, double x0) {
    return static_cast<int>(std::floor((x - reach - x0) * inv_h_));
  };
  auto cell_hi = [&](double x, double x0) {
    return static_cast<int>(std::floor((x + reach - x0) * inv_h_));
  };
  box = {std::max(cell_lo(p.x, grid_lo_.x), 0), std::min(cell_hi(p.x, grid_lo_.x), nx_ - 1),
         std::max(cell_lo(p.y, grid_lo_.y), 0), std::min(cell_hi(p.y, grid_lo_.y), ny_ - 1),
         std::max(cell_lo(p.z, grid_lo_.z), 0), std::min(cell_hi(p.z, grid_lo_.z), nz_ - 1)};
  if (box[0] > box[1] || box[2] > box[3] || box[4] > box[5]) return false;
  // fast exit: the centre's cell is farther than reach from every triangle
  const int ci = static_cast<int>(std::floor((p.x - grid_lo_.x) * inv_h_));
  const int cj = static_cast<int>(std::floor((p.y - grid_lo_.y) * inv_h_));
  const int ck = static_cast<int>(std::floor((p.z - grid_lo_.z) * inv_h_));
  if (ci >= 0 && cj >= 0 && ck >= 0 && ci < nx_ && cj < ny_ && ck < nz_) {
    const int k_clear = cell_clear_[(static_cast<std::size_t>(ck) * ny_ + cj) * nx_ + ci];
    if (static_cast<double>(k_clear - 1) * info_.cell_size_m > reach) return false;
  }
  return true;
}

// Calls f(t) once for each triangle whose grid box meets the query box (in the lowest cell
// shared by both).
template <class F>
void TriangleMeshWall::for_each_in_box(const std::array<int, 6>& b, F&& f) const {
  for (int k = b[4]; k <= b[5]; ++k)
    for (int j = b[2]; j <= b[3]; ++j)
      for (int i = b[0]; i <= b[1]; ++i) {
        const std::size_t ci = (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
        for (std::uint32_t s = cell_start_[ci]; s < cell_start_[ci + 1]; ++s) {
          const std::uint32_t t = cell_tri_[s];
          const TriRec& tr = rec_[t];
          if (i != std::max(tr.lo[0], b[0]) || j != std::max(tr.lo[1], b[2]) ||
              k != std::max(tr.lo[2], b[4]))
            continue;
          f(t);
        }
      }
}

// The candidate of triangle t for a sphere at p (mesh frame) of radius radius_m, if any.
void TriangleMeshWall::visit(std::uint32_t t, const Vec3& p, double radius_m, double reach,
                             std::vector<Cand>& cands) const {
  const TriRec& tr = rec_[t];
  const std::uint32_t pid = tr.patch;
  const Patch& pa = patches_[pid];
  const double pd = dot(pa.normal, p) - pa.offset;
  if (std::abs(pd) > reach) return;
  {
    const double rr = tr.radius + reach;
    if (norm2(p - tr.centre) > rr * rr) return;
  }
  Vec3 q;
  double d2;
  const int region = closest(t, p, q, d2);
  if (d2 > reach * reach) return;
  auto add = [&](const WallHit& h, std::int32_t owner) {
    for (const Cand& c : cands)
      if (c.hit.feature_id == h.feature_id) return;
    cands.push_back({h, owner});
  };
  WallHit h;
  h.wall_velocity_m_per_s = vel_;
  if (region == kRegionFace) {
    // the patch plane, identical for every triangle of the patch
    h.feature_id = pid;
    h.normal = pd >= 0.0 ? pa.normal : -pa.normal;
    h.overlap_m = radius_m - std::abs(pd);
    h.point_m = p - pa.normal * pd;
    add(h, static_cast<std::int32_t>(pid));
  } else if (region < kRegionVert0) {
    const std::uint32_t e = tri_e_[t][region - kRegionEdge0];
    const Edge& ed = edges_[e];
    if (!ed.active) return;
    // canonical segment (v0 -> v1): the same numbers from either adjacent triangle
    const Vec3 a = verts_[ed.v0], ab = verts_[ed.v1] - a;
    const double s01 = dot(p - a, ab) / dot(ab, ab);
    if (!(s01 > 0.0 && s01 < 1.0)) return;  // an end point: the vertex's contact
    q = a + ab * s01;
    d2 = norm2(p - q);
    if (!edge_is_local_min(e, p, q)) return;
    const double d = std::sqrt(d2);
    h.feature_id = kEdgeFeature | e;
    h.normal = d > 0.0 ? (p - q) / d : pa.normal;
    h.overlap_m = radius_m - d;
    h.point_m = q;
    add(h, ed.owner_patch);
  } else {
    const std::uint32_t v = tri_v_[t][region - kRegionVert0];
    if (!vert_active_[v]) return;
    q = verts_[v];
    d2 = norm2(p - q);
    if (!vertex_is_local_min(v, p)) return;
    const double d = std::sqrt(d2);
    h.feature_id = kVertexFeature | v;
    h.normal = d > 0.0 ? (p - q) / d : pa.normal;
    h.overlap_m = radius_m - d;
    h.point_m = q;
    add(h, vert_owner_patch_[v]);
  }
}

// One contact per flat patch: among hits owned by one patch keep the deepest (a face hit is the
// deepest of its patch whenever it exists; ties go to the lower feature id). The hits come out
// in increasing feature id whatever order the triangles were visited in, so a cached query and a
// grid query give the same hits in the same order.
void TriangleMeshWall::reduce(std::vector<Cand>& cands, std::vector<WallHit>& out) const {
  for (std::size_t a = 1; a < cands.size(); ++a)  // insertion sort: usually 0-3 candidates
    for (std::size_t b = a; b > 0 && cands[b].hit.feature_id < cands[b - 1].hit.feature_id; --b)
      std::swap(cands[b], cands[b - 1]);
  for (std::size_t a = 0; a < cands.size(); ++a) {
    const Cand& ca = cands[a];
    bool keep = true;
    if (ca.owner_patch >= 0)
      for (std::size_t b = 0; b < cands.size() && keep; ++b) {
        if (b == a || cands[b].owner_patch != ca.owner_patch) continue;
        const double ob = cands[b].hit.overlap_m, oa = ca.hit.overlap_m;
        if (ob > oa || (ob == oa && b < a)) keep = false;
      }
    if (!keep) continue;
    WallHit h = ca.hit;
    h.point_m += offset_;
    out.push_back(h);
  }
}

void TriangleMeshWall::contacts(const Vec3& centre_m, double radius_m, double skin_m,
                                std::vector<WallHit>& out) const {
  const Vec3 p = centre_m - offset_;
  const double reach = radius_m + std::max(skin_m, 0.0);
  if (!(reach > 0.0) || !finite(p)) return;
  std::array<int, 6> box;
  if (!query_box(p, reach, box)) return;
  thread_local std::vector<Cand> cands;
  cands.clear();
  for_each_in_box(box, [&](std::uint32_t t) { visit(t, p, radius_m, reach, cands); });
  reduce(cands, out);
}

bool TriangleMeshWall::candidates(const Vec3& centre_m, double radius_m, double reach_skin_m,
                                  std::vector<std::uint32_t>& cand) const {
  const Vec3 p = centre_m - offset_;
  const double reach = radius_m + std::max(reach_skin_m, 0.0);
  if (!(reach > 0.0) || !finite(p)) return true;
  std::array<int, 6> box;
  if (!query_box(p, reach, box)) return true;
  const std::size_t n0 = cand.size();
  for_each_in_box(box, [&](std::uint32_t t) {
    // the tests of visit() with the larger reach: a triangle within radius + skin of any point
    // within (reach_skin - skin) of p passes them
    const TriRec& tr = rec_[t];
    const Patch& pa = patches_[tr.patch];
    if (std::abs(dot(pa.normal, p) - pa.offset) > reach) return;
    const double rr = tr.radius + reach;
    if (norm2(p - tr.centre) > rr * rr) return;
    Vec3 q;
    double d2;
    closest(t, p, q, d2);
    if (d2 <= reach * reach) cand.push_back(t);
  });
  std::sort(cand.begin() + static_cast<std::ptrdiff_t>(n0), cand.end());
  return true;
}

void TriangleMeshWall::contacts_cached(const Vec3& centre_m, double radius_m, double skin_m,
                                       const std::uint32_t* cand, std::size_t n_cand,
                                       std::vector<WallHit>& out) const {
  const Vec3 p = centre_m - offset_;
  const double reach = radius_m + std::max(skin_m, 0.0);
  if (!(reach > 0.0) || !finite(p) || n_cand == 0) return;
  thread_local std::vector<Cand> cands;
  cands.clear();
  for (std::size_t k = 0; k < n_cand; ++k) visit(cand[k], p, radius_m, reach, cands);
  reduce(cands, out);
}

double TriangleMeshWall::candidates_distance_bound(const Vec3& centre_m, const std::uint32_t* cand,
                                                   std::size_t n_cand) const {
  const Vec3 p = centre_m - offset_;
  if (!finite(p)) return -std::numeric_limits<double>::infinity();
  double b = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n_cand; ++k) {
    const Patch& pa = patches_[rec_[cand[k]].patch];
    b = std::min(b, std::abs(dot(pa.normal, p) - pa.offset) - pa.dev);
  }
  return b;
}

void TriangleMeshWall::advance(double t_s, double dt_s) {
  time_s_ = t_s + dt_s;
  offset_ = offset0_ + vel_ * (time_s_ - t0_s_);
}

void TriangleMeshWall::set_velocity(const Vec3& v_m_per_s) {
  offset0_ = offset_;
  t0_s_ = time_s_;
  vel_ = v_m_per_s;
}

TriangleList TriangleMeshWall::triangles() const {
  TriangleList out;
  out.reserve(tri_v_.size());
  for (const auto& tv : tri_v_)
    out.push_back({verts_[tv[0]] + offset_, verts_[tv[1]] + offset_, verts_[tv[2]] + offset_});
  return out;
}

}  // namespace fj::granular::mesh
