// focusjet granular/mesh: triangulated geometry of the test tube (after the LIGGGHTS baseline
// generator gen_geometry.py, which made its meshes/tube.stl,
// bottom.stl and cap.stl of the granular-focused-jet scene of Kobayashi, Pradipto & Tagawa).
//
// Polygon convention: the tube is an n-gon CIRCUMSCRIBED about the circle of radius R (every face
// is tangent to it: face distance R, vertex distance R / cos(pi/n)), the first face centred at
// angle 0, so a sphere inside never sees the wall closer than R; its wall lies up to the sagitta
// R (1/cos(pi/n) - 1) further out at the vertical edges. Disks and hemispheres put their vertices
// on the nominal circle/sphere (inscribed), as the generator does.
#pragma once

#include "granular/mesh/triangle_mesh_wall.hpp"

namespace fj::granular::mesh {

/// Open cylindrical tube about the z axis: faces tangent to inner_radius_m, z in [z_lo_m, z_hi_m],
/// n_segments around, n_z rows of two triangles each (tube.stl: 64 segments, 72 rows).
TriangleList tube(double inner_radius_m, double z_lo_m, double z_hi_m, int n_segments, int n_z);

/// Flat disk in the plane z = z_m (normal +z), vertices of its rim on the circle of
/// rim_radius_m, rim at angles (i + 1/2) 2 pi / n (matching tube()), n_rings annular rings (a fan
/// in the centre ring). bottom.stl is disk(R / cos(pi/64) * 1.02, 0, 64, 4).
TriangleList disk(double rim_radius_m, double z_m, int n_segments, int n_rings);

/// Flat rectangle corner + a e1 + b e2 with a, b in [0, 1] [m], split into n1 x n2 quads of two
/// triangles; `alternate` flips the diagonal of every other quad (a less regular split).
TriangleList rectangle(const Vec3& corner_m, const Vec3& e1_m, const Vec3& e2_m, int n1, int n2,
                       bool alternate = false);

/// Closed axis-aligned box [lo, hi], each face a rectangle of n x n quads.
TriangleList box(const Vec3& lo_m, const Vec3& hi_m, int n);

/// Hemisphere of radius_m about centre_m, pole down (pole at centre - radius e_z, equator at the
/// centre's height) or up; n_segments around, n_lat latitude bands (a fan at the pole). Vertices
/// on the sphere. cap.stl is hemisphere({0,0,0.98 R}, 0.98 R, 64, 16, true).
TriangleList hemisphere(const Vec3& centre_m, double radius_m, int n_segments, int n_lat,
                        bool pole_down);

/// Round (hemispherical) tube bottom: the lower hemisphere that closes tube(R, z_joint, ...) at
/// z = z_joint_m, its pole at z_joint_m - R. Equator vertices lie on the tube's polygon corners
/// (radius R / cos(pi/n), angles (i + 1/2) 2 pi / n) so the two meshes join without a gap.
TriangleList round_bottom(double inner_radius_m, double z_joint_m, int n_segments, int n_lat);

/// Hemispherical cap (the crater former of the paper's concave-surface runs): pole down at
/// pole_m, radius_m; cap.stl is cap({0,0,0}, 0.98 R, 64, 16).
TriangleList hemispherical_cap(const Vec3& pole_m, double radius_m, int n_segments, int n_lat);

/// Concatenation helper.
TriangleList join(const TriangleList& a, const TriangleList& b);
/// Translation helper.
TriangleList translated(const TriangleList& t, const Vec3& by_m);

}  // namespace fj::granular::mesh
