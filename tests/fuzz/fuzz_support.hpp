#pragma once
// Shared by the libFuzzer harnesses: a private scratch folder per process (the loaders read
// files, so an input is written to one; /dev/shm when there is one), with the shipped
// config/ sub-folders linked in so that an engine file's relative paths resolve.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "motioncue/param_error.hpp"

namespace motioncue::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    const fs::path d = base / ("motioncue_fuzz_" + std::to_string(getpid()));
    fs::create_directories(d);
    for (const char* sub : {"platforms", "cueing", "vehicles", "servo", "scenarios"}) {
      std::error_code ec;
      fs::create_directory_symlink(fs::path(MOTIONCUE_SOURCE_CONFIG_DIR) / sub, d / sub, ec);
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch(), ec);
    });
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_input(const char* name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path f = scratch() / name;
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return f;
}

/// Runs a loader: a ConfigError is the expected answer to bad input; any other exception is
/// a finding (printed, then abort() so that libFuzzer keeps the input).
template <class F>
void expect_config_errors_only(F&& f) {
  try {
    f();
  } catch (const ConfigError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a ConfigError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace motioncue::fuzz
