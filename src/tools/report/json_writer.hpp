#pragma once
// Private: summary.json is built with nlohmann::json (Debian nlohmann-json3-dev), which
// escapes every string correctly (quotes, backslashes, tabs and other control characters;
// invalid UTF-8 is replaced by U+FFFD rather than written). This builder keeps the writer's
// order of keys (ordered_json) and writes numbers to 9 significant digits, as summary.json
// always has (so the regression baseline compares equal); a non-finite number is null.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "motioncue/tools/replay.hpp"

namespace motioncue::report {

class Json {
 public:
  Json& begin() { return object(); }
  Json& object() { return put(nlohmann::ordered_json::object(), /*open=*/true); }
  Json& end() {
    stack_.pop_back();
    return *this;
  }
  Json& key(const std::string& k) {
    key_ = k;
    return *this;
  }
  Json& value(double v) { return put(number(v)); }
  Json& value(long v) { return put(v); }
  Json& value(int v) { return put(v); }
  Json& value(bool v) { return put(v); }
  Json& value(const std::string& v) { return put(v); }
  Json& value(const char* v) { return put(std::string(v)); }
  Json& array(const std::vector<double>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (double x : v) a.push_back(number(x));
    return put(std::move(a));
  }
  /// The document, indented by 2, ending in a newline.
  std::string str() const { return root_.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n"; }

 private:
  static nlohmann::ordered_json number(double v) {
    if (!std::isfinite(v)) return nullptr;
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return std::strtod(b, nullptr);
  }
  Json& put(nlohmann::ordered_json v, bool open = false) {
    nlohmann::ordered_json* slot = nullptr;
    if (stack_.empty()) {
      root_ = std::move(v);
      slot = &root_;
    } else {
      slot = &((*stack_.back())[key_] = std::move(v));
    }
    if (open) stack_.push_back(slot);
    return *this;
  }
  nlohmann::ordered_json root_;
  std::vector<nlohmann::ordered_json*> stack_;
  std::string key_;
};

void write_summary_json(const std::filesystem::path& file, const ReplaySummary& s, const EngineConfig& config,
                        const ReplayInput& input, const Engine& engine);

}  // namespace motioncue::report
