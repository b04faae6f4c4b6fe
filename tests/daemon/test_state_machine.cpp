// The motion-base state machine, row by row of the table in docs/daemon.md.
#include <catch2/catch.hpp>

#include "motioncue/daemon/motion_base_state_machine.hpp"

using namespace motioncue;
using S = BaseState;

namespace {
// A machine brought into state `s` through valid transitions.
MotionBaseStateMachine in_state(S s) {
  MotionBaseStateMachine m;
  BaseConditions ok;
  ok.input_fresh = true;
  ok.at_park = true;
  if (s == S::Parked) return m;
  if (s == S::Fault) {
    BaseConditions f;
    f.new_faults = kFaultEngine;
    m.update(f);
    return m;
  }
  REQUIRE(m.command(BaseCommand::Engage, ok));
  m.update(BaseConditions{});  // the entry tick
  if (s == S::Engaging) return m;
  BaseConditions done;
  done.ramp_done = true;
  done.input_fresh = true;
  if (s == S::Engaged) {
    m.update(done);
    return m;
  }
  m.update(done);
  REQUIRE(m.command(BaseCommand::Park, ok));
  m.update(BaseConditions{});  // the entry tick
  REQUIRE(m.state() == S::Parking);
  return m;
}
BaseConditions fresh_at_park() {
  BaseConditions c;
  c.input_fresh = true;
  c.at_park = true;
  return c;
}
}  // namespace

TEST_CASE("state machine: commands, row by row", "[daemon][statemachine]") {
  struct Row {
    S from;
    BaseCommand cmd;
    bool accepted;
    S to;
  };
  const Row rows[] = {
      {S::Parked, BaseCommand::Engage, true, S::Engaging},   {S::Parked, BaseCommand::Park, false, S::Parked},
      {S::Parked, BaseCommand::Reset, false, S::Parked},     {S::Engaging, BaseCommand::Engage, false, S::Engaging},
      {S::Engaging, BaseCommand::Park, true, S::Parking},    {S::Engaging, BaseCommand::Reset, false, S::Engaging},
      {S::Engaged, BaseCommand::Engage, false, S::Engaged},  {S::Engaged, BaseCommand::Park, true, S::Parking},
      {S::Engaged, BaseCommand::Reset, false, S::Engaged},   {S::Parking, BaseCommand::Engage, false, S::Parking},
      {S::Parking, BaseCommand::Park, false, S::Parking},    {S::Parking, BaseCommand::Reset, false, S::Parking},
      {S::Fault, BaseCommand::Engage, false, S::Fault},      {S::Fault, BaseCommand::Park, false, S::Fault},
      {S::Fault, BaseCommand::Reset, true, S::Parked},
  };
  for (const Row& r : rows) {
    MotionBaseStateMachine m = in_state(r.from);
    REQUIRE(m.state() == r.from);
    const long rejected_before = m.rejected_commands();
    INFO(to_string(r.from) << " + command " << int(r.cmd));
    CHECK(m.command(r.cmd, fresh_at_park()) == r.accepted);
    CHECK(m.state() == r.to);
    CHECK(m.rejected_commands() == rejected_before + (r.accepted ? 0 : 1));
  }
}

TEST_CASE("state machine: ENGAGE needs fresh input, no latched fault, and the platform at park", "[daemon][statemachine]") {
  MotionBaseStateMachine m;
  BaseConditions c = fresh_at_park();
  c.input_fresh = false;
  CHECK_FALSE(m.command(BaseCommand::Engage, c));  // no input at start: refused
  c = fresh_at_park();
  c.at_park = false;
  CHECK_FALSE(m.command(BaseCommand::Engage, c));
  c = fresh_at_park();
  c.stop_requested = true;
  CHECK_FALSE(m.command(BaseCommand::Engage, c));
  CHECK(m.state() == S::Parked);
  CHECK(m.rejected_commands() == 3);
  CHECK(m.command(BaseCommand(99), fresh_at_park()) == false);  // unknown command values too
  CHECK(m.rejected_commands() == 4);
}

TEST_CASE("state machine: a commanded state gets one tick for its entry before a stale ramp-done moves it", "[daemon][statemachine]") {
  MotionBaseStateMachine m;
  BaseConditions c = fresh_at_park();
  c.ramp_done = true;  // left over from being parked
  REQUIRE(m.command(BaseCommand::Engage, c));
  m.update(c);
  CHECK(m.state() == S::Engaging);  // not straight to ENGAGED
  m.update(c);
  CHECK(m.state() == S::Engaged);
}

TEST_CASE("state machine: timers, faults and stops", "[daemon][statemachine]") {
  SECTION("engaging completes into engaged") {
    MotionBaseStateMachine m = in_state(S::Engaging);
    BaseConditions c;
    m.update(c);
    CHECK(m.state() == S::Engaging);
    c.ramp_done = true;
    m.update(c);
    CHECK(m.state() == S::Engaged);
  }
  SECTION("parking completes into parked") {
    MotionBaseStateMachine m = in_state(S::Parking);
    BaseConditions c;
    c.ramp_done = true;
    m.update(c);
    CHECK(m.state() == S::Parked);
  }
  SECTION("input timeout while engaged latches a fault; nothing resumes by itself") {
    MotionBaseStateMachine m = in_state(S::Engaged);
    BaseConditions c;
    c.input_timed_out = true;
    m.update(c);
    CHECK(m.state() == S::Fault);
    CHECK((m.faults() & kFaultInputTimeout) != 0);
    BaseConditions back = fresh_at_park();  // input is back and the platform parked
    back.ramp_done = true;
    for (int i = 0; i < 100; ++i) m.update(back);
    CHECK(m.state() == S::Fault);                       // latched
    CHECK_FALSE(m.command(BaseCommand::Engage, back));  // engage while in FAULT: refused
    CHECK(m.command(BaseCommand::Reset, back));
    CHECK(m.state() == S::Parked);
    CHECK(m.faults() == 0);
  }
  SECTION("RESET is refused until the fault ramp has reached the park position") {
    MotionBaseStateMachine m = in_state(S::Fault);
    BaseConditions moving = fresh_at_park();
    moving.at_park = false;
    CHECK_FALSE(m.command(BaseCommand::Reset, moving));
    CHECK(m.state() == S::Fault);
  }
  SECTION("any fault in any state goes to FAULT") {
    for (S s : {S::Parked, S::Engaging, S::Engaged, S::Parking}) {
      MotionBaseStateMachine m = in_state(s);
      BaseConditions c;
      c.new_faults = kFaultDeadlineMisses;
      m.update(c);
      CHECK(m.state() == S::Fault);
      CHECK(m.faults() == kFaultDeadlineMisses);
    }
  }
  SECTION("a stop parks from engaging and engaged, and permits exit once parked") {
    for (S s : {S::Engaging, S::Engaged}) {
      MotionBaseStateMachine m = in_state(s);
      BaseConditions c;
      c.stop_requested = true;
      m.update(c);
      CHECK(m.state() == S::Parking);
      CHECK_FALSE(m.may_exit(c));
      c.ramp_done = true;
      c.at_park = true;
      m.update(c);
      CHECK(m.state() == S::Parked);
      CHECK(m.may_exit(c));
    }
  }
}

TEST_CASE("state machine: STARTING commands nothing, the legs known it parks, with startup park ENGAGE leaves it", "[daemon][statemachine]") {
  BaseConditions ok = fresh_at_park();
  {  // startup "feedback"
    MotionBaseStateMachine m(/*starting=*/true, /*engage_from_starting=*/false);
    CHECK(m.state() == S::Starting);
    CHECK_FALSE(m.command(BaseCommand::Engage, ok));
    CHECK_FALSE(m.command(BaseCommand::Park, ok));
    CHECK_FALSE(m.command(BaseCommand::Reset, ok));
    BaseConditions f;
    f.new_faults = kFaultDeadlineMisses;
    m.update(f);
    CHECK(m.state() == S::Starting);  // latched, but nothing moves
    CHECK(m.faults() == kFaultDeadlineMisses);
    CHECK(m.legs_known());
    CHECK(m.state() == S::Fault);  // parks, and holds the fault
    CHECK_FALSE(m.legs_known());
  }
  {
    MotionBaseStateMachine m(true, false);
    CHECK(m.legs_known());
    CHECK(m.state() == S::Parking);
    BaseConditions done;
    done.ramp_done = true;  // a stale "ramp done" of the tick the legs became known
    m.update(done);
    CHECK(m.state() == S::Parking);  // the entry tick starts the ramp first
    m.update(done);
    CHECK(m.state() == S::Parked);
  }
  {  // startup "park"
    MotionBaseStateMachine m(true, true);
    BaseConditions stale = ok;
    stale.input_fresh = false;
    CHECK_FALSE(m.command(BaseCommand::Engage, stale));
    BaseConditions f;
    f.new_faults = kFaultDeadlineMisses;
    m.update(f);
    CHECK_FALSE(m.command(BaseCommand::Engage, ok));  // a latched fault first needs RESET
    CHECK(m.command(BaseCommand::Reset, ok));
    CHECK(m.state() == S::Starting);
    CHECK(m.command(BaseCommand::Engage, ok));
    CHECK(m.state() == S::Engaging);
  }
  {  // a stop in STARTING exits at once: nothing was commanded
    MotionBaseStateMachine m(true, false);
    BaseConditions stop;
    stop.stop_requested = true;
    CHECK(m.may_exit(stop));
  }
}
