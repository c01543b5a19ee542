// focusjet: the run directory (summary.json, log.txt, atomic writes), HDF5 fields with an XDMF
// index, section timers with the end-of-run table, and progress lines with an ETA.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.hpp"

namespace fj {

namespace fs = std::filesystem;

/// Writes `content` to `path` atomically: a temporary file beside it is written, flushed to disk
/// and renamed over `path`, so a crash never leaves a partial file under the final name. Every
/// step is checked: a failure removes the temporary and throws OutputError naming `path` and
/// strerror(errno).
void atomic_write(const fs::path& path, const std::string& content);
/// The same, with the content produced by a callback writing to a stream (if it throws, the
/// temporary is removed and `path` is untouched).
void atomic_write(const fs::path& path, const std::function<void(std::ostream&)>& produce);
/// Temporary name used beside `final_path` while it is written (".name.tmp.<pid>").
fs::path temporary_name(const fs::path& final_path);

/// Log to log.txt and (unless quiet) to stdout.
class Log {
 public:
  Log() = default;
  ~Log();
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;
  void open(const fs::path& file, bool quiet);
  void info(const std::string& line);    ///< log.txt + stdout unless quiet
  void warn(const std::string& line);    ///< log.txt + stderr
  void status(const std::string& line);  ///< progress: stdout unless quiet, log.txt too
  bool quiet() const { return quiet_; }

 private:
  void to_file(const std::string& text);  ///< checked; a failed write is reported once
  fs::path path_;
  int fd_ = -1;
  bool quiet_ = false;
};

/// This process's peak resident memory so far (getrusage ru_maxrss) [bytes]; 0 if unavailable.
double peak_resident_memory_bytes();

/// Section timers. `ScopedTimer t(timers, "pair forces");` accumulates wall seconds. A section
/// first timed inside another (a ScopedTimer open, or add() called, while another is open) is
/// its child: the table indents it under its parent and "other" counts the top level only. A
/// section timed inside different sections is listed apart, as part of the rows above it.
class Timers {
 public:
  Timers();
  void add(const std::string& section, double seconds);
  void enter(const std::string& section);  ///< a ScopedTimer opens (records the nesting)
  void leave();                            ///< a ScopedTimer closes
  double total_s() const;                  ///< wall seconds since construction
  /// The end-of-run table: section (children indented under their parent), seconds, % of the
  /// total, calls, with "other" = total - the top-level sections.
  std::string table() const;
  const std::vector<std::pair<std::string, double>>& sections() const { return order_; }
  /// The section `section` was first timed inside ("" at the top level).
  std::string parent(const std::string& section) const;

 private:
  std::size_t slot(const std::string& section);
  void rows(std::ostream& os, const std::string& parent, int depth, double total) const;
  std::chrono::steady_clock::time_point start_;
  std::vector<std::pair<std::string, double>> order_;
  std::map<std::string, std::size_t> index_;
  std::map<std::string, std::int64_t> calls_;
  std::map<std::string, std::string> parent_;
  std::set<std::string> mixed_;  ///< timed inside different sections: no single parent
  std::vector<std::string> open_;
};

class ScopedTimer {
 public:
  ScopedTimer(Timers& t, std::string section)
      : t_(t), s_(std::move(section)), t0_(std::chrono::steady_clock::now()) {
    t_.enter(s_);
  }
  ~ScopedTimer() {
    t_.leave();
    t_.add(s_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count());
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  Timers& t_;
  std::string s_;
  std::chrono::steady_clock::time_point t0_;
};

/// Progress line for a long loop: "[label] step 1200/206484  t = 5.8e-05 s  0.6 %  ETA 3m12s",
/// printed at most once per `interval_s` (default 1 s) and once at the end.
class Progress {
 public:
  Progress(Log& log, std::string label, double t_end_s, std::int64_t n_steps = 0,
           double interval_s = 1.0);
  /// `t_s` is the simulated time; the fraction done is t_s / t_end_s (or step / n_steps).
  void update(std::int64_t step, double t_s);
  void finish(std::int64_t step, double t_s);
  static std::string format_duration(double seconds);

 private:
  std::string line(std::int64_t step, double t_s) const;
  Log& log_;
  std::string label_;
  double t_end_;
  std::int64_t n_steps_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
};

/// summary.json: a flat object of named numbers with units in the key names.
class Summary {
 public:
  /// A non-finite value is written as null and listed under "non_finite_keys".
  void set(const std::string& key, double value);
  void set(const std::string& key, std::int64_t value);
  void set(const std::string& key, int value) { set(key, static_cast<std::int64_t>(value)); }
  void set(const std::string& key, std::size_t value) {
    set(key, static_cast<std::int64_t>(value));
  }
  void set(const std::string& key, bool value);
  void set(const std::string& key, const std::string& value);
  void set(const std::string& key, const char* value) { set(key, std::string(value)); }
  void set(const std::string& key, const std::vector<std::string>& values);
  const nlohmann::ordered_json& json() const { return j_; }
  void write(const fs::path& path) const;  ///< atomic

 private:
  nlohmann::ordered_json j_ = nlohmann::ordered_json::object();
};

/// RAII HDF5 file written under a temporary name and renamed on commit(); destroyed without
/// commit() (an exception, an early return) it removes the temporary. Datasets are double or
/// int64 arrays of rank 1 or 2 (rows x cols), gzip-compressed when large.
class H5Writer {
 public:
  explicit H5Writer(const fs::path& final_path);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void write(const std::string& dataset, const std::vector<double>& data, std::size_t cols = 1);
  void write(const std::string& dataset, const std::vector<std::int64_t>& data,
             std::size_t cols = 1);
  void attribute(const std::string& name, double value);  ///< on the root group
  void commit();
  const fs::path& path() const { return final_; }

 private:
  void ensure_groups(const std::string& dataset);
  fs::path final_, tmp_;
  long long file_ = -1;
  bool committed_ = false;
};

/// XDMF index (ParaView / VisIt) of datasets in one or more HDF5 files. A grid is a mesh
/// (triangles or points) with attributes; grids in a temporal collection form an animation.
class XdmfIndex {
 public:
  struct Attribute {
    std::string name;
    std::string h5path;  ///< "file.h5:/group/dataset"
    std::size_t rows, cols;
    bool cell = false;
    bool integer = false;  ///< an int64 dataset (NumberType Int), else double (Float)
  };
  struct Grid {
    std::string name;
    double time = 0;
    std::string topology;     ///< "Triangle", "Triangle_6", "Polyvertex"
    std::string topology_h5;  ///< connectivity dataset (empty for Polyvertex)
    std::size_t n_cells = 0, nodes_per_cell = 0;
    std::string geometry_h5;  ///< points dataset (rows x 3 or rows x 2)
    std::size_t n_points = 0, dim = 3;
    std::vector<Attribute> attributes;
  };
  void add(Grid g) { grids_.push_back(std::move(g)); }
  bool temporal = false;
  void write(const fs::path& path) const;  ///< atomic

 private:
  std::vector<Grid> grids_;
};

}  // namespace fj
