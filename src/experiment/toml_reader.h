// cargoslip experiment: a strict reader over a toml++ table. Every getter names the full key
// path in its error (e.g. `phases.settle.max_time`); finish() rejects keys nobody asked for,
// so unknown keys, missing keys and wrong types are all InputErrors naming the key.
#pragma once
#include <array>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "dem/vec.h"

namespace cs::experiment {

/// Parse TOML text; a syntax error becomes InputError("<what> = <path>: line L, column C: ...").
toml::table parse_toml(const std::string& text, const std::string& source_name);

/// The TOML text's content with comments, blank lines, spacing and key order taken out: the
/// parsed table written back by toml++ (tables are ordered by key). Two files that differ only in
/// their comments or layout give the same text; a changed value or key gives a different one.
std::string canonical_toml(const std::string& text, const std::string& source_name);

class TableReader {
 public:
  /// `prefix` is the key path of this table ("" for the root).
  TableReader(const toml::table& t, std::string prefix);

  bool has(const std::string& key) const;
  double number(const std::string& key);  // integer or float
  double number_or(const std::string& key, double fallback);
  std::int64_t integer(const std::string& key);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  bool boolean(const std::string& key);
  dem::Vec3 vec3(const std::string& key);
  std::array<double, 2> pair(const std::string& key);
  std::vector<std::string> strings(const std::string& key);
  std::vector<std::string> strings_or(const std::string& key, std::vector<std::string> fallback);
  /// Type of a value, for keys that take more than one type (e.g. number or "particle").
  bool is_string(const std::string& key) const;
  TableReader table(const std::string& key);
  /// The full key path of `key` in this table.
  std::string path(const std::string& key) const;
  /// InputError for every key of this table that no getter asked for.
  void finish() const;
  /// The keys present, in order.
  std::vector<std::string> keys() const;

 private:
  const toml::node& need(const std::string& key);
  const toml::table& t_;
  std::string prefix_;
  std::set<std::string> used_;
};

/// Render a node for an error message (strings quoted, tables as "{...}").
std::string describe(const toml::node& n);
/// A vector as the readers' error messages write it: "[x, y, z]".
std::string vec_text(const dem::Vec3& v);
/// A number as the readers' error messages write it (an ostream's default form).
std::string number_text(double v);
/// InputError naming `key` ("must be positive") unless v > 0.
void require_positive(double v, const std::string& key);

}  // namespace cs::experiment
