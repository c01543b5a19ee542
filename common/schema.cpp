// focusjet: typed case-file schema (see schema.hpp).
#include "common/schema.hpp"
#include "common/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <system_error>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

namespace fj {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggest(const std::string& what, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(what, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  if (!best.empty() && best_d <= std::max<std::size_t>(2, what.size() / 3))
    return " (did you mean '" + best + "'?)";
  return "";
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::string toml_quote(const std::string& s) {
  // A TOML basic string: quotes, backslashes and every control character escaped (a newline or a
  // NUL in a value must not end the line or the file).
  std::string o = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      case '\r':
        o += "\\r";
        break;
      default:
        if (u < 0x20 || u == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", u);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

}  // namespace

const char* to_string(ValueType t) {
  switch (t) {
    case ValueType::Real:
      return "a number";
    case ValueType::Integer:
      return "an integer";
    case ValueType::Boolean:
      return "a boolean (true or false)";
    case ValueType::String:
      return "a string";
    case ValueType::RealList:
      return "an array of numbers";
    case ValueType::TableArray:
      return "an array of tables ([[...]])";
  }
  return "?";
}

bool Range::contains(double x) const {
  if (std::isnan(x)) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "any finite number";
  if (hi_inf) return std::string(lo_open ? "> " : ">= ") + format_number(lo, 12);
  if (lo_inf) return std::string(hi_open ? "< " : "<= ") + format_number(hi, 12);
  return std::string(lo_open ? "(" : "[") + format_number(lo, 12) + ", " + format_number(hi, 12) +
         (hi_open ? ")" : "]");
}

std::string Source::str() const {
  if (file.empty()) return "default";
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

std::string KeySpec::allowed() const {
  switch (type) {
    case ValueType::Real:
      return "a finite number in " + range.describe();
    case ValueType::Integer:
      return "an integer in " + range.describe();
    case ValueType::Boolean:
      return "true or false";
    case ValueType::String:
      return choices.empty() ? "a string" : "one of \"" + join(choices, "\", \"") + "\"";
    case ValueType::RealList:
      return (list_len ? "an array of " + std::to_string(list_len) + " numbers"
                       : std::string("an array of numbers")) +
             " each in " + range.describe();
    case ValueType::TableArray:
      return "an array of tables [[" + path + "]]";
  }
  return "";
}

// ---------------------------------------------------------------------------------------- Schema
KeySpec& Schema::add(KeySpec k) {
  if (index_.count(k.path)) throw std::logic_error("schema key declared twice: " + k.path);
  if (!entry_ && k.path.find('.') == std::string::npos)
    throw std::logic_error("schema key needs a section: " + k.path);
  index_[k.path] = keys_.size();
  keys_.push_back(std::move(k));
  return keys_.back();
}

KeySpec& Schema::real(const std::string& path, std::optional<double> def, Range r,
                      std::string doc) {
  KeySpec k;
  k.path = path;
  k.type = ValueType::Real;
  k.range = r;
  k.doc = std::move(doc);
  k.required = !def.has_value();
  if (def) {
    if (!r.contains(*def)) throw std::logic_error("schema default out of range: " + path);
    k.def = *def;
  }
  return add(std::move(k));
}

KeySpec& Schema::integer(const std::string& path, std::optional<std::int64_t> def, Range r,
                         std::string doc) {
  KeySpec k;
  k.path = path;
  k.type = ValueType::Integer;
  k.range = r;
  k.doc = std::move(doc);
  k.required = !def.has_value();
  if (def) k.def = *def;
  return add(std::move(k));
}

KeySpec& Schema::boolean(const std::string& path, bool def, std::string doc) {
  KeySpec k;
  k.path = path;
  k.type = ValueType::Boolean;
  k.doc = std::move(doc);
  k.def = def;
  return add(std::move(k));
}

KeySpec& Schema::string(const std::string& path, std::optional<std::string> def,
                        std::vector<std::string> choices, std::string doc) {
  KeySpec k;
  k.path = path;
  k.type = ValueType::String;
  k.choices = std::move(choices);
  k.doc = std::move(doc);
  k.required = !def.has_value();
  if (def) k.def = *def;
  return add(std::move(k));
}

KeySpec& Schema::reals(const std::string& path, std::optional<std::vector<double>> def, Range r,
                       std::size_t len, std::string doc) {
  KeySpec k;
  k.path = path;
  k.type = ValueType::RealList;
  k.range = r;
  k.list_len = len;
  k.doc = std::move(doc);
  k.required = !def.has_value();
  if (def) k.def = *def;
  return add(std::move(k));
}

KeySpec& Schema::table_array(const std::string& path, std::shared_ptr<Schema> sub,
                             std::string doc) {
  KeySpec k;
  k.path = path;
  k.type = ValueType::TableArray;
  k.sub = std::move(sub);
  k.doc = std::move(doc);
  k.def = std::vector<Record>{};
  return add(std::move(k));
}

const KeySpec* Schema::find(const std::string& path) const {
  auto it = index_.find(path);
  return it == index_.end() ? nullptr : &keys_[it->second];
}

KeySpec* Schema::find_mutable(const std::string& path) {
  auto it = index_.find(path);
  return it == index_.end() ? nullptr : &keys_[it->second];
}

bool Schema::has_section(const std::string& section) const {
  const std::string pre = section + ".";
  return std::any_of(keys_.begin(), keys_.end(),
                     [&](const KeySpec& k) { return k.path.rfind(pre, 0) == 0; });
}

// ---------------------------------------------------------------------------------------- Record
const Value& Record::get(const std::string& path) const {
  auto it = values_.find(path);
  if (it == values_.end()) throw std::logic_error("focusjet bug: key not in schema: " + path);
  return it->second;
}

double Record::real(const std::string& path) const {
  return std::get<double>(get(path));
}
std::int64_t Record::integer(const std::string& path) const {
  return std::get<std::int64_t>(get(path));
}
bool Record::boolean(const std::string& path) const {
  return std::get<bool>(get(path));
}
const std::string& Record::str(const std::string& path) const {
  return std::get<std::string>(get(path));
}
const std::vector<double>& Record::reals(const std::string& path) const {
  return std::get<std::vector<double>>(get(path));
}
const std::vector<Record>& Record::records(const std::string& path) const {
  return std::get<std::vector<Record>>(get(path));
}
bool Record::user_set(const std::string& path) const {
  auto it = user_.find(path);
  return it != user_.end() && it->second;
}
Source Record::where(const std::string& path) const {
  auto it = sources_.find(path);
  return it == sources_.end() ? Source{} : it->second;
}
CaseError Record::error(const std::string& path, const std::string& what) const {
  return CaseError(where(path).str() + ": key '" + path + "': " + what);
}

// ---------------------------------------------------------------------------------------- loader
class CaseLoader {
 public:
  CaseLoader(const Schema& schema, std::string file) : schema_(schema), file_(std::move(file)) {}

  [[noreturn]] void fail(int line, const std::string& msg) const {
    throw CaseError((line > 0 ? file_ + ":" + std::to_string(line) : file_) + ": " + msg);
  }

  static int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

  /// Walks a table; `prefix` is the dotted path so far ("" at the root).
  void walk(const toml::table& t, const std::string& prefix, const Schema& schema, Record& rec,
            const std::string& display_prefix) {
    for (const auto& [k, node] : t) {
      const std::string key(k.str());
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      const int line = line_of(node);
      const KeySpec* spec = schema.find(path);
      if (!spec && node.is_table() && schema.has_section(path)) {
        walk(*node.as_table(), path, schema, rec, display_prefix);
        continue;
      }
      if (!spec) {
        std::vector<std::string> cands;
        if (node.is_table() || prefix.empty()) {
          std::set<std::string> sections;
          for (const auto& ks : schema.keys()) {
            const std::string& p = ks.path;
            const std::string pre = prefix.empty() ? "" : prefix + ".";
            if (p.rfind(pre, 0) != 0) continue;
            const std::string rest = p.substr(pre.size());
            const auto dot = rest.find('.');
            sections.insert(pre + (dot == std::string::npos ? rest : rest.substr(0, dot)));
          }
          cands.assign(sections.begin(), sections.end());
          const bool is_section = node.is_table();
          fail(line, std::string(is_section ? "unknown section '" : "unknown key '") +
                         display_prefix + path + "'" + suggest(path, cands) +
                         (is_section ? "; known sections: " + join(cands, ", ") : ""));
        }
        for (const auto& ks : schema.keys()) cands.push_back(ks.path);
        fail(line, "unknown key '" + display_prefix + path + "'" + suggest(path, cands));
      }
      if (rec.values_.count(path) && rec.user_[path])
        fail(line, "key '" + display_prefix + path + "' given twice");
      rec.values_[path] = convert(node, *spec, display_prefix, line);
      rec.sources_[path] = Source{file_, line};
      rec.user_[path] = true;
    }
  }

  Value convert(const toml::node& node, const KeySpec& spec, const std::string& dp, int line) {
    const std::string name = "key '" + dp + spec.path + "'";
    auto bad_type = [&](const char* got) {
      fail(line, name + ": expected " + to_string(spec.type) + ", got " + got +
                     "; allowed: " + spec.allowed());
    };
    auto type_name = [](const toml::node& n) -> const char* {
      switch (n.type()) {
        case toml::node_type::string:
          return "a string";
        case toml::node_type::integer:
          return "an integer";
        case toml::node_type::floating_point:
          return "a number";
        case toml::node_type::boolean:
          return "a boolean";
        case toml::node_type::array:
          return "an array";
        case toml::node_type::table:
          return "a table";
        default:
          return "a date/time";
      }
    };
    auto number = [&](const toml::node& n, const std::string& what) -> double {
      double x;
      if (auto i = n.as_integer())
        x = static_cast<double>(i->get());
      else if (auto f = n.as_floating_point())
        x = f->get();
      else
        fail(line_of(n),
             what + ": expected a number, got " + type_name(n) + "; allowed: " + spec.allowed());
      if (!std::isfinite(x))
        fail(line_of(n), what + ": value " + format_number(x, 12) +
                             " is not finite; allowed: " + spec.allowed());
      if (!spec.range.contains(x))
        fail(line_of(n), what + ": value " + format_number(x, 12) +
                             " is out of range; allowed: " + spec.allowed());
      return x;
    };
    switch (spec.type) {
      case ValueType::Real:
        return number(node, name);
      case ValueType::Integer: {
        auto i = node.as_integer();
        if (!i) bad_type(type_name(node));
        const auto v = i->get();
        if (!spec.range.contains(static_cast<double>(v)))
          fail(line, name + ": value " + std::to_string(v) +
                         " is out of range; allowed: " + spec.allowed());
        return static_cast<std::int64_t>(v);
      }
      case ValueType::Boolean: {
        auto b = node.as_boolean();
        if (!b) bad_type(type_name(node));
        return b->get();
      }
      case ValueType::String: {
        auto s = node.as_string();
        if (!s) bad_type(type_name(node));
        const std::string v = s->get();
        if (!spec.choices.empty() &&
            std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end())
          fail(line, name + ": \"" + v + "\" is not allowed" + suggest(v, spec.choices) +
                         "; allowed: " + spec.allowed());
        return v;
      }
      case ValueType::RealList: {
        auto a = node.as_array();
        if (!a) bad_type(type_name(node));
        if (spec.list_len && a->size() != spec.list_len)
          fail(line, name + ": has " + std::to_string(a->size()) +
                         " entries; allowed: " + spec.allowed());
        std::vector<double> v;
        for (std::size_t i = 0; i < a->size(); ++i)
          v.push_back(number(*a->get(i), name + "[" + std::to_string(i) + "]"));
        return v;
      }
      case ValueType::TableArray: {
        auto a = node.as_array();
        if (!a || !a->is_array_of_tables()) bad_type(type_name(node));
        std::vector<Record> recs;
        for (std::size_t i = 0; i < a->size(); ++i) {
          Record r;
          const std::string dp2 = dp + spec.path + "[" + std::to_string(i) + "].";
          walk(*a->get(i)->as_table(), "", *spec.sub, r, dp2);
          fill_defaults(*spec.sub, r, dp2, line_of(*a->get(i)));
          recs.push_back(std::move(r));
        }
        return recs;
      }
    }
    fail(line, name + ": unsupported type");
  }

  void fill_defaults(const Schema& schema, Record& rec, const std::string& dp, int line) {
    for (const auto& k : schema.keys()) {
      if (rec.values_.count(k.path)) continue;
      if (k.required)
        fail(line, "missing required key '" + dp + k.path + "' (" + k.allowed() + ")");
      rec.values_[k.path] = *k.def;
      rec.user_[k.path] = false;
    }
  }

  void apply_override(const std::string& ov, Record& rec) {
    const auto eq = ov.find('=');
    if (eq == std::string::npos || eq == 0)
      throw CaseError("--set " + ov + ": expected section.key=value");
    std::string path = ov.substr(0, eq), text = ov.substr(eq + 1);
    path.erase(path.find_last_not_of(" \t") + 1);
    const KeySpec* spec = schema_.find(path);
    if (!spec || spec->type == ValueType::TableArray) {
      std::vector<std::string> cands;
      for (const auto& ks : schema_.keys()) cands.push_back(ks.path);
      throw CaseError("--set " + ov + ": unknown key '" + path + "'" + suggest(path, cands));
    }
    // Strings may be given bare (--set granular.meniscus=flat); everything else is TOML.
    std::string toml_text = text;
    if (spec->type == ValueType::String && (text.empty() || (text[0] != '"' && text[0] != '\'')))
      toml_text = toml_quote(text);
    toml::table t;
    try {
      t = toml::parse("v = " + toml_text, std::string_view("--set"));
    } catch (const toml::parse_error& e) {
      throw CaseError("--set " + ov + ": key '" + path + "': cannot read value '" + text +
                      "'; allowed: " + spec->allowed());
    }
    CaseLoader sub(schema_, "--set " + path);
    rec.values_[path] = sub.convert(*t.get("v"), *spec, "", 0);
    rec.sources_[path] = Source{"--set", 0};
    rec.user_[path] = true;
  }

  Case load(const std::string& text, const std::vector<std::string>& overrides) {
    if (text.empty() || text.find_first_not_of(" \t\r\n") == std::string::npos)
      fail(0, "empty case file (a case needs at least [run] kind = \"...\")");
    const auto nul = text.find('\0');
    if (nul != std::string::npos)
      fail(0, "not a text file (NUL byte at offset " + std::to_string(nul) + ")");
    toml::table root;
    try {
      root = toml::parse(text, std::string_view(file_));
    } catch (const toml::parse_error& e) {
      std::string d(e.description());
      std::replace(d.begin(), d.end(), '\n', ' ');
      fail(static_cast<int>(e.source().begin.line), "TOML syntax error: " + d);
    }
    Case c;
    c.schema = &schema_;
    c.file = file_;
    walk(root, "", schema_, c, "");
    for (const auto& ov : overrides) apply_override(ov, c);  // a later one wins
    fill_defaults(schema_, c, "", 0);
    return c;
  }

 private:
  const Schema& schema_;
  std::string file_;
};

Case load_case_string(const std::string& text, const std::string& name,
                      const std::vector<std::string>& overrides, const Schema& schema) {
  CaseLoader loader(schema, name);
  return loader.load(text, overrides);
}

Case load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides,
               const Schema& schema) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string name = file.string();
  if (!fs::exists(file, ec)) throw CaseError(name + ": no such case file");
  if (fs::is_directory(file, ec)) throw CaseError(name + ": is a directory, not a case file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CaseError(name + ": cannot open case file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw CaseError(name + ": read error");
  return load_case_string(ss.str(), name, overrides, schema);
}

// ---------------------------------------------------------------------------------------- output
std::string toml_value(const Value& v) {
  std::ostringstream os;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) {
          // the shortest text that reads back to the same double (subnormals included)
          char buf[64];
          const auto r = std::to_chars(buf, buf + sizeof buf, x);
          std::string t(buf, r.ptr);
          if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
          os << t;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          os << x;
        } else if constexpr (std::is_same_v<T, bool>) {
          os << (x ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          os << toml_quote(x);
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          os << "[";
          for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << toml_value(x[i]);
          os << "]";
        } else {
          os << "[]";  // a table array is written as [[...]] entries; its default is empty
        }
      },
      v);
  return os.str();
}

namespace {
void write_record(std::ostream& os, const Record& r, const Schema& schema,
                  const std::string& array_prefix) {
  std::string section = "\x01";
  std::vector<const KeySpec*> arrays;
  for (const auto& k : schema.keys()) {
    if (k.type == ValueType::TableArray) {
      arrays.push_back(&k);
      continue;
    }
    const auto dot = k.path.rfind('.');
    const std::string sec = dot == std::string::npos ? "" : k.path.substr(0, dot);
    const std::string key = dot == std::string::npos ? k.path : k.path.substr(dot + 1);
    if (array_prefix.empty() && sec != section) {
      os << "\n[" << sec << "]\n";
      section = sec;
    }
    // A default is shown commented out: reading the file back gives the same case, and a key
    // that only applies to another model is not given twice over.
    os << (r.user_set(k.path) ? "" : "# ") << (array_prefix.empty() ? key : k.path) << " = "
       << toml_value(r.values().at(k.path)) << "  # " << k.doc
       << (r.user_set(k.path) ? "" : " [default]") << "\n";
  }
  for (const KeySpec* k : arrays) {
    for (const auto& sub : r.records(k->path)) {
      os << "\n[[" << k->path << "]]\n";
      write_record(os, sub, *k->sub, k->path);
    }
  }
}
}  // namespace

std::string Case::to_toml() const {
  std::ostringstream os;
  os << "# focusjet resolved case (every key, defaults filled in) from " << file.string() << "\n";
  write_record(os, *this, *schema, "");
  return os.str();
}

namespace {
void canonical_lines(std::ostream& os, const Record& r, const std::string& prefix) {
  for (const auto& [key, v] : r.values()) {
    if (const auto* recs = std::get_if<std::vector<Record>>(&v)) {
      os << prefix << key << " = [" << recs->size() << " entries]\n";
      for (std::size_t i = 0; i < recs->size(); ++i)
        canonical_lines(os, (*recs)[i], prefix + key + "[" + std::to_string(i) + "].");
    } else {
      os << prefix << key << " = " << toml_value(v) << "\n";
    }
  }
}
}  // namespace

std::string Case::canonical_text() const {
  std::ostringstream os;
  canonical_lines(os, *this, "");
  return os.str();
}

std::string Case::hash() const {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bit
  for (const unsigned char ch : canonical_text()) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void check_unique_overrides(const std::vector<std::string>& overrides) {
  std::map<std::string, std::string> given;  // key -> the first --set that gave it
  for (const auto& ov : overrides) {
    std::string key = ov.substr(0, ov.find('='));
    key.erase(key.find_last_not_of(" \t") + 1);
    const auto [it, fresh] = given.emplace(key, ov);
    if (!fresh)
      throw CaseError("--set " + ov + ": key '" + key + "' given twice (first --set " + it->second +
                      "); give each key once");
  }
}

}  // namespace fj
