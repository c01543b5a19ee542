// focusjet: run-directory output (see output.hpp).
#include "common/output.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace fj {

fs::path temporary_name(const fs::path& final_path) {
  // (built with append: GCC 12 reports a false -Wrestrict on "." + std::string)
  std::string name(".");
  name.append(final_path.filename().string()).append(".tmp.").append(std::to_string(::getpid()));
  return final_path.parent_path() / name;
}

namespace {
[[noreturn]] void throw_write_error(const fs::path& path, const char* what, int err) {
  throw OutputError("cannot write " + path.string() + ": " + what + ": " + std::strerror(err));
}

/// Writes `n` bytes to `fd` (retrying short writes); throws OutputError naming `path` and errno.
void write_all(int fd, const char* data, std::size_t n, const fs::path& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw_write_error(path, "write", w < 0 ? errno : ENOSPC);
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

/// An output stream buffer over a file descriptor (1 MiB buffer, write_all): a producer streams
/// into the file without a copy of the whole content in memory. A failed write throws
/// OutputError (through the stream, which rethrows it: exceptions set on badbit).
class FdStreamBuf : public std::streambuf {
 public:
  FdStreamBuf(int fd, const fs::path& path) : fd_(fd), path_(path), buf_(1u << 20) {
    setp(buf_.data(), buf_.data() + buf_.size());
  }
  void flush_buffer() {
    write_all(fd_, pbase(), static_cast<std::size_t>(pptr() - pbase()), path_);
    setp(buf_.data(), buf_.data() + buf_.size());
  }

 protected:
  int_type overflow(int_type c) override {
    flush_buffer();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n >= static_cast<std::streamsize>(buf_.size())) {  // large arrays: straight to the file
      flush_buffer();
      write_all(fd_, s, static_cast<std::size_t>(n), path_);
      return n;
    }
    return std::streambuf::xsputn(s, n);
  }
  int sync() override {
    flush_buffer();
    return 0;
  }

 private:
  int fd_;
  fs::path path_;
  std::vector<char> buf_;
};

/// fsync, close and rename of a finished temporary file (flushed to disk before the rename, so
/// a power cut cannot leave an empty final file); on failure the temporary is removed.
void commit_temporary(int fd, const fs::path& tmp, const fs::path& path) {
  const char* what = nullptr;
  int err = 0;
  if (::fsync(fd) != 0 && errno != EINVAL) what = "fsync", err = errno;
  if (::close(fd) != 0 && !what) what = "close", err = errno;
  if (!what && ::rename(tmp.c_str(), path.c_str()) != 0) what = "rename", err = errno;
  if (what) {
    ::unlink(tmp.c_str());
    throw_write_error(path, what, err);
  }
}
}  // namespace

void atomic_write(const fs::path& path, const std::string& content) {
  const fs::path tmp = temporary_name(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_write_error(path, "open", errno);
  try {
    write_all(fd, content.data(), content.size(), path);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  commit_temporary(fd, tmp, path);
}

void atomic_write(const fs::path& path, const std::function<void(std::ostream&)>& produce) {
  // streamed into the temporary file (a checkpoint holds hundreds of MB: no copy in memory); a
  // throwing producer or a failed write removes it and leaves no file at all
  const fs::path tmp = temporary_name(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_write_error(path, "open", errno);
  try {
    FdStreamBuf buf(fd, path);
    std::ostream os(&buf);
    os.exceptions(std::ios::badbit);
    produce(os);
    buf.flush_buffer();
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  commit_temporary(fd, tmp, path);
}

// ------------------------------------------------------------------------------------------- Log
void Log::open(const fs::path& file, bool quiet) {
  quiet_ = quiet;
  path_ = file;
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw OutputError("cannot open log file " + file.string() + ": " + std::strerror(errno));
}

Log::~Log() {
  if (fd_ >= 0) ::close(fd_);
}

void Log::to_file(const std::string& text) {
  if (fd_ < 0) return;
  try {
    write_all(fd_, text.data(), text.size(), path_);
  } catch (const OutputError& e) {  // said once; the run goes on and reports its own outputs
    std::cerr << "warning: " << e.what() << "; the log goes on stdout/stderr only\n";
    ::close(fd_);
    fd_ = -1;
  }
}

void Log::info(const std::string& line) {
  to_file(line + "\n");
  if (!quiet_) std::cout << line << "\n" << std::flush;
}

void Log::warn(const std::string& line) {
  to_file("warning: " + line + "\n");
  std::cerr << "warning: " << line << "\n" << std::flush;
}

void Log::status(const std::string& line) {
  info(line);
}

// ---------------------------------------------------------------------------------------- Timers
Timers::Timers() : start_(std::chrono::steady_clock::now()) {}

std::size_t Timers::slot(const std::string& section) {
  auto it = index_.find(section);
  if (it != index_.end()) return it->second;
  index_[section] = order_.size();
  order_.emplace_back(section, 0.0);
  parent_[section] = open_.empty() || open_.back() == section ? "" : open_.back();
  return order_.size() - 1;
}

void Timers::add(const std::string& section, double seconds) {
  order_[slot(section)].second += seconds;
  ++calls_[section];
  const std::string here = open_.empty() ? "" : open_.back();
  if (here != section && here != parent_.at(section)) mixed_.insert(section);
}

void Timers::enter(const std::string& section) {
  slot(section);
  open_.push_back(section);
}

void Timers::leave() {
  if (!open_.empty()) open_.pop_back();
}

std::string Timers::parent(const std::string& section) const {
  auto it = parent_.find(section);
  return it == parent_.end() ? "" : it->second;
}

double Timers::total_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Timers::rows(std::ostream& os, const std::string& parent, int depth, double total) const {
  for (const auto& [n, s] : order_) {
    if (parent_.at(n) != parent || mixed_.count(n)) continue;
    const auto c = calls_.find(n);
    os << std::left << std::setw(28) << (std::string(2 * depth, ' ') + n) << std::right
       << std::setw(12) << std::fixed << std::setprecision(4) << s << std::setw(9)
       << std::setprecision(1) << 100.0 * s / total << std::setw(10)
       << (c == calls_.end() ? 0 : c->second) << "\n";
    rows(os, n, depth + 1, total);
  }
}

std::string Timers::table() const {
  const double total = std::max(total_s(), 1e-12);
  double top = 0;  // the top-level sections; a child's time is inside its parent's
  for (const auto& [n, s] : order_)
    if (parent_.at(n).empty() && !mixed_.count(n)) top += s;
  std::ostringstream os;
  os << "Timing breakdown (wall seconds; an indented section is part of the one above it)\n";
  os << std::left << std::setw(28) << "section" << std::right << std::setw(12) << "seconds"
     << std::setw(9) << "%" << std::setw(10) << "calls"
     << "\n";
  rows(os, "", 0, total);
  if (!mixed_.empty()) {  // timed inside different sections: part of the rows above
    os << "(within several of the sections above)\n";
    for (const auto& [n, s] : order_)
      if (mixed_.count(n)) {
        const auto c = calls_.find(n);
        os << std::left << std::setw(28) << ("  " + n) << std::right << std::setw(12) << std::fixed
           << std::setprecision(4) << s << std::setw(9) << std::setprecision(1) << 100.0 * s / total
           << std::setw(10) << (c == calls_.end() ? 0 : c->second) << "\n";
        rows(os, n, 2, total);
      }
  }
  os << std::left << std::setw(28) << "other" << std::right << std::setw(12) << std::fixed
     << std::setprecision(4) << std::max(0.0, total - top) << std::setw(9) << std::setprecision(1)
     << 100.0 * std::max(0.0, total - top) / total << std::setw(10) << 0 << "\n";
  os << std::left << std::setw(28) << "total" << std::right << std::setw(12) << std::fixed
     << std::setprecision(4) << total << "\n";
  return os.str();
}

// -------------------------------------------------------------------------------------- Progress
Progress::Progress(Log& log, std::string label, double t_end_s, std::int64_t n_steps,
                   double interval_s)
    : log_(log),
      label_(std::move(label)),
      t_end_(t_end_s),
      n_steps_(n_steps),
      interval_(interval_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

std::string Progress::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  std::ostringstream os;
  const long long r = std::llround(s);
  if (r >= 3600)
    os << r / 3600 << "h" << std::setw(2) << std::setfill('0') << (r % 3600) / 60 << "m";
  else if (r >= 60)
    os << r / 60 << "m" << std::setw(2) << std::setfill('0') << r % 60 << "s";
  else
    os << std::fixed << std::setprecision(1) << s << "s";
  return os.str();
}

std::string Progress::line(std::int64_t step, double t_s) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double frac = 0;
  if (t_end_ > 0)
    frac = t_s / t_end_;
  else if (n_steps_ > 0)
    frac = static_cast<double>(step) / static_cast<double>(n_steps_);
  frac = std::min(std::max(frac, 0.0), 1.0);
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : NAN;
  std::ostringstream os;
  os << "[" << label_ << "] step " << step;
  if (n_steps_ > 0) os << "/" << n_steps_;
  os << "  t = " << std::scientific << std::setprecision(3) << t_s << " s  " << std::fixed
     << std::setprecision(1) << 100 * frac << " %  elapsed " << format_duration(elapsed) << "  ETA "
     << format_duration(eta);
  return os.str();
}

void Progress::update(std::int64_t step, double t_s) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  if (!log_.quiet()) log_.status(line(step, t_s));
}

void Progress::finish(std::int64_t step, double t_s) {
  if (!log_.quiet()) log_.status(line(step, t_s) + "  done");
}

// --------------------------------------------------------------------------------------- Summary
void Summary::set(const std::string& key, double value) {
  if (std::isfinite(value)) {
    j_[key] = value;
  } else {
    j_[key] = nullptr;
    j_["non_finite_keys"].push_back(key);
  }
}
void Summary::set(const std::string& key, std::int64_t value) {
  j_[key] = value;
}
void Summary::set(const std::string& key, bool value) {
  j_[key] = value;
}
void Summary::set(const std::string& key, const std::string& value) {
  j_[key] = value;
}
void Summary::set(const std::string& key, const std::vector<std::string>& values) {
  j_[key] = values;
}
void Summary::write(const fs::path& path) const {
  atomic_write(path, j_.dump(2) + "\n");
}

// -------------------------------------------------------------------------------------- H5Writer
H5Writer::H5Writer(const fs::path& final_path)
    : final_(final_path), tmp_(temporary_name(final_path)) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // Built in memory (the core driver without a backing store) and written by commit() through
  // atomic_write: a full disk is an OutputError naming the file, never a failing H5Fclose.
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_core(fapl, 1 << 20, 0);
  file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (file_ < 0) throw std::runtime_error("cannot create HDF5 file " + final_.string());
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(file_);  // in memory: nothing reaches the disk
}

void H5Writer::ensure_groups(const std::string& dataset) {
  std::size_t pos = 1;
  while ((pos = dataset.find('/', pos)) != std::string::npos) {
    const std::string g = dataset.substr(0, pos);
    if (H5Lexists(file_, g.c_str(), H5P_DEFAULT) <= 0) {
      hid_t gid = H5Gcreate2(file_, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (gid < 0) throw std::runtime_error("HDF5: cannot create group " + g);
      H5Gclose(gid);
    }
    ++pos;
  }
}

namespace {
template <class T>
void h5_write(long long file, const std::string& name, const std::vector<T>& data, std::size_t cols,
              hid_t type) {
  if (cols == 0 || data.size() % cols != 0)
    throw std::runtime_error("HDF5: dataset " + name + " size not a multiple of its columns");
  const hsize_t dims[2] = {data.size() / cols, cols};
  const int rank = cols == 1 ? 1 : 2;
  hid_t space = H5Screate_simple(rank, dims, nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (data.size() > 4096) {
    hsize_t chunk[2] = {std::min<hsize_t>(dims[0], std::max<hsize_t>(1, 65536 / cols)), cols};
    H5Pset_chunk(dcpl, rank, chunk);
    H5Pset_deflate(dcpl, 4);
  }
  hid_t ds = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  herr_t st = ds < 0 ? -1 : H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  if (ds >= 0) H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  if (st < 0) throw std::runtime_error("HDF5: cannot write dataset " + name);
}
}  // namespace

void H5Writer::write(const std::string& dataset, const std::vector<double>& data,
                     std::size_t cols) {
  ensure_groups(dataset);
  h5_write(file_, dataset, data, cols, H5T_NATIVE_DOUBLE);
}

void H5Writer::write(const std::string& dataset, const std::vector<std::int64_t>& data,
                     std::size_t cols) {
  ensure_groups(dataset);
  h5_write(file_, dataset, data, cols, H5T_NATIVE_INT64);
}

void H5Writer::attribute(const std::string& name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(file_, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
    H5Aclose(a);
  }
  H5Sclose(space);
}

void H5Writer::commit() {
  if (committed_) return;
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
    throw std::runtime_error("HDF5: cannot flush " + final_.string());
  const ssize_t n = H5Fget_file_image(file_, nullptr, 0);
  if (n < 0) throw std::runtime_error("HDF5: cannot take the image of " + final_.string());
  std::string image(static_cast<std::size_t>(n), '\0');
  if (H5Fget_file_image(file_, image.data(), image.size()) != n)
    throw std::runtime_error("HDF5: cannot take the image of " + final_.string());
  H5Fclose(file_);
  file_ = -1;
  atomic_write(final_, image);
  committed_ = true;
}

// ------------------------------------------------------------------------------------- XdmfIndex
void XdmfIndex::write(const fs::path& path) const {
  atomic_write(path, [&](std::ostream& os) {
    os << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
    if (temporal)
      os << "  <Grid Name=\"series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& g : grids_) {
      os << "   <Grid Name=\"" << g.name << "\" GridType=\"Uniform\">\n";
      if (temporal) os << "    <Time Value=\"" << std::setprecision(12) << g.time << "\"/>\n";
      if (g.topology == "Polyvertex") {
        os << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << g.n_points
           << "\"/>\n";
      } else {
        os << "    <Topology TopologyType=\"" << g.topology << "\" NumberOfElements=\"" << g.n_cells
           << "\">\n     <DataItem Dimensions=\"" << g.n_cells << " " << g.nodes_per_cell
           << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << g.topology_h5
           << "</DataItem>\n    </Topology>\n";
      }
      os << "    <Geometry GeometryType=\"" << (g.dim == 2 ? "XY" : "XYZ") << "\">\n"
         << "     <DataItem Dimensions=\"" << g.n_points << " " << g.dim
         << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << g.geometry_h5
         << "</DataItem>\n    </Geometry>\n";
      for (const auto& a : g.attributes) {
        os << "    <Attribute Name=\"" << a.name << "\" AttributeType=\""
           << (a.cols == 1 ? "Scalar" : "Vector") << "\" Center=\"" << (a.cell ? "Cell" : "Node")
           << "\">\n     <DataItem Dimensions=\"" << a.rows;
        if (a.cols > 1) os << " " << a.cols;
        os << "\" NumberType=\"" << (a.integer ? "Int" : "Float")
           << "\" Precision=\"8\" Format=\"HDF\">" << a.h5path << "</DataItem>\n    </Attribute>\n";
      }
      os << "   </Grid>\n";
    }
    if (temporal) os << "  </Grid>\n";
    os << " </Domain>\n</Xdmf>\n";
  });
}

double peak_resident_memory_bytes() {
  rusage u{};
  return ::getrusage(RUSAGE_SELF, &u) == 0 ? 1024.0 * static_cast<double>(u.ru_maxrss) : 0.0;
}  // (Linux: ru_maxrss in KiB)

}  // namespace fj
