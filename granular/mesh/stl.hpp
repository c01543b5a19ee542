// focusjet granular/mesh: STL reading and writing (ASCII and binary).
//
// Format: the de-facto STL specification (3D Systems, "StereoLithography Interface
// Specification", 1989): ASCII `solid / facet normal / outer loop / vertex x3 / endloop /
// endfacet / endsolid`, or binary: 80-byte header, uint32 triangle count, 50 bytes per triangle
// (normal, 3 vertices as little-endian float32, uint16 attribute). A file is binary when its size
// is exactly 84 + 50 n for the count n in its header (some binary files start with "solid" too);
// otherwise it must be ASCII. Facet normals in the file are ignored (recomputed from the corners).
#pragma once

#include <stdexcept>
#include <string>

#include "granular/mesh/triangle_mesh_wall.hpp"

namespace fj::granular::mesh {

/// Thrown for unreadable or malformed STL files; the message names the file (and line).
class StlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads an STL file (ASCII or binary), multiplying every coordinate by scale (e.g. 1e-3 for a
/// file in mm) [m per file unit]. Throws StlError naming the file for a missing file, a truncated
/// or malformed file, a non-finite coordinate, or a file without any triangle.
TriangleList read_stl(const std::string& path, double scale = 1.0);

/// Writes triangles as ASCII STL (17 significant digits: reads back bitwise) or binary STL
/// (float32). Atomic (temporary file + rename). Throws StlError on I/O failure.
void write_stl_ascii(const std::string& path, const TriangleList& tris,
                     const std::string& solid_name = "focusjet");
void write_stl_binary(const std::string& path, const TriangleList& tris);

}  // namespace fj::granular::mesh
