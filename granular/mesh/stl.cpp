// focusjet granular/mesh: STL reading and writing (see stl.hpp).
#include "granular/mesh/stl.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "common/output.hpp"

namespace fj::granular::mesh {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw StlError("STL file '" + path + "': " + what);
}

float read_f32le(const unsigned char* p) {
  std::uint32_t u = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                    (static_cast<std::uint32_t>(p[2]) << 16) |
                    (static_cast<std::uint32_t>(p[3]) << 24);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

void write_f32le(std::string& s, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((u >> (8 * i)) & 0xffu));
}

// Whitespace tokenizer over the ASCII file that remembers line numbers.
class Tokens {
 public:
  Tokens(const std::string& text, const std::string& path) : s_(text), path_(path) {}
  bool next(std::string& tok) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= s_.size()) return false;
    tok_line_ = line_;
    const std::size_t b = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    tok.assign(s_, b, pos_ - b);
    return true;
  }
  void rest_of_line() {  // skips the solid name
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }
  [[noreturn]] void error(const std::string& what) const {
    fail(path_, "line " + std::to_string(tok_line_) + ": " + what);
  }
  void expect(const char* word) {
    std::string t;
    if (!next(t)) error(std::string("unexpected end of file, expected '") + word + "'");
    if (t != word) error(std::string("expected '") + word + "', got '" + t.substr(0, 40) + "'");
  }
  double number() {
    std::string t;
    if (!next(t)) error("unexpected end of file, expected a number");
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') error("expected a number, got '" + t.substr(0, 40) + "'");
    if (!std::isfinite(v)) error("non-finite coordinate '" + t.substr(0, 40) + "'");
    return v;
  }

 private:
  const std::string& s_;
  const std::string& path_;
  std::size_t pos_ = 0;
  int line_ = 1, tok_line_ = 1;
};

TriangleList parse_ascii(const std::string& text, const std::string& path, double scale) {
  Tokens tk(text, path);
  TriangleList out;
  std::string t;
  int solids = 0;
  while (tk.next(t)) {
    if (t != "solid") tk.error("expected 'solid', got '" + t.substr(0, 40) + "'");
    ++solids;
    tk.rest_of_line();
    for (;;) {
      if (!tk.next(t)) tk.error("unexpected end of file inside a solid (missing 'endsolid')");
      if (t == "endsolid") {
        tk.rest_of_line();
        break;
      }
      if (t != "facet") tk.error("expected 'facet' or 'endsolid', got '" + t.substr(0, 40) + "'");
      tk.expect("normal");
      for (int i = 0; i < 3; ++i) (void)tk.number();
      tk.expect("outer");
      tk.expect("loop");
      Triangle tri;
      for (int c = 0; c < 3; ++c) {
        tk.expect("vertex");
        const double x = tk.number(), y = tk.number(), z = tk.number();
        tri[c] = Vec3{x * scale, y * scale, z * scale};
      }
      tk.expect("endloop");
      tk.expect("endfacet");
      out.push_back(tri);
    }
  }
  if (solids == 0) fail(path, "empty file");
  return out;
}

}  // namespace

TriangleList read_stl(const std::string& path, double scale) {
  if (!(std::isfinite(scale) && scale > 0.0))
    fail(path, "scale factor must be finite and > 0, got " + std::to_string(scale));
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  if (in.bad()) fail(path, "read error");
  if (data.empty()) fail(path, "empty file");

  bool binary = false;
  std::uint32_t n = 0;
  if (data.size() >= 84) {
    const auto* u = reinterpret_cast<const unsigned char*>(data.data());
    n = static_cast<std::uint32_t>(u[80]) | (static_cast<std::uint32_t>(u[81]) << 8) |
        (static_cast<std::uint32_t>(u[82]) << 16) | (static_cast<std::uint32_t>(u[83]) << 24);
    binary = data.size() == 84 + 50 * static_cast<std::uint64_t>(n);
  }
  const std::size_t first = data.find_first_not_of(" \t\r\n");
  const bool starts_solid = first != std::string::npos && data.compare(first, 5, "solid") == 0;
  TriangleList out;
  if (binary) {
    if (n == 0) fail(path, "binary STL with zero triangles");
    out.reserve(n);
    const auto* u = reinterpret_cast<const unsigned char*>(data.data()) + 84;
    for (std::uint32_t t = 0; t < n; ++t, u += 50) {
      Triangle tri;
      for (int c = 0; c < 3; ++c) {
        const double x = read_f32le(u + 12 + 12 * c), y = read_f32le(u + 16 + 12 * c),
                     z = read_f32le(u + 20 + 12 * c);
        if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)))
          fail(path, "binary STL: non-finite coordinate in triangle " + std::to_string(t));
        tri[c] = Vec3{x * scale, y * scale, z * scale};
      }
      out.push_back(tri);
    }
  } else if (starts_solid) {
    out = parse_ascii(data, path, scale);
  } else if (data.size() >= 84) {
    fail(path,
         "neither ASCII STL (does not start with 'solid') nor binary STL (size " +
             std::to_string(data.size()) + " bytes, but the header announces " + std::to_string(n) +
             " triangles = " + std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) + " bytes)");
  } else {
    fail(path, "too short for binary STL and does not start with 'solid'");
  }
  if (out.empty()) fail(path, "no triangles");
  return out;
}

void write_stl_ascii(const std::string& path, const TriangleList& tris,
                     const std::string& solid_name) {
  try {
    atomic_write(path, [&](std::ostream& os) {
      os << std::setprecision(17) << std::scientific;
      os << "solid " << solid_name << "\n";
      for (const Triangle& t : tris) {
        Vec3 n = cross(t[1] - t[0], t[2] - t[0]);
        const double l = norm(n);
        if (l > 0.0) n = n / l;
        os << "  facet normal " << n.x << ' ' << n.y << ' ' << n.z << "\n    outer loop\n";
        for (const Vec3& v : t) os << "      vertex " << v.x << ' ' << v.y << ' ' << v.z << "\n";
        os << "    endloop\n  endfacet\n";
      }
      os << "endsolid " << solid_name << "\n";
    });
  } catch (const std::exception& e) {
    throw StlError("STL file '" + path + "': cannot write: " + e.what());
  }
}

void write_stl_binary(const std::string& path, const TriangleList& tris) {
  std::string s(80, '\0');
  const char* hdr = "focusjet binary STL";
  std::memcpy(s.data(), hdr, std::strlen(hdr));
  const auto n = static_cast<std::uint32_t>(tris.size());
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((n >> (8 * i)) & 0xffu));
  for (const Triangle& t : tris) {
    Vec3 nv = cross(t[1] - t[0], t[2] - t[0]);
    const double l = norm(nv);
    if (l > 0.0) nv = nv / l;
    write_f32le(s, static_cast<float>(nv.x));
    write_f32le(s, static_cast<float>(nv.y));
    write_f32le(s, static_cast<float>(nv.z));
    for (const Vec3& v : t) {
      write_f32le(s, static_cast<float>(v.x));
      write_f32le(s, static_cast<float>(v.y));
      write_f32le(s, static_cast<float>(v.z));
    }
    s.push_back('\0');
    s.push_back('\0');
  }
  try {
    atomic_write(path, s);
  } catch (const std::exception& e) {
    throw StlError("STL file '" + path + "': cannot write: " + e.what());
  }
}

}  // namespace fj::granular::mesh
