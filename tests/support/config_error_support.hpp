#pragma once
// The bad-config tests' one pattern: take a shipped config file, replace one piece of its
// text, load it with the loader under test, and return the ConfigError it must raise (whose
// file must be the modified file's path, also named in the message).

#include <catch2/catch.hpp>

#include <string>

#include "motioncue/param_error.hpp"
#include "support/test_support.hpp"

namespace motioncue::test {

/// `rel` is relative to config/; `from` must occur in it; `load(path)` must throw.
template <class Load>
ConfigError load_modified_config(const std::string& rel, const std::string& from, const std::string& to, Load load) {
  std::string text = read_file(config_dir() / rel);
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  text.replace(pos, from.size(), to);
  TempDir dir;
  const auto file = dir.path / "bad.toml";
  write_file(file, text);
  try {
    (void)load(file);
  } catch (const ConfigError& e) {
    CHECK(e.file() == file.string());
    CHECK(std::string(e.what()).find(file.string()) != std::string::npos);
    return e;
  }
  FAIL("no ConfigError for: " << to);
  throw;  // unreachable: FAIL throws
}

}  // namespace motioncue::test
