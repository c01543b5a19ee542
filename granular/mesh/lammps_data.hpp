// focusjet granular/mesh: reader of LAMMPS/LIGGGHTS data files of spheres, to start a DEM run from
// a settled packing (the LIGGGHTS baseline's data/settled_N*.data.gz).
//
// Format: LAMMPS `read_data` (https://docs.lammps.org/read_data.html), atom_style granular
// (LIGGGHTS) = sphere (LAMMPS): a title line, header lines ("N atoms", "n atom types",
// "xlo xhi", "ylo yhi", "zlo zhi"), then sections "Atoms" with lines
// `id type diameter density x y z [ix iy iz]` and optionally "Velocities" with
// `id vx vy vz [wx wy wz]`. '#' starts a comment. Gzip-compressed files are read through zlib
// (any file is read transparently; a ".gz" name is not required).
// Units are those of the file; the baseline decks use LAMMPS `units si` (m, kg/m3, m/s, rad/s).
// A LAMMPS "density" of a sphere is its mass density (diameter > 0).
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "granular/vec3.hpp"

namespace fj::granular::mesh {

/// A data file that cannot be read (missing, corrupt gzip, bad header): bad input (exit 2).
class DataFileError : public CaseError {
 public:
  using CaseError::CaseError;
};

/// A packing as plain arrays, in the order of the file's Atoms section [SI when the file is SI].
struct Packing {
  std::string title;
  int n_atom_types = 0;
  Vec3 box_lo_m, box_hi_m;
  std::vector<std::int64_t> id;
  std::vector<int> type;
  std::vector<double> diameter_m;
  std::vector<double> density_kg_per_m3;
  std::vector<Vec3> position_m;
  std::vector<std::array<int, 3>> image;  ///< periodic image flags (0 0 0 if absent)
  std::vector<Vec3> velocity_m_per_s;     ///< zero if the file has no Velocities section
  std::vector<Vec3> omega_rad_per_s;      ///< zero if absent
  bool has_velocities = false;
  std::size_t size() const { return id.size(); }
};

/// Reads a LAMMPS data file (plain or gzip). Throws DataFileError naming the file and line for a
/// missing file, a count that does not match the header, a duplicate or unknown atom id in
/// Velocities, a non-finite or non-positive diameter/density, or an unsupported section.
Packing read_lammps_data(const std::string& path);

}  // namespace fj::granular::mesh
