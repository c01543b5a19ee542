// focusjet analysis: reading the datasets focusjet's H5Writer writes (2-D row-major arrays of
// doubles or int64, root attributes). Errors name the file and the dataset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fj::analysis {

struct H5Array {
  std::vector<double> data;  ///< row-major
  std::size_t rows = 0, cols = 1;
  double at(std::size_t i, std::size_t j) const { return data[i * cols + j]; }
};

/// Reads `dataset` (converted to double). Throws std::runtime_error naming file and dataset.
H5Array h5_read(const std::filesystem::path& file, const std::string& dataset);
/// Reads a double attribute of the root group. Throws std::runtime_error when it is missing.
double h5_attribute(const std::filesystem::path& file, const std::string& name);

}  // namespace fj::analysis
