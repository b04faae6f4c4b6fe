#include "motioncue/daemon/lcm_log_stream.hpp"

#include <deque>
#include <fstream>
#include <unordered_map>

#include "daemon/lcm_log_detail.hpp"
#include "motioncue/daemon/lcm_eventlog_reader.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

struct LcmLogStream::Impl {
  std::filesystem::path file;
  DaemonParams params;
  double gravity;
  std::ifstream in;
  bool done = false;
};

// The log is read with our own reader of lcm-logger's format (lcm_eventlog_reader.hpp: each
// header checked against the bytes left before anything is read; a truncated or corrupt log
// is a ConfigError naming the byte offset), as read_lcm_log reads it.
namespace {
constexpr std::int64_t kMaxEventData = 64 * 1024;  // our messages are fixed-size, under 1 KiB

ConfigError no_commands(const std::filesystem::path& file, const DaemonParams& params, long decode_errors) {
  return ConfigError(file.string(), 0, "",
                     "holds no actuator command (actuator_command_t on " + params.actuator_channel + ", " +
                         std::to_string(decode_errors) +
                         " undecodable events): replaying a log needs the daemon's own commands; record its traffic "
                         "with lcm-logger while it runs");
}
}  // namespace

LcmLogStream::LcmLogStream(const std::filesystem::path& file, const DaemonParams& params, double gravity)
    : impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::is_regular_file(file)) throw ConfigError(file.string(), 0, "", "no such LCM log file");
  impl_->file = file;
  impl_->params = params;
  impl_->gravity = gravity;
  // The estimate: commands among the first 4096 events, scaled by the file's size.
  std::ifstream head(file, std::ios::binary);
  if (!head) throw ConfigError(file.string(), 0, "", "cannot open the LCM log");
  LcmEventlogReader reader(head, file.string());
  LcmEventlogReader::Event e;
  long commands = 0;
  bool whole = true;
  const auto none = [](const std::string&) { return false; };
  while (reader.next(e, none, kMaxEventData)) {
    if (e.channel == params.actuator_channel) ++commands;
    if (reader.events() >= 4096) {
      whole = false;
      break;
    }
  }
  if (reader.events() == 0) throw ConfigError(file.string(), 0, "", "is empty: not an LCM log");
  if (whole && commands == 0) throw no_commands(file, params, 0);  // before any report folder is made
  const auto at = static_cast<long long>(head.tellg());
  std::error_code ec;
  const double size = double(std::filesystem::file_size(file, ec));
  expected_ = whole || at <= 0 ? std::size_t(commands) : std::size_t(double(commands) * size / double(at));
  impl_->in.open(file, std::ios::binary);
  if (!impl_->in) throw ConfigError(file.string(), 0, "", "cannot open the LCM log");
}

LcmLogStream::~LcmLogStream() = default;

LogReplayResult LcmLogStream::replay(MotionCore& core, const std::function<void(const EngineOutput&, double)>& each) {
  Impl& d = *impl_;
  if (d.done) throw std::logic_error("LcmLogStream::replay() runs once");
  LogReplayResult r;
  detail::LogReplayStep replayer;
  std::unordered_map<std::int64_t, VehicleState> samples;  // the last kWindowSamples, by seq
  std::deque<std::int64_t> order;                           // their seqs, oldest first
  std::deque<LoggedCommand> pending;                        // read, not yet replayed
  std::optional<LegVector> start_lengths;
  bool started = false;
  const auto replay_front = [&] {
    const LoggedCommand& c = pending.front();
    if (!started) {
      replayer.start(core, c, start_lengths);
      started = true;
    }
    const auto it = c.input_seq >= 0 ? samples.find(c.input_seq) : samples.end();
    replayer.step(core, c, it == samples.end() ? nullptr : &it->second, r, each);
    pending.pop_front();
  };
  bool any_command = false;
  LcmEventlogReader reader(d.in, d.file.string());
  LcmEventlogReader::Event e;
  const auto ours = [&](const std::string& c) {
    return c == d.params.vehicle_channel || c == d.params.actuator_channel ||
           (c == d.params.feedback_channel && !any_command);
  };
  while (reader.next(e, ours, kMaxEventData)) {
    const bool vehicle = e.channel == d.params.vehicle_channel, actuator = e.channel == d.params.actuator_channel,
               feedback = e.channel == d.params.feedback_channel && !any_command;
    if (!(vehicle || actuator || feedback)) continue;
    if (e.skipped) {  // one of our channels, larger than any of our messages
      ++decode_errors_;
      continue;
    }
    const int n = int(e.data.size());
    if (vehicle) {
      std::int64_t seq = 0;
      if (const auto v = detail::decode_vehicle_state(e.data.data(), n, d.gravity, seq)) {
        if (samples.emplace(seq, *v).second) {  // the first of duplicates, as the daemon accepted it
          ++samples_;
          order.push_back(seq);
          if (order.size() > kWindowSamples) {
            samples.erase(order.front());
            order.pop_front();
          }
        }
      } else {
        ++decode_errors_;
      }
    } else if (feedback) {
      if (const auto L = detail::decode_feedback_lengths(e.data.data(), n)) start_lengths = *L;
    } else {
      if (const auto c = detail::decode_actuator_command(e.data.data(), n)) {
        any_command = true;
        pending.push_back(*c);
        if (pending.size() > kLagCommands) replay_front();
      } else {
        ++decode_errors_;
      }
    }
  }
  d.done = true;
  d.in.close();
  if (!any_command) throw no_commands(d.file, d.params, decode_errors_);
  while (!pending.empty()) replay_front();
  expected_ = std::size_t(r.ticks);
  return r;
}

}  // namespace motioncue
