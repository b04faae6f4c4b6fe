// Issue 20: `motioncue replay --lcm-log` on malformed logs. lcm-logger's format is read by our
// own reader: a header claiming 2 GiB of data (LCM 1.3.1 calloc'ed it, got NULL and read
// into it: SIGSEGV), a truncated last event (LCM dropped it silently), garbage between
// events, and ticks spanning the int64 range (signed overflow counting the gaps).
#include <catch2/catch.hpp>

#include <climits>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "motioncue/actuator_command_t.hpp"
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/daemon/lcm_log.hpp"
#include "motioncue/vehicle_state_t.hpp"
#include "support/lcm_log_bytes.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

namespace {
using test::lcm_log_event;
template <class Msg>
std::string encoded(const Msg& m) {
  std::string b(std::size_t(m.getEncodedSize()), '\0');
  m.encode(b.data(), 0, int(b.size()));
  return b;
}
std::string command(std::int64_t tick) {
  actuator_command_t c{};
  c.tick = tick;
  c.input_seq = -1;
  c.state = std::int8_t(BaseState::Parked);
  for (int i = 0; i < 6; ++i) c.length_m[i] = 1.2;
  return encoded(c);
}
std::string vehicle(std::int64_t seq) {
  vehicle_state_t v{};
  v.seq = seq;
  v.utime = 1000 * seq;
  return encoded(v);
}
const DaemonParams kDp;
LcmLog read(const std::string& bytes) {
  std::istringstream in(bytes);
  return read_lcm_log(in, "test.lcm", kDp);
}
std::string valid_log(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    s += lcm_log_event(2 * i, kDp.vehicle_channel, vehicle(i));
    s += lcm_log_event(2 * i + 1, kDp.actuator_channel, command(i));
  }
  return s;
}
}  // namespace

TEST_CASE("lcm log: our reader reads what lcm-logger writes", "[daemon][lcm][hardening]") {
  const LcmLog log = read(valid_log(5) + lcm_log_event(10, "SOMEONE_ELSE", std::string(100000, 'x')));
  CHECK(log.samples.size() == 5);
  CHECK(log.commands.size() == 5);
  CHECK(log.decode_errors == 0);
  CHECK(log.commands.back().tick == 4);
}

TEST_CASE("lcm log: a header claiming 2 GiB of data is refused with its byte offset, nothing allocated", "[daemon][lcm][hardening]") {
  const std::string good = valid_log(3);
  for (const std::string& channel : {kDp.actuator_channel, std::string("OTHER")}) {
    INFO(channel);
    try {
      read(good + lcm_log_event(6, channel, "abcd", 0x7fffffff));
      FAIL("no error");
    } catch (const ConfigError& e) {
      CHECK(e.file() == "test.lcm");
      CHECK_THAT(e.what(), Catch::Contains("byte offset " + std::to_string(good.size())) &&
                               Catch::Contains("event 7 is cut short") && Catch::Contains("2147483647"));
    }
  }
  CHECK_THROWS_WITH(read(good + lcm_log_event(6, kDp.actuator_channel, "", 0x80000000u)), Catch::Contains("-2147483648 bytes"));
  CHECK_THROWS_WITH(read(lcm_log_event(0, std::string(300, 'c'), "")), Catch::Contains("channel name of 300 bytes"));
}

TEST_CASE("lcm log: a truncated last event, or garbage after the events, is an error naming the offset", "[daemon][lcm][hardening]") {
  const std::string good = valid_log(4);
  const std::string last = lcm_log_event(8, kDp.actuator_channel, command(4));
  // Cut inside the data, inside the header, and one byte short: all refused (LCM dropped them).
  for (const std::size_t keep : {last.size() - 1, last.size() / 2, std::size_t(10)}) {
    INFO(keep);
    CHECK_THROWS_WITH(read(good + last.substr(0, keep)),
                      Catch::Contains("byte offset " + std::to_string(good.size())) && Catch::Contains("cut short") &&
                          Catch::Contains("truncate -s " + std::to_string(good.size())) && Catch::Contains("8 complete events"));
  }
  CHECK_THROWS_WITH(read(good + std::string(40, '\x55')), Catch::Contains("byte offset " + std::to_string(good.size())) &&
                                                              Catch::Contains("corrupt"));
  CHECK_THROWS_WITH(read("not a log at all, just some text"), Catch::Contains("byte offset 0") && Catch::Contains("not an LCM log"));
  CHECK_THROWS_WITH(read(""), Catch::Contains("empty"));
}

TEST_CASE("lcm log: an oversized event of our channels, or a command with an unknown state, is undecodable", "[daemon][lcm][hardening]") {
  actuator_command_t c{};
  c.state = 77;
  const LcmLog log = read(valid_log(2) + lcm_log_event(4, kDp.actuator_channel, std::string(70000, '\0')) +
                          lcm_log_event(5, kDp.actuator_channel, encoded(c)));
  CHECK(log.commands.size() == 2);
  CHECK(log.decode_errors == 2);
}

TEST_CASE("lcm log: ticks spanning the int64 range are counted without overflow", "[daemon][lcm][hardening]") {
  // Before: std::abs(c.tick - prev_tick - 1) overflowed (undefined behaviour).
  const DaemonConfig dc = load_daemon_config(test::config_dir() / "motioncue.toml");
  std::string s;
  const std::int64_t lo = std::numeric_limits<std::int64_t>::min(), hi = std::numeric_limits<std::int64_t>::max();
  long n = 0;
  for (const std::int64_t t : {lo, hi, lo, std::int64_t(0), std::int64_t(1)}) s += lcm_log_event(n++, dc.daemon.actuator_channel, command(t));
  std::istringstream in(s);
  const LcmLog log = read_lcm_log(in, "ticks.lcm", dc.daemon);
  REQUIRE(log.commands.size() == 5);
  MotionCore core(dc.engine, dc.daemon);
  const LogReplayResult r = replay_lcm_log(core, log);
  CHECK(r.ticks == 5);
  CHECK(r.tick_gaps == LONG_MAX);  // saturated
  // Small gaps are exact: 0, 1, 5 (2, 3, 4 missing), 4 (back: |4 − 6| = 2).
  s.clear();
  n = 0;
  for (const std::int64_t t : {0, 1, 5, 4}) s += lcm_log_event(n++, dc.daemon.actuator_channel, command(t));
  std::istringstream in2(s);
  MotionCore core2(dc.engine, dc.daemon);
  CHECK(replay_lcm_log(core2, read_lcm_log(in2, "gaps.lcm", dc.daemon)).tick_gaps == 3 + 2);
}
