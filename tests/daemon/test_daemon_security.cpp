// The daemon in-process over memq:// — issue 13: sessions and sequences, the source fixed
// at ENGAGE, FAULT_INPUT_INVALID, every NaN rejected, specific force, acknowledgements and
// the audit log, the rate-limited log, publisher drops, start-up without a step, HMAC.
#include <catch2/catch.hpp>

#include <cstdio>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "daemon/daemon_harness.hpp"
#include "motioncue/version.hpp"
#include "motioncue/vehicle/specific_force.hpp"

using namespace motioncue;
using test::DaemonHarness;
using test::HarnessOptions;
using St = platform_status_t;
using Cmd = actuator_command_t;

namespace {
vehicle_state_t weave(std::int64_t seq, double t) {
  return DaemonHarness::sample(seq, t, 1.5 * std::sin(0.8 * t), 2.0 * std::sin(1.1 * t), 0.1 * std::sin(1.1 * t));
}
void engage(DaemonHarness& h) {
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5 && s.state == int(St::PARKED); }));
  const auto id = h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_ack(id) == int(St::ACCEPTED));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
}
std::string read_file(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
long count_lines(const std::string& s, const std::string& needle) {
  long n = 0;
  for (std::size_t at = s.find(needle); at != std::string::npos; at = s.find(needle, at + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("daemon: a sender restart (new session at seq 0) fades out and in, counted once, never locks out", "[daemon][memq][session]") {
  DaemonHarness h;
  std::atomic<std::int64_t> session{1001};
  std::atomic<std::int64_t> seq_base{0};
  h.feed([&](std::int64_t seq, double t) {
    vehicle_state_t v = weave(seq - seq_base, t);
    v.session_id = session;
    return v;
  });
  engage(h);
  REQUIRE(h.wait_status([](const St& s) { return s.cue_gain > 0.99; }, 3.0));
  // The sender restarts: a new session, its seq from 0 again (the old daemon locked out).
  seq_base = h.commands().back().input_seq + 1;
  session = 2002;
  REQUIRE(h.wait_status([](const St& s) { return s.session_restarts == 1; }));
  REQUIRE(h.wait_command([](const Cmd& c) { return c.state == int(St::ENGAGED) && c.cue_gain == 0.0; }, 2.0));
  REQUIRE(h.wait_command([](const Cmd& c) { return c.state == int(St::ENGAGED) && c.cue_gain == 1.0; }, 2.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const St s = h.last_status();
  INFO(h.describe());
  CHECK(s.state == int(St::ENGAGED));
  CHECK(s.session_restarts == 1);
  CHECK(s.engaged_session_id == 2002);
  CHECK(s.inputs_out_of_order == 0);
  h.check_commands();
}

TEST_CASE("daemon: one packet with seq INT64_MAX, or far ahead within the window, does not lock the vehicle out", "[daemon][memq][session]") {
  DaemonHarness h;
  h.feed(weave);
  engage(h);
  const std::int64_t now_seq = h.commands().back().input_seq;
  for (const std::int64_t spoof : {std::numeric_limits<std::int64_t>::max(), now_seq + 900}) {
    vehicle_state_t v = DaemonHarness::sample(spoof, 0.0, 30.0);
    h.publish(h.dp.vehicle_channel, v);
  }
  // The honest sender goes on and is taken again; the platform stays engaged.
  REQUIRE(h.wait_status([](const St& s) { return s.seq_relocks >= 1; }, 3.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  INFO(h.describe());
  const St s = h.last_status();
  CHECK(s.state == int(St::ENGAGED));
  CHECK(s.faults == 0);
  CHECK(s.input_age_s < 0.1);
  h.check_commands();
}

TEST_CASE("daemon: the source is fixed at ENGAGE: a second source never takes over, the platform parks", "[daemon][memq][source]") {
  DaemonHarness h;
  h.feed(weave);
  engage(h);
  std::atomic<bool> other{true};
  std::thread intruder([&] {
    for (std::int64_t i = 0; other; ++i) {
      vehicle_state_t v = DaemonHarness::sample(1000000000 + i, 0.01 * i, 8.0, -8.0, 1.0);
      v.source_id = 99;
      v.session_id = 4;
      h.publish(h.dp.vehicle_channel, v);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  h.stop_feeding();  // the engaged source falls silent while the other keeps publishing
  REQUIRE(h.wait_state(BaseState::Fault, 4.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  other = false;
  intruder.join();
  const St s = h.last_status();
  INFO(h.describe());
  CHECK((s.faults & int(St::FAULT_INPUT_TIMEOUT)) != 0);
  CHECK(s.inputs_foreign > 50);
  // No command ever cued a sample of the other source (its seqs are 1e9 and up): ENGAGED
  // never came back. (Once parked in FAULT the gate may take the other source as input:
  // only an operator's RESET and ENGAGE would cue it.)
  for (const auto& c : h.commands())
    if (c.state == int(St::ENGAGED) || c.state == int(St::ENGAGING)) REQUIRE(c.input_seq < 1000000000);
  h.check_commands();
}

TEST_CASE("daemon: an allow-list of source_ids", "[daemon][memq][source]") {
  HarnessOptions o;
  o.edit = [](DaemonParams& d) { d.allowed_source_ids = {8}; };
  DaemonHarness h(o);
  h.feed(weave);  // source 7
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_source_not_allowed > 20; }));
  CHECK(h.last_status().inputs_accepted == 0);
}

TEST_CASE("daemon: a NaN in any field is rejected, whatever the flags say", "[daemon][memq][input]") {
  DaemonHarness h;
  h.feed([](std::int64_t seq, double t) {
    vehicle_state_t v = weave(seq, t);
    v.has_angular_accel = 0;
    if (seq % 3 == 1) v.angular_accel_radps2[2] = std::numeric_limits<double>::quiet_NaN();  // "unused", still NaN
    if (seq % 3 == 2) v.specific_force_mps2[0] = std::numeric_limits<double>::infinity();    // accel_kind = ACCELERATION
    return v;
  });
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 10 && s.inputs_rejected > 20; }));
  const St s = h.last_status();
  // Two of three samples rejected.
  CHECK(double(s.inputs_rejected) / double(s.inputs_accepted + s.inputs_rejected) == Approx(2.0 / 3.0).margin(0.1));
}

TEST_CASE("daemon: FAULT_INPUT_INVALID when the cued source sends only invalid samples", "[daemon][memq][input]") {
  DaemonHarness h;
  std::atomic<bool> broken{false};
  h.feed([&](std::int64_t seq, double t) {
    vehicle_state_t v = weave(seq, t);
    if (broken) v.accel_mps2[0] = std::numeric_limits<double>::quiet_NaN();
    return v;
  });
  engage(h);
  broken = true;
  REQUIRE(h.wait_state(BaseState::Fault, 4.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const St s = h.last_status();
  INFO(h.describe());
  CHECK((s.faults & int(St::FAULT_INPUT_INVALID)) != 0);
  CHECK((s.faults & int(St::FAULT_INPUT_TIMEOUT)) != 0);
  h.check_commands();
}

TEST_CASE("daemon: silence alone is FAULT_INPUT_TIMEOUT, not FAULT_INPUT_INVALID", "[daemon][memq][input]") {
  DaemonHarness h;
  h.feed(weave);
  engage(h);
  h.stop_feeding();
  REQUIRE(h.wait_state(BaseState::Fault, 4.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  CHECK(h.last_status().faults == int(St::FAULT_INPUT_TIMEOUT));
}

TEST_CASE("daemon: two senders claiming one source (a spoofer with its own session) park with FAULT_INPUT_INVALID", "[daemon][memq][session]") {
  DaemonHarness h;
  h.feed(weave);
  engage(h);
  for (int i = 0; i < 20; ++i) {
    vehicle_state_t v = DaemonHarness::sample(i, 0.0, 9.0);
    v.session_id = 666;
    h.publish(h.dp.vehicle_channel, v);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  REQUIRE(h.wait_state(BaseState::Fault, 3.0));
  const St s = h.last_status();
  INFO(h.describe());
  CHECK((s.faults & int(St::FAULT_INPUT_INVALID)) != 0);
  CHECK(s.inputs_stale_session + s.session_restarts >= 3);
  h.check_commands();
}

TEST_CASE("daemon: a specific-force sample is cued as the acceleration it means", "[daemon][memq][input]") {
  DaemonHarness h;
  const double g = h.ec.platform.gravity;
  h.feed([g](std::int64_t seq, double t) {
    vehicle_state_t v = DaemonHarness::sample(seq, t);
    v.accel_kind = vehicle_state_t::SPECIFIC_FORCE;
    v.pitch_rad = -0.05;  // at rest on a slope: zero acceleration, tilted gravity
    const Vector3 f = specific_force_from_acceleration(Vector3(1.0, 0.0, 0.0), 0.0, v.pitch_rad, g);
    for (int k = 0; k < 3; ++k) v.specific_force_mps2[k] = f[k];
    return v;
  });
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 20; }));
  CHECK(h.last_status().inputs_rejected == 0);
  // A specific force of 60 m/s² (an absurd acceleration) is rejected like one.
  h.stop_feeding();
  vehicle_state_t v = DaemonHarness::sample(1000000, 100.0);
  v.accel_kind = vehicle_state_t::SPECIFIC_FORCE;
  v.specific_force_mps2[0] = 60.0;
  v.specific_force_mps2[2] = g;
  h.publish(h.dp.vehicle_channel, v);
  v.accel_kind = 7;  // unknown kind
  v.seq++;
  v.specific_force_mps2[0] = 0.0;
  h.publish(h.dp.vehicle_channel, v);
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_rejected == 2; }));
}

TEST_CASE("daemon: every command is acknowledged by id and written to the audit log, a resend runs once", "[daemon][memq][command]") {
  const std::string audit = (std::filesystem::temp_directory_path() / ("motioncue_audit_" + std::to_string(getpid()) + ".log")).string();
  std::filesystem::remove(audit);
  {
    HarnessOptions o;
    o.audit_log = audit;
    DaemonHarness h(o);
    h.feed(weave);
    REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5 && s.state == int(St::PARKED); }));
    const auto park = h.command(int(engine_command_t::PARK));
    CHECK(h.wait_ack(park) == int(St::REJECTED_STATE));
    const auto bad = h.command(42);
    CHECK(h.wait_ack(bad) == int(St::REJECTED_UNKNOWN));
    engine_command_t e{};
    e.command = engine_command_t::ENGAGE;
    e.command_id = 123456789;
    h.publish(h.dp.command_channel, e);
    CHECK(h.wait_ack(123456789) == int(St::ACCEPTED));
    h.publish(h.dp.command_channel, e);  // the client did not see the ack and sends again
    REQUIRE(h.wait_status([](const St& s) { return s.commands_repeated == 1; }));
    REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
    CHECK(h.last_status().commands_received == 4);
    // The status names the software: "<CMake version> <git describe>", NUL-padded ASCII.
    const St st = h.last_status();
    std::string version;
    for (std::int8_t ch : st.software_version)
      if (ch) version += char(ch);
    CHECK(version == std::string(Daemon::version()).substr(0, sizeof st.software_version - 1));
    CHECK(version.find(' ') != std::string::npos);
    // The library's version and git revision (motioncue/version.hpp), as in summary.json.
    CHECK(version.rfind(std::string(motioncue::version()) + " ", 0) == 0);
    CHECK(std::string(Daemon::version()) == std::string(motioncue::version()) + " " + motioncue::git_revision());
    CHECK(st.software_version[sizeof st.software_version - 1] == 0);
  }
  const std::string log = read_file(audit);
  INFO(log);
  CHECK(count_lines(log, "\n") == 3);
  CHECK(count_lines(log, "command=PARK(2) result=REJECTED_STATE state=PARKED->PARKED") == 1);
  CHECK(count_lines(log, "command=unknown(42) result=REJECTED_UNKNOWN") == 1);
  CHECK(count_lines(log, "id=00000000075bcd15 command=ENGAGE(1) result=ACCEPTED state=PARKED->ENGAGING") == 1);
  CHECK(count_lines(log, "from=in-process") == 3);
  std::filesystem::remove(audit);
}

TEST_CASE("daemon: a command flood is audited in full but logged at a bounded rate", "[daemon][memq][command]") {
  const std::string audit = (std::filesystem::temp_directory_path() / ("motioncue_flood_" + std::to_string(getpid()) + ".log")).string();
  std::filesystem::remove(audit);
  std::FILE* log = std::tmpfile();
  REQUIRE(log);
  const int n = 5000;
  std::int64_t executed = 0;
  {
    HarnessOptions o;
    o.audit_log = audit;
    o.log = log;
    DaemonHarness h(o);
    REQUIRE(h.wait_state(BaseState::Parked));
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) h.command(int(engine_command_t::PARK));  // each rejected in PARKED
    REQUIRE(h.wait_status([&](const St& s) { return s.commands_rejected + s.commands_dropped == n; }));
    executed = h.last_status().commands_rejected;
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("command flood: %d commands in %.2f s\n", n, took);
  }
  std::fflush(log);
  std::rewind(log);
  std::string text;
  char buf[4096];
  while (std::size_t k = std::fread(buf, 1, sizeof buf, log)) text.append(buf, k);
  std::fclose(log);
  const long rejected_lines = count_lines(text, "REJECTED_STATE in state");
  INFO(text.substr(0, 2000));
  CHECK(rejected_lines <= 20 * 10);  // at most 20 a second (the run is far shorter than 10 s)
  CHECK(count_lines(text, "log lines suppressed") >= 1);
  // Every command the loop handled is in the audit log (or counted there as not written).
  const std::string a = read_file(audit);
  long not_written = 0;
  for (std::size_t at = a.find("# "); at != std::string::npos; at = a.find("# ", at + 1)) not_written += std::atol(a.c_str() + at + 2);
  CHECK(count_lines(a, "result=REJECTED_STATE") + not_written == executed);
  CHECK(executed > 0);
  std::filesystem::remove(audit);
}

TEST_CASE("daemon: actuator commands the publisher could not take are counted and visible", "[daemon][memq]") {
  HarnessOptions o;
  o.publisher_stall = 6.0;  // longer than the 4096-command queue
  DaemonHarness h(o);
  REQUIRE(h.wait_status([](const St& s) { return s.publish_queue_drops > 0; }, 10.0));
  // The drop is a gap in tick, as the status says: the commands after it may still be on
  // their way to the harness when the status arrives (a loaded host), so wait for them.
  long gaps = 0;
  for (int tries = 0; tries < 200 && gaps == 0; ++tries) {
    const auto cmds = h.commands();
    for (std::size_t i = 1; i < cmds.size(); ++i) gaps += cmds[i].tick != cmds[i - 1].tick + 1;
    if (gaps == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  CHECK(gaps >= 1);
}

TEST_CASE("daemon: start-up \"feedback\": nothing commanded before the legs are known, then parked from there without a step",
          "[daemon][memq][startup]") {
  HarnessOptions o;
  o.base_feedback = false;
  DaemonHarness h(o);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  CHECK(h.commands().empty());
  CHECK(h.last_status().state == int(St::STARTING));
  const auto ignored = h.command(int(engine_command_t::ENGAGE));
  CHECK(h.wait_ack(ignored) == int(St::REJECTED_STATE));
  // The base stopped mid-stroke, two legs in the guard's margin (outside its usable stroke).
  const auto& lim = h.ec.platform.limits;
  const double lo = h.ec.guard.usable_stroke_min(lim), hi = h.ec.guard.usable_stroke_max(lim);
  LegVector L;
  L << lo - 0.012, 0.5 * (lo + hi), hi + 0.01, 0.5 * (lo + hi) + 0.1, lo + 0.2, hi - 0.05;
  h.start_base(L);
  REQUIRE(h.wait_state(BaseState::Parking, 3.0));
  REQUIRE(h.wait_state(BaseState::Parked, 8.0));
  const auto cmds = h.commands();
  REQUIRE(cmds.size() > 100);
  const double vmax = lim.leg_velocity_max, dt = h.ec.dt;
  for (int k = 0; k < 6; ++k) REQUIRE(std::abs(cmds.front().length_m[k] - L[k]) <= vmax * dt * (1 + 1e-9));
  for (std::size_t i = 1; i < cmds.size(); ++i)
    for (int k = 0; k < 6; ++k) {
      REQUIRE(std::abs(cmds[i].length_m[k] - cmds[i - 1].length_m[k]) <= vmax * dt * (1 + 1e-9));
      REQUIRE(std::abs(cmds[i].velocity_mps[k]) <= vmax * (1 + 1e-12));
      REQUIRE(std::abs(cmds[i].velocity_mps[k] - cmds[i - 1].velocity_mps[k]) <= lim.leg_acceleration_max * dt * (1 + 1e-9));
    }
  for (int k = 0; k < 6; ++k) CHECK(cmds.back().length_m[k] == Approx(h.dp.park_length).margin(1e-4));
}

TEST_CASE("daemon: start-up \"park\": nothing commanded until the first ENGAGE, then from the park position", "[daemon][memq][startup]") {
  HarnessOptions o;
  o.base_feedback = false;
  o.startup = Startup::Park;
  DaemonHarness h(o);
  h.feed(weave);
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK(h.commands().empty());
  CHECK(h.last_status().state == int(St::STARTING));
  const auto id = h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_ack(id) == int(St::ACCEPTED));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  const auto cmds = h.commands();
  REQUIRE(!cmds.empty());
  CHECK(cmds.front().state == int(St::ENGAGING));
  for (int k = 0; k < 6; ++k) CHECK(cmds.front().length_m[k] == Approx(h.dp.park_length).margin(1e-3));
  h.check_commands();
}

TEST_CASE("daemon: with a shared key, unsigned vehicle states and commands are refused, signed ones obeyed", "[daemon][memq][auth]") {
  HarnessOptions o;
  o.auth_key = std::string(32, '\x5a');
  DaemonHarness h(o);
  h.feed(weave);  // signed by the harness
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5 && s.state == int(St::PARKED); }));
  CHECK(h.last_status().auth_required == 1);
  // A spoofer without the key: the engaged source's id, a plausible seq.
  for (int i = 0; i < 30; ++i) h.publish(h.dp.vehicle_channel, DaemonHarness::sample(1000 + i, 0.0, 20.0), /*sign=*/false);
  const auto forged = h.command(int(engine_command_t::ENGAGE), /*sign=*/false);
  CHECK(h.wait_ack(forged) == int(St::REJECTED_AUTH));
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_unauthenticated >= 30; }));
  CHECK(h.last_status().state == int(St::PARKED));
  const auto id = h.command(int(engine_command_t::ENGAGE));
  CHECK(h.wait_ack(id) == int(St::ACCEPTED));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  h.check_commands();
}

TEST_CASE("daemon: a signed command replayed after command_max_age_s is refused", "[daemon][memq][auth]") {
  HarnessOptions o;
  o.auth_key = std::string(40, '\x11');
  DaemonHarness h(o);
  REQUIRE(h.wait_state(BaseState::Parked));
  engine_command_t c{};
  c.command = engine_command_t::PARK;
  c.command_id = 99;
  c.utime = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count() -
            std::int64_t((h.dp.command_max_age + 5.0) * 1e6);
  h.publish(h.dp.command_channel, c);
  CHECK(h.wait_ack(99) == int(St::REJECTED_AUTH));
}

// Issue 20: the arithmetic on a sender's int64 fields has no overflow (undefined behaviour
// the ASan+UBSan build stops at; the Release build wrapped silently): seq INT64_MIN and
// INT64_MAX in turn, and signed commands whose utime is INT64_MIN or INT64_MAX (their age,
// utime − now, overflowed int64).
TEST_CASE("daemon: seq INT64_MIN and INT64_MAX in turn, and signed commands stamped INT64_MIN or INT64_MAX, are refused without overflow",
          "[daemon][memq][session][auth]") {
  HarnessOptions o;
  o.auth_key = std::string(32, '\x33');
  DaemonHarness h(o);
  h.feed(weave);
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5 && s.state == int(St::PARKED); }));
  for (int i = 0; i < 4; ++i)
    for (const std::int64_t spoof : {std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()})
      h.publish(h.dp.vehicle_channel, DaemonHarness::sample(spoof, 0.0, 30.0));
  std::int64_t id = 500;
  for (const std::int64_t stamp : {std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()}) {
    engine_command_t c{};
    c.command = engine_command_t::ENGAGE;
    c.command_id = ++id;
    c.utime = stamp;
    h.publish(h.dp.command_channel, c);
    CHECK(h.wait_ack(id) == int(St::REJECTED_AUTH));
  }
  INFO(h.describe());
  CHECK(h.last_status().state == int(St::PARKED));
  CHECK(h.last_status().inputs_out_of_order >= 1);
}
