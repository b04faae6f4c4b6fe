#pragma once
/// \file
/// The daemon's log replayed as a stream (`motioncue replay --lcm-log`): events are read one
/// at a time and each logged command is replayed once the log has been read a little past it
/// (kLagCommands, for samples logged just after the command that used them), so memory does
/// not depend on the log's length. The same replay as replay_lcm_log(core, read_lcm_log(...)),
/// except that a command finds its sample only among the kWindowSamples vehicle states logged
/// last (the whole-log reader keeps every one). Offline; throws on bad files.

#include <filesystem>
#include <functional>
#include <memory>

#include "motioncue/daemon/lcm_log.hpp"

namespace motioncue {

class LcmLogStream {
 public:
  static constexpr std::size_t kLagCommands = 2048;
  static constexpr std::size_t kWindowSamples = 65536;

  /// Opens the log (throws ConfigError when it is missing or not an LCM log) and estimates
  /// its commands from the first events and the file's size.
  LcmLogStream(const std::filesystem::path& file, const DaemonParams& params, double gravity = 9.81);
  ~LcmLogStream();
  LcmLogStream(const LcmLogStream&) = delete;
  LcmLogStream& operator=(const LcmLogStream&) = delete;

  /// The number of actuator commands, estimated (exact for a log read to its end).
  std::size_t expected_commands() const noexcept { return expected_; }
  /// Replays every command through `core`; `each` as replay_lcm_log's. Once only.
  LogReplayResult replay(MotionCore& core, const std::function<void(const EngineOutput&, double)>& each = {});
  /// After replay(): distinct vehicle samples, undecodable events.
  long samples() const noexcept { return samples_; }
  long decode_errors() const noexcept { return decode_errors_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t expected_ = 0;
  long samples_ = 0, decode_errors_ = 0;
};

}  // namespace motioncue
