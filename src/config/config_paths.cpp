#include "motioncue/config/config_paths.hpp"

#include <unistd.h>

#include <array>
#include <cstdlib>

#include "motioncue/param_error.hpp"

namespace motioncue {

namespace fs = std::filesystem;

fs::path default_config_dir() {
  if (const char* env = std::getenv("MOTIONCUE_CONFIG_DIR"); env && *env) {
    if (fs::is_directory(env)) return env;
    throw ConfigError(env, 0, "MOTIONCUE_CONFIG_DIR", "is set but is not a folder");
  }
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n > 0) {
    const fs::path exe(std::string(buf.data(), std::size_t(n)));
    const fs::path dir = exe.parent_path().parent_path() / "share" / "motioncue" / "config";
    if (fs::is_directory(dir)) return dir;
  }
  throw ConfigError("", 0, "",
                    "cannot find the shipped configuration (looked for <exe>/../share/motioncue/config); "
                    "pass --config/--platform or set MOTIONCUE_CONFIG_DIR");
}

fs::path default_config_file(const fs::path& relative) {
  const fs::path p = default_config_dir() / relative;
  if (!fs::is_regular_file(p)) throw ConfigError(p.string(), 0, "", "shipped configuration file is missing");
  return p;
}

}  // namespace motioncue
