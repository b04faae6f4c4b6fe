// libFuzzer harness of the LCM-log reader (our reader of lcm-logger's format and the
// decoding of vehicle states, commands and feedback), then, for a log of a few commands,
// the replay that compares them (tick gaps, missing samples) on a fresh motion core; and the
// same bytes as a file through the streaming replay (`motioncue replay --lcm-log`).
#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/daemon/lcm_log.hpp"
#include "motioncue/daemon/lcm_log_stream.hpp"

using namespace motioncue;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const DaemonConfig dc = [] {
    DaemonConfig c = load_daemon_config(std::filesystem::path(MOTIONCUE_SOURCE_CONFIG_DIR) / "motioncue.toml");
    c.engine.plant_enabled = false;  // the replay's comparison, not the plant, is under test
    return c;
  }();
  if (size > 1024 * 1024) return -1;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  LcmLog log;
  try {
    log = read_lcm_log(in, "input.lcm", dc.daemon, 9.81);
  } catch (const ConfigError&) {
    return 0;
  }
  if (!log.commands.empty() && log.commands.size() <= 16) {
    MotionCore core(dc.engine, dc.daemon);
    (void)replay_lcm_log(core, log);
  }
  // The streaming reader, on a file (one per process, rewritten per input).
  static const std::string path = [] {
    std::string name = (std::filesystem::temp_directory_path() / "motioncue_fuzz_lcm_log_XXXXXX").string();
    const int fd = ::mkstemp(name.data());
    if (fd >= 0) ::close(fd);
    return name;
  }();
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    const bool written = std::fwrite(data, 1, size, f) == size;
    std::fclose(f);
    if (!written) return 0;
  }
  try {
    LcmLogStream stream(path, dc.daemon, 9.81);
    if (stream.expected_commands() <= 16) {
      MotionCore core(dc.engine, dc.daemon);
      (void)stream.replay(core);
    }
  } catch (const ConfigError&) {
  }
  return 0;
}
