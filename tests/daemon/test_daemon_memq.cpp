// The daemon in-process over memq://: the motion-base states and every fault injection of
// issue 6, each with the safe behaviour and nothing commanded outside the limits.
#include <catch2/catch.hpp>

#include "daemon/daemon_harness.hpp"
#include "motioncue/daemon/motion_core.hpp"

using namespace motioncue;
using test::DaemonHarness;
using St = platform_status_t;

namespace {
vehicle_state_t memq_weave(std::int64_t seq, double t) { return DaemonHarness::sample(seq, t, 1.5 * std::sin(0.8 * t), 2.0 * std::sin(1.1 * t), 0.1 * std::sin(1.1 * t)); }
}  // namespace

TEST_CASE("daemon: no input at start stays PARKED and refuses ENGAGE", "[daemon][memq]") {
  DaemonHarness h;
  REQUIRE(h.wait_state(BaseState::Parked));
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_status([](const St& s) { return s.commands_rejected == 1; }));
  CHECK(h.last_status().state == int(St::PARKED));
  h.check_commands();
}

TEST_CASE("daemon: engage, cue, park: gap-free ticks inside the limits", "[daemon][memq]") {
  DaemonHarness h;
  h.feed(memq_weave);
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5; }));
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_state(BaseState::Engaging, 2.0));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  // The cue fades in once engaged.
  REQUIRE(h.wait_status([](const St& s) { return s.state == int(St::ENGAGED) && s.cue_gain > 0.99; }, 2.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto cmds = h.commands();
  CHECK(cmds.back().cue_gain > 0.99);
  CHECK(cmds.back().input_seq > 0);
  h.command(int(engine_command_t::PARK));
  REQUIRE(h.wait_state(BaseState::Parking, 2.0));
  REQUIRE(h.wait_state(BaseState::Parked, 6.0));
  h.check_commands();
  CHECK(h.last_status().deadline_misses >= 0);
}

TEST_CASE("daemon: input stops mid-run: washes to neutral, parks, never resumes by itself", "[daemon][memq]") {
  DaemonHarness h;
  h.feed(memq_weave);
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5; }));
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  h.stop_feeding();
  // The cue fades first (gain → 0), then the input timeout parks the platform.
  REQUIRE(h.wait_status([](const St& s) { return s.state == int(St::ENGAGED) && s.cue_gain < 0.5; }, 2.0));
  REQUIRE(h.wait_state(BaseState::Fault, 3.0));
  CHECK((h.last_status().faults & int(St::FAULT_INPUT_TIMEOUT)) != 0);
  h.feed(memq_weave);  // the input is back
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  CHECK(h.last_status().state == int(St::FAULT));  // latched: no cueing by itself
  h.command(int(engine_command_t::ENGAGE));       // engage while in FAULT: refused
  REQUIRE(h.wait_status([](const St& s) { return s.commands_rejected >= 1; }));
  // The FAULT parks the base by itself; RESET is accepted only once it is at park (a loaded
  // host can take longer than the waits above to get there, so wait for it: CI did not).
  REQUIRE(h.wait_command([&](const actuator_command_t& c) {
    for (int k = 0; k < 6; ++k)
      if (std::abs(c.length_m[k] - h.dp.park_length) >= MotionCore::kAtParkLength ||
          std::abs(c.velocity_mps[k]) >= MotionCore::kAtParkVelocity)
        return false;
    return true;
  }, 6.0));
  CHECK(h.last_status().state == int(St::FAULT));
  const auto reset = h.command(int(engine_command_t::RESET));
  REQUIRE(h.wait_state(BaseState::Parked, 3.0));
  CHECK(h.wait_ack(reset) == int(St::ACCEPTED));
  h.check_commands();
}

TEST_CASE("daemon: bursts, reordering and duplicates are counted and never reach the filters", "[daemon][memq]") {
  DaemonHarness h;
  h.feed(memq_weave);
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5; }));
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  h.stop_feeding();
  // A burst of 50 samples at once, then the same seqs again (duplicates), then backwards.
  const std::int64_t base = 100000;
  for (int i = 0; i < 50; ++i) h.publish(h.dp.vehicle_channel, memq_weave(base + i, 0.001 * i));
  for (int i = 0; i < 50; ++i) h.publish(h.dp.vehicle_channel, DaemonHarness::sample(base + i, 0.001 * i, 40.0, -40.0, 5.0));
  for (int i = 0; i < 20; ++i) h.publish(h.dp.vehicle_channel, DaemonHarness::sample(base - 100 + i, 0.0, 40.0, 40.0, -5.0));
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_out_of_order >= 70; }));
  h.check_commands();
}

TEST_CASE("daemon: garbage, truncated and wrong-type packets are counted", "[daemon][memq]") {
  DaemonHarness h;
  h.publish_raw(h.dp.vehicle_channel, {1, 2, 3, 4, 5});                       // garbage
  vehicle_state_t v = DaemonHarness::sample(1, 0.0);
  std::vector<std::uint8_t> buf(std::size_t(v.getEncodedSize()));
  v.encode(buf.data(), 0, int(buf.size()));
  h.publish_raw(h.dp.vehicle_channel, std::vector<std::uint8_t>(buf.begin(), buf.begin() + 20));  // truncated
  engine_command_t c{};
  c.command = int(engine_command_t::ENGAGE);
  h.publish(h.dp.vehicle_channel, c);                                         // wrong fingerprint
  h.publish_raw(h.dp.command_channel, {9, 9, 9});                             // garbage command
  REQUIRE(h.wait_status([](const St& s) { return s.decode_errors >= 4; }));
  CHECK(h.last_status().state == int(St::PARKED));
  CHECK(h.last_status().inputs_accepted == 0);
}

TEST_CASE("daemon: NaN and absurd fields are rejected", "[daemon][memq]") {
  DaemonHarness h;
  h.feed([](std::int64_t seq, double t) {
    vehicle_state_t v = memq_weave(seq, t);
    if (seq % 3 == 1) v.accel_mps2[1] = std::numeric_limits<double>::quiet_NaN();
    if (seq % 3 == 2) v.angular_velocity_radps[0] = 1e6;
    return v;
  });
  const bool seen = h.wait_status([](const St& s) { return s.inputs_accepted > 5 && s.inputs_rejected > 10; });
  INFO(h.describe());
  REQUIRE(seen);
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  h.check_commands();
}

TEST_CASE("daemon: a vehicle reset fades the cue out and in, no spike", "[daemon][memq]") {
  DaemonHarness h;
  std::atomic<int> resets{0};
  h.feed([&](std::int64_t seq, double t) {
    vehicle_state_t v = memq_weave(seq, t);
    v.reset_count = resets;
    if (resets > 0) v.accel_mps2[0] = -8.0;  // a very different state after the teleport
    return v;
  });
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5; }));
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  resets = 1;
  REQUIRE(h.wait_status([](const St& s) { return s.vehicle_resets >= 1; }));
  // Faded out to 0 and back in to 1 (0.3 s each way here; longer when load delays ticks).
  using Command = actuator_command_t;
  REQUIRE(h.wait_command([](const Command& c) { return c.state == int(St::ENGAGED) && c.cue_gain == 0.0; }, 2.0));
  REQUIRE(h.wait_command([](const Command& c) { return c.state == int(St::ENGAGED) && c.cue_gain == 1.0; }, 2.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto cmds = h.commands();
  bool dipped = false;
  for (const auto& c : cmds) dipped |= c.state == int(St::ENGAGED) && c.cue_gain == 0.0;
  CHECK(dipped);
  CHECK(cmds.back().cue_gain == Approx(1.0));
  CHECK(h.last_status().state == int(St::ENGAGED));
  h.check_commands();
}

TEST_CASE("daemon: a second publisher on the channel is counted and ignored", "[daemon][memq]") {
  DaemonHarness h;
  h.feed(memq_weave);
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5; }));
  for (int i = 0; i < 30; ++i) {
    vehicle_state_t v = DaemonHarness::sample(1000000 + i, 0.0, 30.0);
    v.source_id = 99;
    h.publish(h.dp.vehicle_channel, v);
  }
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_foreign >= 30; }));
  h.check_commands();
}

TEST_CASE("daemon: a stop while ENGAGED parks, publishes a final status and exits 0", "[daemon][memq]") {
  DaemonHarness h;
  h.feed(memq_weave);
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 5; }));
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  h.daemon->request_stop();  // what SIGTERM does (the UDP test sends the real signal)
  REQUIRE(h.wait_state(BaseState::Parking, 2.0));
  REQUIRE(h.wait_status([](const St& s) { return s.shutting_down == 1; }, 6.0));
  CHECK(h.last_status().state == int(St::PARKED));
  for (int i = 0; i < 2000 && !h.finished; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  CHECK(h.finished);
  CHECK(h.exit_code == 0);
  h.check_commands();
}
