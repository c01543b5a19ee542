// STL import/export: ASCII round trip is bitwise, binary round trip is float32-exact, scale
// factor applies, and malformed files are refused with a message naming the file (and line).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "granular/mesh/builders.hpp"
#include "granular/mesh/stl.hpp"

namespace fj::granular::mesh {
namespace {

std::filesystem::path scratch() {
  const auto d = std::filesystem::path(FOCUSJET_BINARY_DIR) / "test-scratch" / "granular_mesh";
  std::filesystem::create_directories(d);
  return d;
}

void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}

TEST(MeshStl, AsciiRoundTripIsBitwise) {
  const TriangleList t =
      join(tube(4.5e-4, 0, 1e-3, 17, 3), hemispherical_cap({0, 0, 0}, 4e-4, 9, 4));
  const auto f = scratch() / "rt.stl";
  write_stl_ascii(f.string(), t, "rt");
  const TriangleList r = read_stl(f.string());
  ASSERT_EQ(r.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(r[i][c].x, t[i][c].x);
      EXPECT_EQ(r[i][c].y, t[i][c].y);
      EXPECT_EQ(r[i][c].z, t[i][c].z);
    }
  // scale: a file in mm read as metres
  const TriangleList mm = read_stl(f.string(), 1e-3);
  EXPECT_DOUBLE_EQ(mm[5][1].x, 1e-3 * t[5][1].x);
}

TEST(MeshStl, BinaryRoundTripIsFloat32Exact) {
  const TriangleList t = box({-1, -2, 0}, {3, 1, 2.5}, 2);
  const auto f = scratch() / "rt_bin.stl";
  write_stl_binary(f.string(), t);
  EXPECT_EQ(std::filesystem::file_size(f), 84u + 50u * t.size());
  const TriangleList r = read_stl(f.string(), 2.0);
  ASSERT_EQ(r.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(r[i][c].y, 2.0 * static_cast<double>(static_cast<float>(t[i][c].y)));
}

TEST(MeshStl, BinaryFileStartingWithSolidIsReadAsBinary) {
  const TriangleList t = box({0, 0, 0}, {1, 1, 1}, 1);
  const auto f = scratch() / "solid_bin.stl";
  write_stl_binary(f.string(), t);
  std::fstream fs(f, std::ios::in | std::ios::out | std::ios::binary);
  fs.write("solid fake header", 17);
  fs.close();
  EXPECT_EQ(read_stl(f.string()).size(), t.size());
}

void expect_refused(const std::string& name, const std::string& content, const std::string& what) {
  const auto f = scratch() / name;
  write_text(f, content);
  try {
    (void)read_stl(f.string());
    FAIL() << "accepted " << name;
  } catch (const StlError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(MeshStl, BadFilesAreRefusedWithAMessageNamingTheFile) {
  const std::string good_facet =
      "facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 1 0\n endloop\n"
      "endfacet\n";
  expect_refused("empty.stl", "", "empty file");
  expect_refused("garbage.stl", std::string(200, 'x'), "neither ASCII STL");
  expect_refused("short.stl", "hello", "too short");
  expect_refused("noend.stl", "solid a\n" + good_facet, "missing 'endsolid'");
  expect_refused("badvertex.stl",
                 "solid a\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 zz\n",
                 "line 5: expected a number, got 'zz'");
  expect_refused("twovert.stl",
                 "solid a\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n"
                 " endloop\nendfacet\nendsolid a\n",
                 "line 6: expected 'vertex', got 'endloop'");
  expect_refused("nan.stl", "solid a\nfacet normal 0 0 1\n outer loop\n vertex 0 0 nan\n",
                 "non-finite coordinate");
  expect_refused("nofacets.stl", "solid a\nendsolid a\n", "no triangles");
  // binary whose size disagrees with its count
  std::string bin(84 + 50 * 2 - 7, '\0');
  bin[80] = 2;
  expect_refused("truncated_bin.stl", bin, "header announces 2 triangles");
  try {
    (void)read_stl((scratch() / "does_not_exist.stl").string());
    FAIL();
  } catch (const StlError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.stl': cannot open"), std::string::npos);
  }
  EXPECT_THROW((void)read_stl((scratch() / "empty.stl").string(), -1.0), StlError);
}

TEST(MeshStl, MeshOfOnlyDegenerateTrianglesIsRefused) {
  TriangleList t{{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{2, 0, 0}}};
  EXPECT_THROW(TriangleMeshWall{t}, std::invalid_argument);
  TriangleList n{
      {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, std::numeric_limits<double>::quiet_NaN(), 0}}};
  EXPECT_THROW(TriangleMeshWall{n}, std::invalid_argument);
}

}  // namespace
}  // namespace fj::granular::mesh
