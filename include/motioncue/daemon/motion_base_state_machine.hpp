#pragma once
/// \file
/// The states a trusted motion base has (docs/daemon.md has the table; tests/daemon tests
/// it row by row):
///
///   STARTING --legs known (startup "feedback")--> PARKING (from where the legs are)
///   STARTING --ENGAGE (startup "park": the base parked itself)--> ENGAGING
///   PARKED --ENGAGE (input fresh, no fault)--> ENGAGING --ramp done--> ENGAGED
///   ENGAGING, ENGAGED --PARK, stop--> PARKING --ramp done--> PARKED
///   any --fault--> FAULT (parks smoothly, latches) --RESET (at park)--> PARKED
///
/// Commands not valid in the current state are rejected and counted, the state unchanged.
/// It never resumes cueing by itself: only ENGAGE leaves PARKED. In STARTING nothing is
/// commanded: faults latch but the state stays until the legs are known. Pure logic,
/// real-time safe.

#include <cstdint>

namespace motioncue {

/// Values match platform_status_t's constants.
enum class BaseState : std::int8_t { Parked = 0, Engaging = 1, Engaged = 2, Parking = 3, Fault = 4, Starting = 5 };
/// Values match engine_command_t's constants.
enum class BaseCommand : std::int32_t { Engage = 1, Park = 2, Reset = 3 };

/// Latched fault bits (platform_status_t FAULT_*).
enum BaseFault : std::int32_t {
  kFaultInputTimeout = 1,
  kFaultDeadlineMisses = 2,
  kFaultEngine = 4,
  kFaultPlant = 8,
  kFaultInputInvalid = 16,
};

inline const char* to_string(BaseState s) noexcept {
  switch (s) {
    case BaseState::Parked: return "PARKED";
    case BaseState::Engaging: return "ENGAGING";
    case BaseState::Engaged: return "ENGAGED";
    case BaseState::Parking: return "PARKING";
    case BaseState::Fault: return "FAULT";
    case BaseState::Starting: return "STARTING";
  }
  return "?";
}

/// What the state machine needs to know each tick.
struct BaseConditions {
  bool input_fresh = false;      ///< a sane vehicle sample younger than the fade gap
  bool input_timed_out = false;  ///< no sane sample for longer than the park gap
  bool ramp_done = false;        ///< the current engage/park ramp has finished
  bool at_park = false;          ///< the platform is at rest at its park position
  std::int32_t new_faults = 0;   ///< fault bits raised this tick
  bool stop_requested = false;   ///< SIGTERM or SIGINT
};

class MotionBaseStateMachine {
 public:
  /// Starts in PARKED (a base known to be at park, e.g. the log replay and the tests of the
  /// transitions) or in STARTING; `engage_from_starting`: ENGAGE leaves STARTING (startup
  /// "park": the base parked itself).
  explicit MotionBaseStateMachine(bool starting = false, bool engage_from_starting = false) noexcept
      : state_(starting ? BaseState::Starting : BaseState::Parked), engage_from_starting_(engage_from_starting) {}

  /// STARTING → PARKING once the actual leg lengths are known (startup "feedback"; FAULT
  /// when a fault latched meanwhile: it parks as well). False in any other state.
  bool legs_known() noexcept {
    if (state_ != BaseState::Starting) return false;
    entered_by_command_ = true;  // its entry tick (the ramp starts) before a ramp can be done
    return go(faults_ ? BaseState::Fault : BaseState::Parking);
  }

  /// An operator command; true if accepted (the state may change at once).
  bool command(BaseCommand c, const BaseConditions& in) noexcept {
    const bool accepted = apply(c, in);
    if (accepted) entered_by_command_ = true;
    else ++rejected_;
    return accepted;
  }

  /// Faults, timers and ramp completion, once per tick after the commands. A state entered
  /// by a command this tick gets the tick for its entry action (starting its ramp) before a
  /// ramp's completion can move it on.
  void update(const BaseConditions& in) noexcept {
    const bool just_entered = entered_by_command_;
    entered_by_command_ = false;
    std::int32_t raised = in.new_faults;
    if (in.input_timed_out && (state_ == BaseState::Engaging || state_ == BaseState::Engaged))
      raised |= kFaultInputTimeout;
    if (state_ == BaseState::Starting) {  // nothing commanded yet: latch, stay
      faults_ |= raised;
      return;
    }
    if (raised) {
      faults_ |= raised;
      if (state_ != BaseState::Fault) go(BaseState::Fault);
      return;
    }
    if (just_entered) return;
    switch (state_) {
      case BaseState::Engaging:
        if (in.stop_requested) go(BaseState::Parking);
        else if (in.ramp_done) go(BaseState::Engaged);
        break;
      case BaseState::Engaged:
        if (in.stop_requested) go(BaseState::Parking);
        break;
      case BaseState::Parking:
        if (in.ramp_done) go(BaseState::Parked);
        break;
      default:
        break;
    }
  }

  BaseState state() const noexcept { return state_; }
  std::int32_t faults() const noexcept { return faults_; }
  long rejected_commands() const noexcept { return rejected_; }
  /// With a stop requested: nothing moves any more, the process may exit.
  bool may_exit(const BaseConditions& in) const noexcept {
    return in.stop_requested &&
           (state_ == BaseState::Starting || (in.at_park && (state_ == BaseState::Parked || state_ == BaseState::Fault)));
  }

 private:
  bool apply(BaseCommand c, const BaseConditions& in) noexcept {
    switch (c) {
      case BaseCommand::Engage:
        if (((state_ == BaseState::Parked && in.at_park) || (state_ == BaseState::Starting && engage_from_starting_)) &&
            faults_ == 0 && in.input_fresh && !in.stop_requested)
          return go(BaseState::Engaging);
        break;
      case BaseCommand::Park:
        if (state_ == BaseState::Engaging || state_ == BaseState::Engaged) return go(BaseState::Parking);
        break;
      case BaseCommand::Reset:
        if (state_ == BaseState::Starting && faults_ != 0) {  // faults latched before anything moved
          faults_ = 0;
          return true;
        }
        if (state_ == BaseState::Fault && in.at_park) {
          faults_ = 0;
          return go(BaseState::Parked);
        }
        break;
    }
    return false;
  }
  bool go(BaseState s) noexcept {
    state_ = s;
    return true;
  }
  BaseState state_ = BaseState::Parked;
  bool engage_from_starting_ = false;
  std::int32_t faults_ = 0;
  long rejected_ = 0;
  bool entered_by_command_ = false;
};

}  // namespace motioncue
