// Test support: the optional LIGGGHTS baseline of the granular scene (meshes/*.stl and
// data/settled_N*.data.gz), an input of the `anchor` tests only, given by the environment
// variable FOCUSJET_DEM_BASELINE. Never part of the repository or of the default suite.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace fj::test {

/// The folder FOCUSJET_DEM_BASELINE names, if it holds every file of `needs` (relative paths);
/// otherwise the calling test fails, saying what to set, and the path returned is empty.
inline std::filesystem::path dem_baseline(const std::vector<std::string>& needs) {
  const char* v = std::getenv("FOCUSJET_DEM_BASELINE");
  if (v == nullptr || *v == '\0') {
    ADD_FAILURE() << "this optional comparison needs the LIGGGHTS baseline: set "
                     "FOCUSJET_DEM_BASELINE=/path/to/dem-baseline (the folder with meshes/ and "
                     "data/settled_N*.data.gz)";
    return {};
  }
  const std::filesystem::path dir(v);
  for (const auto& f : needs)
    if (!std::filesystem::exists(dir / f)) {
      ADD_FAILURE() << "FOCUSJET_DEM_BASELINE=" << dir.string() << " has no " << f;
      return {};
    }
  return dir;
}

}  // namespace fj::test
