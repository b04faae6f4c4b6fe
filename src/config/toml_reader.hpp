#pragma once
// Private helper: typed, unit-checked access to a TOML file with line numbers, rejecting
// unknown and missing keys. Every error is a ConfigError naming file, line and key.

#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motioncue/param_error.hpp"
#include "motioncue/types.hpp"

namespace motioncue::io {

/// Inclusive or exclusive numeric range for validation messages.
struct Range {
  double lo = -1e300, hi = 1e300;
  bool lo_open = false, hi_open = false;
  static Range positive() { return {0.0, 1e300, true, false}; }
  static Range non_negative() { return {0.0, 1e300, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string describe() const;
};

class TomlFile;

/// One [table] of a file, with the list of keys it allows.
class TomlSection {
 public:
  double number(std::string_view key, Range r = Range::any()) const;
  std::optional<double> optional_number(std::string_view key, Range r = Range::any()) const;
  int integer(std::string_view key, long lo, long hi) const;
  std::optional<int> optional_integer(std::string_view key, long lo, long hi) const;
  bool boolean(std::string_view key) const;
  std::optional<bool> optional_boolean(std::string_view key) const;
  std::string string(std::string_view key) const;
  std::optional<std::string> optional_string(std::string_view key) const;
  /// A string that must be one of `allowed`.
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed) const;
  std::optional<std::string> optional_choice(std::string_view key,
                                             std::initializer_list<std::string_view> allowed) const;
  Vector3 vec3(std::string_view key, Range r = Range::any()) const;
  std::optional<Vector3> optional_vec3(std::string_view key, Range r = Range::any()) const;
  LegPoints points6(std::string_view key) const;
  std::optional<LegPoints> optional_points6(std::string_view key) const;
  Matrix3 mat3(std::string_view key) const;
  std::vector<double> numbers(std::string_view key, std::size_t min_count, Range r = Range::any()) const;
  /// An array of strings (may be empty); nullopt when the key is absent.
  std::optional<std::vector<std::string>> optional_strings(std::string_view key) const;
  /// An array of integers in [lo, hi] (may be empty); nullopt when the key is absent.
  std::optional<std::vector<std::int64_t>> optional_integers(std::string_view key, std::int64_t lo, std::int64_t hi) const;
  /// An array of [a, b] number pairs, flattened (a₁, b₁, a₂, b₂, …); at least one pair.
  std::vector<double> pairs(std::string_view key) const;
  bool has(std::string_view key) const;
  bool present() const { return table_ != nullptr; }

  /// Binds the next key read from this section to a stage's parameter field, so that the
  /// stage's ParamError for `field` is reported at that key's line (TomlFile::fail_field):
  ///   s.as("limits.leg_length_min").number("leg_length_min_m", Range::positive())
  /// Without as(), a key binds to the field "<section>.<key>".
  const TomlSection& as(std::string field) const {
    pending_field_ = std::move(field);
    return *this;
  }

  /// Line of `key` (or of the table header when the key is absent).
  int line_of(std::string_view key) const;
  /// "[section] key" for messages.
  std::string dotted(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

 private:
  friend class TomlFile;
  TomlSection(const TomlFile* file, std::string name, const void* t)
      : file_(file), name_(std::move(name)), table_(t) {}
  const void* get(std::string_view key, bool required) const;  // toml::node*
  const TomlFile* file_;
  std::string name_;
  const void* table_;  // toml::table*
  mutable std::string pending_field_;
};

/// A parsed file. Sections are checked against their allowed keys when requested.
class TomlFile {
 public:
  /// Parses `path`; throws ConfigError on a missing file or a syntax error.
  explicit TomlFile(const std::filesystem::path& path);
  ~TomlFile();
  TomlFile(const TomlFile&) = delete;
  TomlFile& operator=(const TomlFile&) = delete;

  /// Rejects any top-level table or key not in `allowed`.
  void allow_tables(std::initializer_list<std::string_view> allowed) const;
  /// The [name] table; rejects keys not in `keys`. Absent tables are an error if required.
  TomlSection section(std::string_view name, std::initializer_list<std::string_view> keys,
                      bool required = true) const;
  /// Keys at top level (outside any table).
  TomlSection root(std::initializer_list<std::string_view> keys) const;

  /// Line of [table] key, of [table] when the key is absent, 0 when both are.
  int line_of(std::string_view table, std::string_view key) const;

  /// Throws the ConfigError of a stage's field error at the line and key the field was read
  /// from (TomlSection::as); a field never read from this file is named as it is.
  [[noreturn]] void fail_field(const ParamError& e) const;
  /// Records that `field` was read from [table] key (TomlSection does this on every read).
  void bind(std::string field, std::string table, std::string key) const;

  /// How many times any file was parsed by this process (for the tests of "each file is
  /// parsed once per load"), and for one path.
  static long parse_count();
  static long parse_count(const std::filesystem::path& path);

  const std::string& path() const { return path_; }
  std::filesystem::path directory() const { return std::filesystem::path(path_).parent_path(); }
  [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const;

 private:
  std::string path_;
  struct Impl;
  Impl* impl_;
};

/// A key without its unit suffix: "leg_length_min_m" → "leg_length_min", "gain" → "gain".
std::string without_unit(const std::string& key);

/// Closest allowed key to a misspelt one (for "did you mean" hints); empty if none close.
std::string closest(std::string_view key, std::initializer_list<std::string_view> allowed);

}  // namespace motioncue::io
