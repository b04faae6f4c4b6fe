#pragma once
// Private: a tiny JSON writer for summary.json (objects, numbers, strings, arrays).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "motioncue/tools/replay.hpp"

namespace motioncue::report {

class Json {
 public:
  Json& begin() { return object(); }
  Json& object() {
    sep();
    s_ += "{";
    first_.push_back(true);
    return *this;
  }
  Json& end() {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) s_ += "\n" + indent();
    s_ += "}";
    if (first_.empty()) s_ += "\n";
    return *this;
  }
  Json& key(const std::string& k) {
    sep();
    s_ += quote(k) + ": ";
    after_key_ = true;
    return *this;
  }
  Json& value(double v) {
    if (!std::isfinite(v)) return raw("null");
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return raw(b);
  }
  Json& value(long v) { return raw(std::to_string(v)); }
  Json& value(int v) { return raw(std::to_string(v)); }
  Json& value(bool v) { return raw(v ? "true" : "false"); }
  Json& value(const std::string& v) { return raw(quote(v)); }
  Json& value(const char* v) { return raw(quote(v)); }
  Json& array(const std::vector<double>& v) {
    std::string a = "[";
    char b[40];
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (std::isfinite(v[i]))
        std::snprintf(b, sizeof b, "%s%.9g", i ? ", " : "", v[i]);
      else
        std::snprintf(b, sizeof b, "%snull", i ? ", " : "");
      a += b;
    }
    return raw(a + "]");
  }
  const std::string& str() const { return s_; }

 private:
  void sep() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) s_ += ",";
    first_.back() = false;
    s_ += "\n" + indent();
  }
  Json& raw(const std::string& v) {
    sep();
    s_ += v;
    return *this;
  }
  std::string indent() const { return std::string(first_.size() * 2, ' '); }
  static std::string quote(const std::string& k) {
    std::string q = "\"";
    for (char c : k) {
      if (c == '"' || c == '\\') q += '\\';
      if (c == '\n') {
        q += "\\n";
        continue;
      }
      q += c;
    }
    return q + "\"";
  }
  std::string s_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

void write_summary_json(const std::filesystem::path& file, const ReplaySummary& s, const EngineConfig& config,
                        const ReplayInput& input, const Engine& engine);

}  // namespace motioncue::report
