// LAMMPS data reader: a small hand-written file (plain and gzip) read back exactly; bad files
// refused with file and line. The LIGGGHTS baseline's settled packing, read whole and checked
// against its own physics, is the optional `anchor` test (mesh_anchor_test.cpp).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "granular/mesh/lammps_data.hpp"

namespace fj::granular::mesh {
namespace {

std::filesystem::path scratch() {
  const auto d = std::filesystem::path(FOCUSJET_BINARY_DIR) / "test-scratch" / "granular_mesh";
  std::filesystem::create_directories(d);
  return d;
}

const char* kSmall =
    "LAMMPS data file via write_data, test\n\n"
    "3 atoms\n1 atom types\n\n"
    "-1.0e-3 1.0e-3 xlo xhi\n-2e-3 2e-3 ylo yhi\n0 5e-3 zlo zhi\n\n"
    "Atoms # granular\n\n"
    "7 1 4.5e-05 2500 1.5e-4 -2.5e-4 2.25e-5 0 0 0\n"
    "3 1 4.6e-05 2400.5 0 0 1e-4 0 1 0\n"
    "12 1 4.4e-05 2500 -1e-4 1e-4 2e-4 0 0 0\n\n"
    "Velocities\n\n"
    "12 0 0 -1.5 0 0 3\n"
    "7 1e-3 2e-3 3e-3 4 5 6\n"
    "3 0 0 0 0 0 0\n";

void check_small(const Packing& p) {
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.n_atom_types, 1);
  EXPECT_EQ(p.box_lo_m.y, -2e-3);
  EXPECT_EQ(p.box_hi_m.z, 5e-3);
  EXPECT_EQ(p.id[0], 7);
  EXPECT_EQ(p.id[1], 3);
  EXPECT_EQ(p.diameter_m[1], 4.6e-05);
  EXPECT_EQ(p.density_kg_per_m3[1], 2400.5);
  EXPECT_EQ(p.position_m[0].y, -2.5e-4);
  EXPECT_EQ(p.image[1][1], 1);
  ASSERT_TRUE(p.has_velocities);
  EXPECT_EQ(p.velocity_m_per_s[0].z, 3e-3);  // id 7, matched by id not by line
  EXPECT_EQ(p.omega_rad_per_s[0].x, 4.0);
  EXPECT_EQ(p.velocity_m_per_s[2].z, -1.5);  // id 12
  EXPECT_EQ(p.omega_rad_per_s[2].z, 3.0);
}

TEST(MeshLammpsData, SmallFilePlainAndGzip) {
  const auto f = scratch() / "small.data";
  std::ofstream(f) << kSmall;
  check_small(read_lammps_data(f.string()));
  const auto g = scratch() / "small.data.gz";
  gzFile z = gzopen(g.string().c_str(), "wb");
  ASSERT_NE(z, nullptr);
  gzputs(z, kSmall);
  gzclose(z);
  check_small(read_lammps_data(g.string()));
}

void expect_refused(const std::string& name, const std::string& content, const std::string& what) {
  const auto f = scratch() / name;
  std::ofstream(f) << content;
  try {
    (void)read_lammps_data(f.string());
    FAIL() << "accepted " << name;
  } catch (const DataFileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(MeshLammpsData, BadFilesAreRefused) {
  std::string s = kSmall;
  expect_refused("count.data", std::string(s).replace(s.find("3 atoms"), 7, "4 atoms"),
                 "Atoms section has 3 lines, header says 4");
  expect_refused("unknown_id.data", std::string(s).replace(s.find("12 0 0 -1.5"), 2, "99"),
                 "velocity of unknown atom id 99");
  expect_refused("columns.data", std::string(s).replace(s.find(" 0 1 0\n"), 6, " 0 1"),
                 "Atoms line needs 7 or 10 columns");
  expect_refused("diam.data", std::string(s).replace(s.find("4.6e-05"), 7, "0.0e+00"),
                 "diameter must be > 0");
  expect_refused("bonds.data", s + "\nBonds\n\n1 1 7 3\n", "unsupported section 'Bonds'");
  expect_refused("nobox.data", "title\n\n3 atoms\n\nAtoms\n\n", "missing box bounds");
  EXPECT_THROW((void)read_lammps_data((scratch() / "nope.data.gz").string()), DataFileError);
}

}  // namespace
}  // namespace fj::granular::mesh
