#include "motioncue/engine/engine.hpp"

#include <algorithm>
#include <cmath>

#include "motioncue/cueing/classical_washout.hpp"
#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/cueing/simulator_cue.hpp"
#include "motioncue/detail/flush_subnormals.hpp"
#include "motioncue/dynamics/inverse_dynamics.hpp"
#include "motioncue/engine/workspace_guard.hpp"
#include "motioncue/hydraulics/actuator_load.hpp"
#include "motioncue/hydraulics/capacity_monitor.hpp"
#include "motioncue/hydraulics/hydraulic_plant.hpp"
#include "motioncue/kinematics/forward_kinematics.hpp"
#include "motioncue/perception/vestibular_model.hpp"
#include "motioncue/servo/leg_servo.hpp"
#include "motioncue/vehicle/angular_acceleration.hpp"
#include "motioncue/vehicle/input_conditioning.hpp"

namespace motioncue {

namespace {
std::unique_ptr<MpcCueing> make_mpc(const EngineParams& c) {
  if (c.cueing != CueingAlgorithm::Mpc) return nullptr;
  return std::make_unique<MpcCueing>(c.mpc, c.washout, c.platform, c.guard, c.dt, c.cueing_delay_ticks);
}

std::unique_ptr<HydraulicPlant> make_plant(const EngineParams& c) {
  if (!c.plant_enabled) return nullptr;
  return std::make_unique<HydraulicPlant>(c.plant_hydraulics(), c.servo.plant);
}

void raise(EngineStatus& s, EngineCode c, std::uint32_t flag) {
  s.flags |= flag;
  if (c > s.code) s.code = c;
}
}  // namespace

struct Engine::Impl {
  explicit Impl(const EngineParams& config);
  void reset_at(const LegVector& lengths) noexcept;
  EngineStatus step(const VehicleState& input, double cue_gain) noexcept;
  EngineStatus step_legs(const LegState& desired) noexcept;
  void begin_tick(EngineStatus& status) noexcept;
  void finish_tick() noexcept;
  void commanded_motion() noexcept;
  void actual_motion(const LegVector& velocity_before) noexcept;

  EngineParams config_;
  PlatformModel model_;
  ClassicalWashout washout_;
  std::unique_ptr<MpcCueing> mpc_;  // cueing = Mpc (a static choice: one branch per tick)
  WorkspaceGuard guard_;
  LegServo servo_;
  std::unique_ptr<HydraulicPlant> plant_;
  CapacityMonitor capacity_;
  ForwardKinematicsTracker fk_command_, fk_actual_;
  bool fk_command_fresh_ = false;
  bool cueing_ = false;  // this tick's legs come from the washout (step) or the caller (step_legs)
  InverseDynamicsData id_data_;
  InverseDynamicsResult id_result_;
  CoupledLoadData coupled_data_;
  CoupledLoad coupled_load_;
  LegGeometry geo_;
  VestibularModel vestibular_vehicle_, vestibular_simulator_;
  // The MPC's reference: what the driver would perceive of the conditioned input (the cue
  // asked for), so that its prediction's input and its reference are one signal.
  VestibularModel vestibular_cue_;
  double supply_pressure_;
  AngularAccelerationEstimate angular_acceleration_;  // for samples without one
  InputConditioning conditioning_;
  long guard_ticks_ = 0;
  long command_from_legs_ticks_ = 0;
  EngineOutput out_;
};

Engine::Impl::Impl(const EngineParams& config)
    : config_(config),
      model_(config.platform),
      washout_(config.washout, config.dt),
      mpc_(make_mpc(config)),
      guard_(config.platform.limits, config.guard, config.dt),
      servo_(config.servo.servo, config.hydraulics),
      plant_(make_plant(config)),
      capacity_(config.plant_hydraulics()),
      fk_command_(model_),
      fk_actual_(model_),
      vestibular_vehicle_(config.dt),
      vestibular_simulator_(config.dt),
      vestibular_cue_(config.dt),
      supply_pressure_(config.hydraulics.supply_pressure),
      conditioning_(config.input, config.dt, config.washout.gravity) {
  reset_at(model_.neutral_lengths());
}

Engine::Engine(const EngineParams& params) : impl_(std::make_unique<Impl>(params)) {}
Engine::~Engine() = default;

void Engine::set_supply_pressure(double pressure) noexcept {
  if (std::isfinite(pressure)) impl_->supply_pressure_ = std::max(0.0, pressure);
}

void Engine::reset() noexcept { impl_->reset_at(impl_->model_.neutral_lengths()); }
void Engine::reset_at(const LegVector& lengths) noexcept { impl_->reset_at(lengths); }
void Engine::restart_cueing() noexcept {
  impl_->washout_.reset();
  impl_->conditioning_.reset();
  impl_->vestibular_cue_.reset(Vector3(0.0, 0.0, impl_->config_.washout.gravity));
  if (impl_->mpc_) impl_->mpc_->reset();
}
bool Engine::cueing_solve_pending() const noexcept { return impl_->mpc_ && impl_->mpc_->solve_pending(); }
bool Engine::solve_cueing() { return impl_->mpc_ && impl_->mpc_->solve(); }  // MpcCueing::solve flushes subnormals itself
MpcCueing* Engine::mpc() noexcept { return impl_->mpc_.get(); }
const MpcCueing* Engine::mpc() const noexcept { return impl_->mpc_.get(); }
// Every tick runs with subnormals flushed (detail/flush_subnormals.hpp): fast, and the same
// bits whatever mode the caller's thread is in.
EngineStatus Engine::step(const VehicleState& input) noexcept {
  const detail::FlushSubnormals ftz;
  return impl_->step(input, 1.0);
}
EngineStatus Engine::step(const VehicleState& input, double cue_gain) noexcept {
  const detail::FlushSubnormals ftz;
  return impl_->step(input, cue_gain);
}
long Engine::input_spikes() const noexcept { return impl_->conditioning_.spikes(); }
EngineStatus Engine::step_legs(const LegState& desired) noexcept {
  const detail::FlushSubnormals ftz;
  return impl_->step_legs(desired);
}
const EngineOutput& Engine::output() const noexcept { return impl_->out_; }
const EngineParams& Engine::params() const noexcept { return impl_->config_; }
const PlatformModel& Engine::platform() const noexcept { return impl_->model_; }
double Engine::dt() const noexcept { return impl_->config_.dt; }
double Engine::usable_stroke_min() const noexcept { return impl_->guard_.lower(); }
double Engine::usable_stroke_max() const noexcept { return impl_->guard_.upper(); }
long Engine::guard_active_ticks() const noexcept { return impl_->guard_ticks_; }
long Engine::command_from_legs_ticks() const noexcept { return impl_->command_from_legs_ticks_; }
const CapacityReport& Engine::capacity() const noexcept { return impl_->capacity_.report(); }
const HydraulicPlant* Engine::plant() const noexcept { return impl_->plant_.get(); }

void Engine::Impl::reset_at(const LegVector& lengths) noexcept {
  washout_.reset();
  if (mpc_) mpc_->reset();
  guard_.reset(lengths);
  const LegVector L0 = guard_.command().length;
  PlatformPose pose0;
  fk_command_.reset();
  if (forward_kinematics(model_, L0, PlatformPose{}, pose0).ok()) {
    fk_command_.reset(pose0);
    fk_actual_.reset(pose0);
  } else {
    fk_actual_.reset();
  }
  fk_command_fresh_ = false;
  const Vector3 f_rest(0.0, 0.0, config_.washout.gravity);
  vestibular_vehicle_.reset(f_rest);
  vestibular_simulator_.reset(f_rest);
  vestibular_cue_.reset(f_rest);
  angular_acceleration_.reset();
  conditioning_.reset();
  guard_ticks_ = 0;
  command_from_legs_ticks_ = 0;
  capacity_.reset();
  out_ = EngineOutput{};
  out_.legs_command.length = out_.legs_desired.length = L0;
  out_.plant.length = L0;
  out_.command.pose = out_.actual.pose = pose0;
  // The platform at rest: the static leg forces.
  inverse_dynamics(model_, out_.command, ExternalWrench{}, id_data_, id_result_);
  out_.force = id_result_.force;
  if (plant_) {
    plant_->reset(L0, reference_actuator_load(out_.force, out_.legs_command, config_.hydraulics));
    out_.plant = plant_->state();
    servo_.reset(L0, plant_->leg_length());
  }
}

void Engine::Impl::commanded_motion() noexcept {
  const LegState& cmd = out_.legs_command;
  // Not limiting, the guard follows a request its legs are on exactly (to rounding); after
  // a guard action its error decays at the tracking frequency. 1e-9 m and 1e-7 m/s: below
  // anything a leg or the FK can resolve, far above the rounding of the guard's law.
  const bool follows = cueing_ && !guard_.active() &&
                       (cmd.length - out_.legs_desired.length).cwiseAbs().maxCoeff() < 1e-9 &&
                       (cmd.velocity - out_.legs_desired.velocity).cwiseAbs().maxCoeff() < 1e-7;
  if (follows) {  // the command is the washout's request: use its exact motion
    out_.command = out_.washout.platform;
    fk_command_fresh_ = false;
    return;
  }
  if (cueing_) {
    out_.status.flags |= kEngineCommandFromLegs;
    ++command_from_legs_ticks_;
  }
  // The guard changed the legs: the commanded pose is the FK of the guarded lengths.
  if (!fk_command_fresh_) fk_command_.reset(out_.command.pose);
  PlatformPose pose;
  const FkResult r = fk_command_.solve(cmd.length, pose);
  if (r.status != FkStatus::Converged && r.status != FkStatus::NearSingular) {
    raise(out_.status, EngineCode::FkFailed, kEngineFkFailed);
    return;  // keep the previous commanded motion
  }
  fk_command_fresh_ = true;
  out_.command = platform_motion_from_legs(model_, pose, cmd.velocity, cmd.acceleration, geo_);
}

void Engine::Impl::actual_motion(const LegVector& velocity_before) noexcept {
  const PlantState& s = plant_->state();
  out_.plant = s;
  // Leg accelerations: the plant's mean over the tick, from its own leg velocities. (The
  // equation of motion at the tick's end instant samples the light piston's ringing near the
  // rod mode, ~200 Hz, which aliases at 1 kHz: the OMCT's whole chain showed it.)
  out_.leg_acceleration = (s.velocity - velocity_before) / config_.dt;
  PlatformPose pose;
  out_.fk = fk_actual_.solve(s.length, pose);
  if (out_.fk.status != FkStatus::Converged && out_.fk.status != FkStatus::NearSingular) {
    raise(out_.status, EngineCode::FkFailed, kEngineFkFailed);
    return;  // keep the previous actual motion
  }
  out_.actual = platform_motion_from_legs(model_, pose, s.velocity, out_.leg_acceleration, geo_);
}

void Engine::Impl::begin_tick(EngineStatus& status) noexcept {
  status = EngineStatus{};
  out_.tick += 1;
  out_.time = double(out_.tick) * config_.dt;
}

EngineStatus Engine::Impl::step(const VehicleState& input, double cue_gain) noexcept {
  begin_tick(out_.status);

  // Angular acceleration: given, or the slope between the last two distinct samples (the
  // derivative of the linearly interpolated rate; held while the sample is repeated).
  VehicleState v = input;
  if (!v.has_angular_acceleration) v.dw_IV_V = angular_acceleration_.update(v);
  out_.vehicle = v;
  out_.vehicle_head = head_motion(v, config_.vehicle.p_VoH_V, config_.washout.gravity);
  // What of it the cueing gets: band-limited, spikes held, faded from rest.
  const VehicleState& c = conditioning_.step(v, cue_gain);
  if (conditioning_.spike_this_tick()) out_.status.flags |= kEngineInputSpike;
  out_.cue_input = head_motion(c, config_.vehicle.p_VoH_V, config_.washout.gravity);

  // Washout (rejects non-finite samples itself, holding the last good one).
  const WashoutStatus ws = mpc_ ? mpc_->step(out_.tick, out_.cue_input, out_.washout)
                                : washout_.step(out_.cue_input, out_.washout);
  if (mpc_) {
    if (mpc_->late_this_tick()) out_.status.flags |= kEngineMpcLate;
    if (mpc_->failed_this_tick()) out_.status.flags |= kEngineMpcFailed;
    if (!mpc_->planned_this_tick()) out_.status.flags |= kEngineMpcFallback;
  }
  if (ws == WashoutStatus::InputRejected) raise(out_.status, EngineCode::InputRejected, kEngineInputRejected);
  if (ws == WashoutStatus::InputLimited) raise(out_.status, EngineCode::InputLimited, kEngineInputLimited);

  // Inverse kinematics of the request, then the rest of the tick.
  leg_state(model_, out_.washout.platform, geo_, out_.legs_desired);
  cueing_ = true;
  finish_tick();
  return out_.status;
}

EngineStatus Engine::Impl::step_legs(const LegState& desired) noexcept {
  begin_tick(out_.status);
  out_.vehicle = VehicleState{};
  out_.vehicle.time = out_.time;
  out_.vehicle_head = HeadMotion{};
  out_.vehicle_head.f_H = Vector3(0.0, 0.0, config_.washout.gravity);
  out_.cue_input = out_.vehicle_head;
  out_.legs_desired = desired;
  cueing_ = false;  // the commanded pose is the FK of the guarded legs
  finish_tick();
  return out_.status;
}

void Engine::Impl::finish_tick() noexcept {
  const double dt = config_.dt;
  const double g = config_.washout.gravity;
  // The servo's reference is the commanded state at the start of the coming period (the
  // last command) with the guard's mean acceleration over this period: its velocity
  // feedforward A·(L̇ + L̈·dt/2) is then exactly the mean flow the legs need, and its error
  // compares lengths at the same instant (no one-tick lead).
  LegState servo_reference = out_.legs_command;
  out_.legs_command = guard_.step(out_.legs_desired);
  servo_reference.acceleration = guard_.mean_acceleration();
  if (guard_.active()) {
    ++guard_ticks_;
    raise(out_.status, EngineCode::GuardActive, kEngineGuardActive);
  }
  const auto& lim = model_.limits();
  out_.stroke_margin = std::min((out_.legs_command.length.array() - lim.leg_length_min).minCoeff(),
                                (lim.leg_length_max - out_.legs_command.length.array()).minCoeff());
  commanded_motion();

  // Inverse dynamics at the command (not for the motion alone: EngineParams::leg_forces,
  // the static forces of reset() held; the plant always needs them).
  if (config_.leg_forces || plant_) {
    if (inverse_dynamics(model_, out_.command, ExternalWrench{}, id_data_, id_result_))
      out_.force = id_result_.force;
    else
      raise(out_.status, EngineCode::DynamicsSingular, kEngineDynamicsSingular);  // forces held
  }

  if (plant_) {
    // Servo on the measured lengths, then one plant period with the currents held.
    out_.valve_current = servo_.update(servo_reference, plant_->leg_length(), out_.force, supply_pressure_, dt);
    const LegVector velocity_before = plant_->leg_velocity();
    // The load on the pistons: the inverse dynamics, which carries the leg's upper part as the
    // platform file describes it, minus the nominal piston's M·L̈ + B·L̇ (the plant adds its own,
    // a [twin]'s included: a heavier twin piston is then felt as extra mass).
    LegVector load = reference_actuator_load(out_.force, out_.legs_command, config_.hydraulics);
    PlantStatus ps;
    if (config_.servo.plant.load_model == LoadModel::Coupled) {
      coupled_actuator_load(model_, out_.actual.pose, plant_->leg_velocity(), config_.hydraulics, coupled_data_,
                            coupled_load_);
      ps = plant_->step(out_.valve_current, coupled_load_, supply_pressure_, dt);
    } else {
      ps = plant_->step(out_.valve_current, load, supply_pressure_, dt);
    }
    const PlantConditions& pc = plant_->conditions();
    if (pc.current_saturated) raise(out_.status, EngineCode::Saturated, kEngineCurrentSaturated);
    if (pc.pressure_saturated) raise(out_.status, EngineCode::Saturated, kEnginePressureSaturated);
    if (pc.supply_pressure_low) raise(out_.status, EngineCode::Saturated, kEngineSupplyLow);
    if (pc.end_stop) raise(out_.status, EngineCode::Saturated, kEngineEndStop);
    if (is_error(ps)) raise(out_.status, EngineCode::PlantFailed, kEnginePlantFailed);
    if (capacity_.record(plant_->mean_load_flow(), plant_->load_pressure(), plant_->supply_pressure(),
                         pc.current_saturated, dt))
      raise(out_.status, EngineCode::Saturated, kEnginePumpExceeded);
    actual_motion(velocity_before);
  } else {
    // A real motion base: the command is what is sent; the "actual" motion is the command.
    out_.plant.length = out_.legs_command.length;
    out_.plant.velocity = out_.legs_command.velocity;
    out_.plant.pressure = out_.force / config_.hydraulics.piston_area;
    out_.leg_acceleration = out_.legs_command.acceleration;
    out_.actual = out_.command;
    out_.fk = FkResult{FkStatus::Converged, 0, 0.0, 1.0};
  }

  // What the driver perceives, in the vehicle and on the simulator.
  out_.simulator_head = simulator_head_motion(out_.actual, config_.washout.p_PoH_P, g);
  // (A non-finite vehicle sample: the vestibular models hold their last finite input.)
  out_.perceived_vehicle = vestibular_vehicle_.step(out_.vehicle_head.f_H, out_.vehicle_head.w_H);
  out_.perceived_simulator = vestibular_simulator_.step(out_.simulator_head.f_H, out_.simulator_head.w_H);
  if (mpc_ && cueing_) {
    vestibular_cue_.step(out_.cue_input.f_H, out_.cue_input.w_H);
    mpc_->end_tick(out_.tick, vestibular_cue_, vestibular_simulator_);
  }
}

}  // namespace motioncue
