#include "motioncue/daemon/lcm_log_stream.hpp"

#include <lcm/eventlog.h>

#include <cstdio>
#include <deque>
#include <unordered_map>

#include "daemon/lcm_log_detail.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

struct LcmLogStream::Impl {
  std::filesystem::path file;
  DaemonParams params;
  double gravity;
  lcm_eventlog_t* log = nullptr;
  ~Impl() {
    if (log) lcm_eventlog_destroy(log);
  }
};

LcmLogStream::LcmLogStream(const std::filesystem::path& file, const DaemonParams& params, double gravity)
    : impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::is_regular_file(file)) throw ConfigError(file.string(), 0, "", "no such LCM log file");
  impl_->file = file;
  impl_->params = params;
  impl_->gravity = gravity;
  // The estimate: commands among the first 4096 events, scaled by the file's size.
  lcm_eventlog_t* head = lcm_eventlog_create(file.c_str(), "r");
  if (!head) throw ConfigError(file.string(), 0, "", "cannot open as an LCM log");
  long events = 0, commands = 0;
  while (events < 4096) {
    lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(head);
    if (!e) break;
    ++events;
    if (std::string(e->channel, std::size_t(e->channellen)) == params.actuator_channel) ++commands;
    lcm_eventlog_free_event(e);
  }
  const long at = std::ftell(head->f);
  const bool whole = events < 4096;
  lcm_eventlog_destroy(head);
  if (events == 0) throw ConfigError(file.string(), 0, "", "is empty or not an LCM log");
  std::error_code ec;
  const double size = double(std::filesystem::file_size(file, ec));
  expected_ = whole || at <= 0 ? std::size_t(commands) : std::size_t(double(commands) * size / double(at));
  impl_->log = lcm_eventlog_create(file.c_str(), "r");
  if (!impl_->log) throw ConfigError(file.string(), 0, "", "cannot open as an LCM log");
}

LcmLogStream::~LcmLogStream() = default;

LogReplayResult LcmLogStream::replay(MotionCore& core, const std::function<void(const EngineOutput&, double)>& each) {
  Impl& d = *impl_;
  if (!d.log) throw std::logic_error("LcmLogStream::replay() runs once");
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
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(d.log)) {
    const std::string channel(e->channel, std::size_t(e->channellen));
    if (channel == d.params.vehicle_channel) {
      std::int64_t seq = 0;
      if (const auto v = detail::decode_vehicle_state(e->data, int(e->datalen), d.gravity, seq)) {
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
    } else if (channel == d.params.feedback_channel && !any_command) {
      if (const auto L = detail::decode_feedback_lengths(e->data, int(e->datalen))) start_lengths = *L;
    } else if (channel == d.params.actuator_channel) {
      if (const auto c = detail::decode_actuator_command(e->data, int(e->datalen))) {
        any_command = true;
        pending.push_back(*c);
        if (pending.size() > kLagCommands) replay_front();
      } else {
        ++decode_errors_;
      }
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(d.log);
  d.log = nullptr;
  if (!any_command) throw std::runtime_error("the log holds no actuator commands");
  while (!pending.empty()) replay_front();
  expected_ = std::size_t(r.ticks);
  return r;
}

}  // namespace motioncue
