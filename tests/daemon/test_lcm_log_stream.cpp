// The streaming log replay (LcmLogStream, `motioncue replay --lcm-log`) against the
// whole-log reader and replay (read_lcm_log + replay_lcm_log): the same ticks, the same
// engine outputs to the bit, with samples logged before and shortly after their command.
#include <catch2/catch.hpp>
#include <lcm/eventlog.h>
#include <unistd.h>

#include <filesystem>

#include "motioncue/actuator_command_t.hpp"
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/daemon/lcm_log.hpp"
#include "motioncue/daemon/lcm_log_stream.hpp"
#include "motioncue/vehicle_state_t.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

namespace {

template <class Msg>
void write(lcm_eventlog_t* log, long& n, const std::string& channel, const Msg& m) {
  std::vector<std::uint8_t> b(std::size_t(m.getEncodedSize()));
  m.encode(b.data(), 0, int(b.size()));
  lcm_eventlog_event_t e{};
  e.eventnum = n++;
  e.timestamp = 1000 * n;
  e.channellen = std::int32_t(channel.size());
  e.datalen = std::int32_t(b.size());
  e.channel = const_cast<char*>(channel.c_str());
  e.data = b.data();
  REQUIRE(lcm_eventlog_write_event(log, &e) == 0);
}

}  // namespace

TEST_CASE("lcm log stream: the streamed replay is the whole-log replay", "[daemon][lcm]") {
  const DaemonConfig dc = load_daemon_config(test::config_dir() / "motioncue.toml");
  const std::string file =
      (std::filesystem::temp_directory_path() / ("motioncue_stream_" + std::to_string(getpid()) + ".lcm")).string();
  lcm_eventlog_t* log = lcm_eventlog_create(file.c_str(), "w");
  REQUIRE(log);
  long n = 0;
  const int ticks = 6000;  // more than LcmLogStream::kLagCommands: commands replayed while reading
  for (int t = 0; t < ticks; ++t) {
    const int seq = t / 4;  // a 250 Hz sender
    vehicle_state_t v{};
    v.seq = seq;
    v.utime = 4000 * std::int64_t(seq);
    v.accel_mps2[0] = 2.0 * std::sin(1e-3 * t);
    v.angular_velocity_radps[2] = 0.1 * std::sin(2e-3 * t);
    // Most samples are logged before their first command, every seventh 30 events after it.
    const bool late = seq % 7 == 3;
    if (t % 4 == 0 && !late) write(log, n, dc.daemon.vehicle_channel, v);
    actuator_command_t c{};
    c.tick = t;
    c.input_seq = seq;
    c.state = t < 100 ? 1 : 2;  // engaging, then engaged
    c.cue_gain = std::min(1.0, t / 1000.0);
    write(log, n, dc.daemon.actuator_channel, c);
    if (t % 4 == 0 && late) {
      for (int k = 0; k < 30; ++k) {  // other traffic in between
        vehicle_state_t other{};
        other.seq = 1000000 + n;
        write(log, n, "OTHER_CHANNEL", other);
      }
      write(log, n, dc.daemon.vehicle_channel, v);
    }
  }
  lcm_eventlog_destroy(log);

  std::vector<LegVector> whole, streamed;
  MotionCore a(dc.engine, dc.daemon);
  const LcmLog read = read_lcm_log(file, dc.daemon, 9.81);
  const LogReplayResult ra = replay_lcm_log(a, read, [&](const EngineOutput& o, double) { whole.push_back(o.legs_command.length); });
  MotionCore b(dc.engine, dc.daemon);
  LcmLogStream stream(file, dc.daemon, 9.81);
  CHECK(stream.expected_commands() == Approx(ticks).epsilon(0.1));
  const LogReplayResult rb = stream.replay(b, [&](const EngineOutput& o, double) { streamed.push_back(o.legs_command.length); });
  std::filesystem::remove(file);
  CHECK(rb.ticks == ticks);
  CHECK(rb.ticks == ra.ticks);
  CHECK(rb.tick_gaps == ra.tick_gaps);
  CHECK(rb.missing_samples == 0);
  CHECK(ra.missing_samples == 0);
  CHECK(rb.max_length_diff == ra.max_length_diff);
  CHECK(stream.samples() == long(read.samples.size()));
  REQUIRE(whole.size() == streamed.size());
  bool same = true;
  for (std::size_t i = 0; i < whole.size(); ++i) same = same && whole[i] == streamed[i];
  CHECK(same);
  // The platform moved: the samples reached the engine.
  double excursion = 0.0;
  for (const auto& l : whole) excursion = std::max(excursion, (l - whole.front()).cwiseAbs().maxCoeff());
  CHECK(excursion > 1e-3);
}
