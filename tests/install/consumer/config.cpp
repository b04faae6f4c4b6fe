// motioncue::config: default_engine_config_path() from a program of one's own. Without
// MOTIONCUE_CONFIG_DIR (and no config beside this program) it must say what a library
// caller can do, not name a command-line flag only; with it, it finds the installed file.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <motioncue/config/engine_config.hpp>
#include <motioncue/param_error.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;  // argv[1]: the installed config folder
  ::unsetenv("MOTIONCUE_CONFIG_DIR");
  try {
    const auto p = motioncue::default_engine_config_path();
    // Only if the prefix motioncue was configured for holds a configuration (not in CI).
    std::printf("consumer_config: found %s without MOTIONCUE_CONFIG_DIR\n", p.c_str());
  } catch (const motioncue::ConfigError& e) {
    const std::string m = e.what();
    std::printf("consumer_config: %s\n", m.c_str());
    if (m.find("load_engine_config()") == std::string::npos || m.find("MOTIONCUE_CONFIG_DIR") == std::string::npos) return 1;
  }
  ::setenv("MOTIONCUE_CONFIG_DIR", argv[1], 1);
  const motioncue::EngineConfig c = motioncue::load_engine_config(motioncue::default_engine_config_path());
  std::printf("consumer_config: %s, tick %.4f s\n", c.file.c_str(), c.dt);
  return c.dt > 0.0 ? 0 : 1;
}
