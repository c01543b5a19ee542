// focusjet: typed case-file schema and the validated view of a case (TOML, via toml++).
//
// Every key a case may contain is declared once in a Schema, with its type, unit (in the name or
// the doc), default and allowed range. A case file is checked against it: unknown keys, wrong
// types, missing required keys, out-of-range and non-finite values are rejected with one line
// naming file, line, key and the allowed range (CaseError). Nothing is clamped.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/error.hpp"

namespace fj {

enum class ValueType { Real, Integer, Boolean, String, RealList, TableArray };
const char* to_string(ValueType t);

/// Allowed interval of a number; open ends exclude the bound.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open(double a, double b) { return {a, b, true, true}; }
  static Range left_open(double a, double b) { return {a, b, true, false}; }
  static Range right_open(double a, double b) { return {a, b, false, true}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range nonnegative() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range any() { return {}; }
  bool contains(double x) const;
  std::string describe() const;
};

class Schema;
class Record;

/// Where a value came from, for error messages.
struct Source {
  std::string file;  ///< case file path, or "--set"
  int line = 0;      ///< 0 when unknown or for defaults
  std::string str() const;
};

using Value =
    std::variant<double, std::int64_t, bool, std::string, std::vector<double>, std::vector<Record>>;

/// Validated values, every schema key present (defaults filled in).
class Record {
 public:
  double real(const std::string& path) const;
  std::int64_t integer(const std::string& path) const;
  bool boolean(const std::string& path) const;
  const std::string& str(const std::string& path) const;
  const std::vector<double>& reals(const std::string& path) const;
  const std::vector<Record>& records(const std::string& path) const;
  bool has(const std::string& path) const { return values_.count(path) != 0; }
  /// True when the value was given in the file or by --set (not a default).
  bool user_set(const std::string& path) const;
  /// Where the value came from ("file:line" or "default").
  Source where(const std::string& path) const;
  /// A CaseError for a cross-key check, formatted like the schema's own errors.
  CaseError error(const std::string& path, const std::string& what) const;

  const std::map<std::string, Value>& values() const { return values_; }

 private:
  friend class CaseLoader;
  const Value& get(const std::string& path) const;
  std::map<std::string, Value> values_;
  std::map<std::string, Source> sources_;
  std::map<std::string, bool> user_;
};

struct KeySpec {
  std::string path;  ///< dotted path, e.g. "scene.fill_height_m"
  ValueType type = ValueType::Real;
  std::string doc;
  bool required = false;
  std::optional<Value> def;
  Range range;                       ///< Real, Integer, each RealList element
  std::vector<std::string> choices;  ///< String: allowed values (empty = any)
  std::size_t list_len = 0;          ///< RealList: fixed length (0 = any)
  std::shared_ptr<Schema> sub;       ///< TableArray: schema of one entry (paths without prefix)

  std::string allowed() const;  ///< human description of what is allowed
};

class Schema {
 public:
  /// `entry` = true for the schema of one entry of a table array: its keys have no section.
  explicit Schema(bool entry = false) : entry_(entry) {}
  KeySpec& real(const std::string& path, std::optional<double> def, Range r, std::string doc);
  KeySpec& integer(const std::string& path, std::optional<std::int64_t> def, Range r,
                   std::string doc);
  KeySpec& boolean(const std::string& path, bool def, std::string doc);
  KeySpec& string(const std::string& path, std::optional<std::string> def,
                  std::vector<std::string> choices, std::string doc);
  KeySpec& reals(const std::string& path, std::optional<std::vector<double>> def, Range r,
                 std::size_t len, std::string doc);
  KeySpec& table_array(const std::string& path, std::shared_ptr<Schema> sub, std::string doc);

  const KeySpec* find(const std::string& path) const;
  KeySpec* find_mutable(const std::string& path);
  const std::vector<KeySpec>& keys() const { return keys_; }
  bool has_section(const std::string& section) const;

 private:
  KeySpec& add(KeySpec k);
  bool entry_ = false;
  std::vector<KeySpec> keys_;
  std::map<std::string, std::size_t> index_;
};

/// A value as TOML text: numbers in their shortest round-trip form, strings quoted with every
/// control character escaped (the one formatter of resolved cases and of `focusjet keys`).
std::string toml_value(const Value& v);

/// The validated view of one case file.
class Case : public Record {
 public:
  std::filesystem::path file;
  const Schema* schema = nullptr;
  /// The fully resolved case as TOML (defaults filled in, each key with its doc as a comment).
  std::string to_toml() const;
  /// Every value, one "key = value" line per key in key order (table-array entries as
  /// key[i].sub); what the case computes, independent of comments, order and defaults given.
  std::string canonical_text() const;
  /// 16 hex digits of the 64-bit FNV-1a hash of canonical_text(): what produced a run directory.
  std::string hash() const;
};

/// Parses and validates a case file plus `--set section.key=value` overrides.
/// Throws CaseError (one line: file:line: key: problem; allowed ...).
Case load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides,
               const Schema& schema);
/// Refuses the same key in two `--set`s of the command line (CaseError naming both); overrides
/// composed by the program (a study's runs) may repeat a key, the later one winning.
void check_unique_overrides(const std::vector<std::string>& overrides);
/// The same from a string (used by the fuzzer and by tests); `name` stands for the file name.
Case load_case_string(const std::string& text, const std::string& name,
                      const std::vector<std::string>& overrides, const Schema& schema);

}  // namespace fj
