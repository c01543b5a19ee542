// focusjet granular/mesh: LAMMPS data file reader (see lammps_data.hpp).
#include "granular/mesh/lammps_data.hpp"

#include <zlib.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace fj::granular::mesh {

namespace {

struct GzCloser {
  void operator()(gzFile_s* f) const {
    if (f) gzclose(f);
  }
};

class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path) {
    f_.reset(gzopen(path.c_str(), "rb"));
    if (!f_) throw DataFileError("data file '" + path + "': cannot open: " + std::strerror(errno));
    gzbuffer(f_.get(), 1 << 18);
  }
  // Next line without trailing newline and comment; false at end of file.
  bool next(std::string& line) {
    line.clear();
    char buf[4096];
    for (;;) {
      if (!gzgets(f_.get(), buf, sizeof buf)) {
        int err = 0;
        const char* msg = gzerror(f_.get(), &err);
        if (err != Z_OK && err != Z_STREAM_END)
          fail(std::string("read error (corrupt gzip?): ") + msg);
        if (line.empty()) return false;
        break;
      }
      line += buf;
      if (!line.empty() && line.back() == '\n') break;
    }
    ++lineno_;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw DataFileError("data file '" + path_ + "': line " + std::to_string(lineno_) + ": " + what);
  }
  int line() const { return lineno_; }

 private:
  std::string path_;
  std::unique_ptr<gzFile_s, GzCloser> f_;
  int lineno_ = 0;
};

std::string strip(const std::string& s) {
  std::string t = s.substr(0, s.find('#'));
  const auto b = t.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = t.find_last_not_of(" \t");
  return t.substr(b, e - b + 1);
}

// Splits into numbers; returns false if a token is not a number.
bool numbers(const std::string& s, std::vector<double>& out) {
  out.clear();
  const char* p = s.c_str();
  for (;;) {
    while (*p == ' ' || *p == '\t') ++p;
    if (!*p) return true;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) return false;
    if (*end && *end != ' ' && *end != '\t') return false;
    out.push_back(v);
    p = end;
  }
}

// Reads the header (counts and box bounds) into pk; returns the atom count and leaves the first
// section's title line in section.
long long read_header(LineReader& in, Packing& pk, std::string& section) {
  std::string line;
  long long n_atoms = -1;
  bool have_box[3] = {false, false, false};
  while (in.next(line)) {
    const std::string s = strip(line);
    if (s.empty()) continue;
    if (!std::isdigit(static_cast<unsigned char>(s[0])) && s[0] != '-' && s[0] != '+' &&
        s[0] != '.') {
      section = s;
      break;
    }
    // "<numbers> <keyword...>"
    std::size_t k = 0;
    std::vector<double> nums;
    std::string rest = s;
    for (;;) {
      const auto b = rest.find_first_not_of(" \t");
      const auto e = rest.find_first_of(" \t", b);
      const std::string tok = rest.substr(b, e == std::string::npos ? std::string::npos : e - b);
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end) break;
      nums.push_back(x);
      ++k;
      if (e == std::string::npos) {
        rest.clear();
        break;
      }
      rest = rest.substr(e);
    }
    const std::string kw = strip(rest);
    if (kw == "atoms" && nums.size() == 1) {
      n_atoms = static_cast<long long>(nums[0]);
    } else if (kw == "atom types" && nums.size() == 1) {
      pk.n_atom_types = static_cast<int>(nums[0]);
    } else if ((kw == "xlo xhi" || kw == "ylo yhi" || kw == "zlo zhi") && nums.size() == 2) {
      const int ax = kw[0] - 'x';
      (ax == 0 ? pk.box_lo_m.x : ax == 1 ? pk.box_lo_m.y : pk.box_lo_m.z) = nums[0];
      (ax == 0 ? pk.box_hi_m.x : ax == 1 ? pk.box_hi_m.y : pk.box_hi_m.z) = nums[1];
      have_box[ax] = true;
    } else if (kw == "xy xz yz") {
      in.fail("triclinic boxes are not supported");
    } else if (kw.find("types") != std::string::npos || kw.find("bonds") != std::string::npos ||
               kw.find("angles") != std::string::npos ||
               kw.find("dihedrals") != std::string::npos ||
               kw.find("impropers") != std::string::npos || kw.find("extra") != std::string::npos ||
               kw.find("ellipsoids") != std::string::npos ||
               kw.find("lines") != std::string::npos || kw.find("triangles") != std::string::npos ||
               kw.find("bodies") != std::string::npos) {
      // other counts: accepted, irrelevant to spheres (their sections are refused below)
    } else {
      in.fail("unknown header line '" + s + "'");
    }
  }
  if (n_atoms < 0) in.fail("no 'atoms' count in the header");
  if (!(have_box[0] && have_box[1] && have_box[2])) in.fail("missing box bounds in the header");
  return n_atoms;
}

// Reads the n lines of the Atoms section into pk and the id -> index map; returns the title line
// of the next section (empty at the end of the file).
std::string read_atoms_section(LineReader& in, std::size_t n, Packing& pk,
                               std::unordered_map<std::int64_t, std::size_t>& index) {
  std::string line, next_section;
  std::vector<double> v;
  pk.id.reserve(n);
  pk.type.reserve(n);
  pk.diameter_m.reserve(n);
  pk.density_kg_per_m3.reserve(n);
  pk.position_m.reserve(n);
  pk.image.reserve(n);
  while (in.next(line)) {
    const std::string s = strip(line);
    if (s.empty()) continue;
    if (!numbers(s, v)) {
      next_section = s;
      break;
    }
    if (v.size() != 7 && v.size() != 10)
      in.fail(
          "Atoms line needs 7 or 10 columns (id type diameter density x y z [ix iy iz]),"
          " got " +
          std::to_string(v.size()));
    for (double x : v)
      if (!std::isfinite(x)) in.fail("non-finite number in Atoms line");
    if (!(v[2] > 0.0)) in.fail("diameter must be > 0 (point particles are not spheres)");
    if (!(v[3] > 0.0)) in.fail("density must be > 0");
    const auto id = static_cast<std::int64_t>(v[0]);
    if (static_cast<double>(id) != v[0] || id <= 0) in.fail("atom id must be a positive integer");
    if (!index.emplace(id, pk.id.size()).second) in.fail("duplicate atom id " + std::to_string(id));
    pk.id.push_back(id);
    pk.type.push_back(static_cast<int>(v[1]));
    pk.diameter_m.push_back(v[2]);
    pk.density_kg_per_m3.push_back(v[3]);
    pk.position_m.push_back({v[4], v[5], v[6]});
    if (v.size() == 10)
      pk.image.push_back({static_cast<int>(v[7]), static_cast<int>(v[8]), static_cast<int>(v[9])});
    else
      pk.image.push_back({0, 0, 0});
  }
  if (pk.id.size() != n)
    in.fail("Atoms section has " + std::to_string(pk.id.size()) + " lines, header says " +
            std::to_string(n));
  return next_section;
}

// Reads the Velocities section (one line per atom of the Atoms section) into pk; returns the
// title line of the next section (empty at the end of the file).
std::string read_velocities_section(LineReader& in, std::size_t n, Packing& pk,
                                    const std::unordered_map<std::int64_t, std::size_t>& index) {
  std::string line, next_section;
  std::vector<double> v;
  pk.velocity_m_per_s.assign(n, Vec3{});
  pk.omega_rad_per_s.assign(n, Vec3{});
  std::vector<char> seen(n, 0);
  std::size_t count = 0;
  while (in.next(line)) {
    const std::string s = strip(line);
    if (s.empty()) continue;
    if (!numbers(s, v)) {
      next_section = s;
      break;
    }
    if (v.size() != 4 && v.size() != 7)
      in.fail("Velocities line needs 4 or 7 columns (id vx vy vz [wx wy wz]), got " +
              std::to_string(v.size()));
    for (double x : v)
      if (!std::isfinite(x)) in.fail("non-finite number in Velocities line");
    const auto it = index.find(static_cast<std::int64_t>(v[0]));
    if (it == index.end()) in.fail("velocity of unknown atom id " + std::to_string(v[0]));
    if (seen[it->second]) in.fail("second velocity of atom id " + std::to_string(v[0]));
    seen[it->second] = 1;
    ++count;
    pk.velocity_m_per_s[it->second] = {v[1], v[2], v[3]};
    if (v.size() == 7) pk.omega_rad_per_s[it->second] = {v[4], v[5], v[6]};
  }
  if (count != n)
    in.fail("Velocities section has " + std::to_string(count) + " lines, header says " +
            std::to_string(n) + " atoms");
  pk.has_velocities = true;
  return next_section;
}

}  // namespace

Packing read_lammps_data(const std::string& path) {
  LineReader in(path);
  Packing pk;
  std::string line;
  if (!in.next(line)) in.fail("empty file");
  pk.title = line;
  std::string section;
  const auto n = static_cast<std::size_t>(read_header(in, pk, section));
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(n);
  bool have_atoms = false;
  while (!section.empty()) {
    const std::string name = section.substr(0, section.find_first_of(" \t"));
    if (name == "Atoms") {
      if (have_atoms) in.fail("second Atoms section");
      have_atoms = true;
      section = read_atoms_section(in, n, pk, index);
    } else if (name == "Velocities") {
      if (!have_atoms) in.fail("Velocities before Atoms is not supported");
      section = read_velocities_section(in, n, pk, index);
    } else {
      in.fail("unsupported section '" + section + "' (only Atoms and Velocities)");
    }
  }
  if (!have_atoms) in.fail("no Atoms section");
  if (!pk.has_velocities) {
    pk.velocity_m_per_s.assign(n, Vec3{});
    pk.omega_rad_per_s.assign(n, Vec3{});
  }
  return pk;
}

}  // namespace fj::granular::mesh
