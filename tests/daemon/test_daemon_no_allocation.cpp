// The daemon's real-time thread ("mc-rt") never allocates: counted with malloc interposed
// while the in-process daemon engages, cues, fades, rejects bad input and parks. (The
// receive and publisher threads may: LCM allocates; they are not real-time.)
#include <catch2/catch.hpp>

#include "daemon/daemon_harness.hpp"
#include "support/alloc_counter.hpp"

using namespace motioncue;

TEST_CASE("daemon: the real-time thread never allocates from its start: STARTING, a start from feedback outside the stroke",
          "[alloc][daemon]") {
  std::size_t allocations = 0;
  {
    test::AllocationScope scope("mc-rt");
    test::HarnessOptions o;
    o.base_feedback = false;
    test::DaemonHarness h(o);
    h.command(int(engine_command_t::ENGAGE));  // rejected in STARTING, acknowledged
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto& lim = h.ec.platform.limits;
    LegVector L = LegVector::Constant(h.ec.guard.usable_stroke_min(lim) + 0.1);
    L[0] = h.ec.guard.usable_stroke_min(lim) - 0.01;  // in the margin
    h.start_base(L);
    REQUIRE(h.wait_state(BaseState::Parked, 8.0));
    allocations = scope.count();
  }
  CHECK(allocations == 0);
}

TEST_CASE("daemon: the real-time thread never allocates, through every state", "[alloc][daemon]") {
  test::DaemonHarness h;
  std::atomic<bool> corrupt{false}, corrupt_all{false}, restart{false};
  h.feed([&](std::int64_t seq, double t) {
    vehicle_state_t v = test::DaemonHarness::sample(seq, t, 2.0 * std::sin(t), 1.5 * std::sin(1.3 * t), 0.1 * std::sin(t));
    if (corrupt && seq % 4 == 0) v.accel_mps2[0] = std::numeric_limits<double>::quiet_NaN();
    if (corrupt_all) v.angular_accel_radps2[1] = std::numeric_limits<double>::quiet_NaN();
    if (restart) v.session_id = 5005;
    return v;
  });
  // Warm-up: one engage and park cycle, so that every code path has run once.
  REQUIRE(h.wait_status([](const platform_status_t& s) { return s.inputs_accepted > 5; }));
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
  h.command(int(engine_command_t::PARK));
  REQUIRE(h.wait_state(BaseState::Parked, 6.0));
  std::size_t allocations = 0;
  {
    test::AllocationScope scope("mc-rt");
    h.command(int(engine_command_t::ENGAGE));
    REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
    corrupt = true;  // rejections in the receive thread, holds in the loop
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    corrupt = false;
    // A sender restart (a new session: fade out and in) and a second source (ignored).
    restart = true;
    for (int i = 0; i < 20; ++i) {
      vehicle_state_t v = test::DaemonHarness::sample(i, 0.0, 5.0);
      v.source_id = 99;
      h.publish(h.dp.vehicle_channel, v);
    }
    REQUIRE(h.wait_status([](const platform_status_t& s) { return s.session_restarts >= 1 && s.inputs_foreign >= 20; }));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    h.command(int(engine_command_t::PARK));
    REQUIRE(h.wait_state(BaseState::Parked, 6.0));
    // Input only invalid: FAULT (input_invalid), RESET.
    h.command(int(engine_command_t::ENGAGE));
    REQUIRE(h.wait_state(BaseState::Engaged, 5.0));
    corrupt_all = true;
    REQUIRE(h.wait_state(BaseState::Fault, 5.0));
    corrupt_all = false;
    REQUIRE(h.wait_status([](const platform_status_t& s) { return s.state == platform_status_t::FAULT && s.stroke_margin_m > 0 && s.input_age_s < 0.1; }, 6.0));
    bool reset = false;  // RESET is refused until FAULT has parked
    for (int i = 0; i < 40 && !reset; ++i) {
      h.command(int(engine_command_t::RESET));
      reset = h.wait_state(BaseState::Parked, 0.2);
    }
    REQUIRE(reset);
    allocations = scope.count();
  }
  CHECK(allocations == 0);
  INFO(h.daemon->ticks() << " ticks");
  CHECK(h.daemon->ticks() > 1000);  // the loop ran through it all (fewer than the ~7000 of the wall time when load skips deadlines)
}

TEST_CASE("the thread-filtered counter sees allocations of the named thread only", "[alloc]") {
  test::AllocationScope scope("mc-rt");
  std::thread other([] { std::vector<int> v(100); (void)v; });  // not counted
  other.join();
  const std::size_t before = scope.count();
  std::thread named([] {
    pthread_setname_np(pthread_self(), "mc-rt");
    std::vector<int> v(100);
    (void)v;
  });
  named.join();
  CHECK(before == 0);
  CHECK(scope.count() >= 1);
}
