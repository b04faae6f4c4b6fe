#include "motioncue/config/config_paths.hpp"

#include <unistd.h>

#include <array>
#include <cstdlib>

#include "motioncue/param_error.hpp"

#ifndef MOTIONCUE_INSTALL_CONFIG_DIR
#define MOTIONCUE_INSTALL_CONFIG_DIR ""
#endif

namespace motioncue {

namespace fs = std::filesystem;

fs::path default_config_dir() {
  if (const char* env = std::getenv("MOTIONCUE_CONFIG_DIR"); env && *env) {
    if (fs::is_directory(env)) return env;
    throw ConfigError(env, 0, "MOTIONCUE_CONFIG_DIR",
                      "is set but is not a folder; set it to the folder holding motioncue.toml "
                      "(installed: <prefix>/share/motioncue/config), or unset it");
  }
  std::string tried = "$MOTIONCUE_CONFIG_DIR (not set)";
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n > 0) {
    const fs::path exe(std::string(buf.data(), std::size_t(n)));
    const fs::path dir = exe.parent_path().parent_path() / "share" / "motioncue" / "config";
    if (fs::is_directory(dir)) return dir;
    tried += ", " + dir.string() + " (beside this program)";
  }
  if (const fs::path installed = MOTIONCUE_INSTALL_CONFIG_DIR; !installed.empty()) {
    if (fs::is_directory(installed)) return installed;
    tried += ", " + installed.string() + " (the install prefix motioncue was built for)";
  }
  throw ConfigError("", 0, "",
                    "cannot find motioncue's shipped configuration; tried " + tried +
                        ". From your own program: pass the engine file to load_engine_config() (for example "
                        "<prefix>/share/motioncue/config/motioncue.toml), or set MOTIONCUE_CONFIG_DIR to the folder "
                        "holding motioncue.toml; the motioncue tools also take --config (and --platform)");
}

fs::path default_config_file(const fs::path& relative) {
  const fs::path p = default_config_dir() / relative;
  if (!fs::is_regular_file(p))
    throw ConfigError(p.string(), 0, "", "shipped configuration file is missing (is MOTIONCUE_CONFIG_DIR the right folder?)");
  return p;
}

}  // namespace motioncue
