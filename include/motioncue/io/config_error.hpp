#pragma once
/// \file
/// The one exception type of configuration time: names the file, line, key, the bad
/// value and what is allowed. Never thrown from the real-time path.

#include <stdexcept>
#include <string>

namespace motioncue {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, const std::string& message)
      : std::runtime_error(format(file, line, key, message)),
        file_(std::move(file)), line_(line), key_(std::move(key)) {}

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }        ///< 1-based; 0 when unknown
  const std::string& key() const noexcept { return key_; }  ///< dotted key; empty for the file

 private:
  static std::string format(const std::string& file, int line, const std::string& key,
                            const std::string& message) {
    std::string s = file;  // no file (a command-line value): "key: message"
    if (line > 0) s += ":" + std::to_string(line);
    if (!s.empty()) s += ": ";
    if (!key.empty()) s += key + ": ";
    return s + message;
  }
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace motioncue
