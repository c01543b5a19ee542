// focusjet analysis: HDF5 reading (see h5read.hpp).
#include "analysis/h5read.hpp"

#include <hdf5.h>

#include <stdexcept>

namespace fj::analysis {

namespace {
struct Closer {
  hid_t id;
  herr_t (*f)(hid_t);
  ~Closer() {
    if (id >= 0) f(id);
  }
};
std::runtime_error err(const std::filesystem::path& file, const std::string& what) {
  return std::runtime_error(file.string() + ": " + what);
}
}  // namespace

H5Array h5_read(const std::filesystem::path& file, const std::string& dataset) {
  if (!std::filesystem::exists(file)) throw err(file, "no such file");
  H5E_auto2_t old_func = nullptr;
  void* old_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by the throw below
  struct Restore {
    H5E_auto2_t f;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{old_func, old_data};
  Closer fid{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (fid.id < 0) throw err(file, "not an HDF5 file");
  Closer did{H5Dopen2(fid.id, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (did.id < 0) throw err(file, "no dataset " + dataset);
  Closer sid{H5Dget_space(did.id), H5Sclose};
  const int nd = H5Sget_simple_extent_ndims(sid.id);
  if (nd < 1 || nd > 2) throw err(file, dataset + ": expected a 1-D or 2-D dataset");
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(sid.id, dims, nullptr);
  H5Array a;
  a.rows = dims[0];
  a.cols = nd == 2 ? dims[1] : 1;
  a.data.resize(a.rows * a.cols);
  if (!a.data.empty() &&
      H5Dread(did.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.data.data()) < 0)
    throw err(file, dataset + ": read failed");
  return a;
}

double h5_attribute(const std::filesystem::path& file, const std::string& name) {
  H5E_auto2_t old_func = nullptr;
  void* old_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  struct Restore {
    H5E_auto2_t f;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{old_func, old_data};
  Closer fid{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (fid.id < 0) throw err(file, "cannot open as HDF5");
  Closer aid{H5Aopen_by_name(fid.id, "/", name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (aid.id < 0) throw err(file, "no attribute " + name);
  double v = 0;
  if (H5Aread(aid.id, H5T_NATIVE_DOUBLE, &v) < 0)
    throw err(file, "attribute " + name + ": read failed");
  return v;
}

}  // namespace fj::analysis
