#pragma once
/// \file
/// The one field-error struct and the one exception type of configuration time, with no
/// dependencies (after ruckig's error.hpp).
///
/// A stage's `validate()` returns a ParamError naming the **field** of its parameter struct
/// (e.g. "stroke_margin", "limits.leg_length_max") and why; it knows no file format. The
/// configuration layer (motioncue/config/) maps a field back to the file, line and key it
/// was read from and throws a ConfigError naming all of them. A stage constructed from a
/// struct built in code throws the ConfigError of its field (no file, no line).
/// Never thrown from the real-time path.

#include <cstdio>
#include <stdexcept>
#include <string>

namespace motioncue {

/// A parameter that failed validation: the field of the stage's parameter struct and why.
struct ParamError {
  std::string field;    ///< e.g. "limits.leg_length_min" (the stage's name; no unit, no file key)
  std::string message;  ///< names the bad value, its unit and what is allowed
};

/// Configuration-time error: names the file, line, key, the bad value and what is allowed.
/// Derived from std::invalid_argument: a bad parameter is a bad argument.
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(std::string file, int line, std::string key, const std::string& message)
      : std::invalid_argument(format(file, line, key, message)),
        file_(std::move(file)), line_(line), key_(std::move(key)) {}
  /// A stage's field error where no file is involved (parameters built in code).
  explicit ConfigError(const ParamError& e) : ConfigError("", 0, e.field, e.message) {}

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }        ///< 1-based; 0 when unknown
  const std::string& key() const noexcept { return key_; }  ///< the key (or field); empty for the file

 private:
  static std::string format(const std::string& file, int line, const std::string& key,
                            const std::string& message) {
    std::string s = file;  // no file (a command-line value, a struct built in code): "key: message"
    if (line > 0) s += ":" + std::to_string(line);
    if (!s.empty()) s += ": ";
    if (!key.empty()) s += key + ": ";
    return s + message;
  }
  std::string file_;
  int line_;
  std::string key_;
};

namespace detail {
/// A number for messages: %.6g.
inline std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace detail

}  // namespace motioncue
