#pragma once
/// \file
/// The Objective Motion Cueing Test (OMCT, after ICAO 9625 Attachment F) for a driving
/// simulator: the frequency response of the whole cueing chain at the driver's head.
///
/// Each test drives the Engine's input (VehicleState) with one sinusoid u(t) = A(ω) sin ωt
/// (faded in smoothly from rest) at each of the twelve frequencies ω_k = 10^(−1 + 0.2k)
/// rad/s, k = 0..11, one run per frequency, until the response is steady, and measures gain and phase of the
/// output against the input by a single-bin discrete Fourier transform over whole periods
/// (block means removed). Two chains are measured in the same run:
///   cueing — the commanded platform motion (washout and workspace guard):
///            simulator_head_motion(out.command, p_PoH_P, g);
///   whole  — the actual motion of the hydraulic plant (servo, plant, FK, velocities and
///            accelerations from the plant's leg states through J⁻¹): out.simulator_head.
///
/// How the tests are excited (docs/evaluation.md):
/// - The input is defined at the driver's head: the runs use a zero head offset
///   (vehicle.p_VoH_V = 0), so the vehicle's CG motion is the head motion.
/// - Rotational inputs set the vehicle's attitude (roll, pitch) or yaw angle, its body
///   rate and angular acceleration; by default (rotation_tilts_gravity) the attitude
///   also tilts gravity in the vehicle, as in ICAO's tests: a vehicle pitched by θ gives
///   the driver f_x = −g sin θ, rolled by φ f_y = g cos θ sin φ (eq. 3.1).
/// - Translational inputs are the CG acceleration a_IVo_V along one axis (gravity excluded).
/// - Outputs: attitude angles of the head on the simulator (= the platform's, rad) and
///   specific force at the head in head axes (m/s²).
/// Offline (allocates, may throw ConfigError naming the bad option).

#include <complex>
#include <memory>
#include <cstdint>
#include <string>
#include <vector>

#include "motioncue/config/engine_config.hpp"
#include "motioncue/cueing/classical_washout.hpp"
#include "motioncue/engine/engine.hpp"

namespace motioncue {

class InputConditioning;

/// The number of OMCT frequencies.
inline constexpr int kOmctFrequencies = 12;
/// ω_k = 10^(−1 + 0.2k) rad/s, k = 0..11 (0.100 … 15.849 rad/s).
double omct_frequency(int k);

/// An input or output axis of a test.
enum class OmctAxis : std::uint8_t {
  Roll,   ///< input: vehicle roll angle (rad); output: head roll angle on the simulator (rad)
  Pitch,  ///< input: vehicle pitch angle; output: head pitch angle (rad)
  Yaw,    ///< input: vehicle yaw angle; output: head yaw angle (rad)
  Surge,  ///< input: CG acceleration a_x (m/s²); output: head specific force f_x (m/s²)
  Sway,   ///< input: a_y; output: f_y (m/s²)
  Heave,  ///< input: a_z; output: f_z (m/s², its mean removed)
};
inline bool is_rotation(OmctAxis a) noexcept { return a == OmctAxis::Roll || a == OmctAxis::Pitch || a == OmctAxis::Yaw; }
/// "vehicle_roll_rad", …, "vehicle_ax_mps2", …
const char* omct_input_name(OmctAxis a) noexcept;
/// "head_roll_rad", …, "head_fx_mps2", …
const char* omct_output_name(OmctAxis a) noexcept;

/// One test: input axis, output axis and the input amplitude schedule
/// A(ω) = min(amplitude, rate_amplitude/ω) (rad or m/s²; rate_amplitude in rad/s or
/// m/s³, infinite for a constant amplitude).
struct OmctTest {
  const char* name;
  OmctAxis input;
  OmctAxis output;
  double amplitude;
  double rate_amplitude;

  double amplitude_at(double omega) const noexcept;
};

/// The ten tests, in this order: pitch, roll, yaw, surge, sway, heave (direct),
/// pitch_to_surge, roll_to_sway (false cues from rotation), surge_to_pitch, sway_to_roll
/// (tilt coordination). Amplitudes in docs/evaluation.md.
const std::vector<OmctTest>& omct_tests();
/// The test named `name`; throws ConfigError (key "--tests") listing the names if unknown.
const OmctTest& omct_test(const std::string& name);

/// What acted during a run (bit flags); any of them means the response is not that of the
/// linear chain.
enum OmctLimit : std::uint32_t {
  kOmctNone = 0,
  kOmctInputLimited = 1u << 0,  ///< the washout clamped an input ([input_limits])
  kOmctScaling = 1u << 1,       ///< a scaling block left its linear range (soft limit or dead band)
  kOmctTiltRate = 1u << 2,      ///< the tilt-coordination rate limiter acted
  kOmctTiltAngle = 1u << 3,     ///< a tilt angle came within 5 % of max_angle
  kOmctGuard = 1u << 4,         ///< the workspace guard changed the legs
  kOmctSaturated = 1u << 5,     ///< plant: valve current, load pressure, supply or end stop (whole chain)
  kOmctEngineError = 1u << 6,   ///< fk_failed, dynamics_singular or plant_failed
  kOmctUnsteady = 1u << 7,      ///< the response had not settled within max_blocks
  kOmctMpcConstraint = 1u << 8, ///< MPC: a constraint of the plan was active (legs or tilt rate at a limit)
  kOmctMpcSolve = 1u << 9,      ///< MPC: a solve was late or failed, or no plan covered a tick
  kOmctInputSpike = 1u << 10,   ///< the input conditioning held a sample as a spike (beyond its spike rate)
};
/// "none", or the names of the flags joined by '+': input_limit, scaling, tilt_rate,
/// tilt_angle, guard, saturated, engine_error, unsteady, mpc_constraint, mpc_solve.
std::string omct_limit_names(std::uint32_t flags);

struct OmctOptions {
  /// Seconds from the start of the sinusoid (at rest) before the first measurement block.
  double settle = 30.0;
  /// The sinusoid fades in over the first `ramp` seconds (quintic smoothstep, ≤ settle), so
  /// that input, rate and acceleration start from zero without a jump.
  double ramp = 5.0;
  /// Each block spans the smallest whole number of periods ≥ max(cycles periods, min_block s).
  int cycles = 3;
  double min_block = 10.0;
  /// Steady when two consecutive blocks' responses differ by ≤ tolerance·|H|: the cueing
  /// chain (deterministic, exact filters) with `tolerance`, the whole chain with
  /// `whole_tolerance`. The plant's own numerical noise (CVODE at rtol 1e-5) in its mean
  /// leg accelerations, (L̇(t+dt) − L̇(t))/dt, left pitch → surge and roll → sway at
  /// 15.85 rad/s, where the head's specific force is a difference of terms 15 times larger,
  /// 6e-4 apart block to block (fixed-step RK4: steady).
  double tolerance = 3e-4;
  double whole_tolerance = 1e-3;
  int max_blocks = 8;
  /// A pure transport delay of the vehicle input (s, rounded to whole ticks): the engine
  /// receives the sample of `input_delay` ago; the DFT input is the undelayed sinusoid.
  double input_delay = 0.0;
  /// Rotational tests tilt gravity in the vehicle (ICAO); false: pure rotation, f = (0, 0, g).
  bool rotation_tilts_gravity = true;

  /// CI's shortened run: fewer cycles per frequency (settle 10 s with a 3 s fade-in,
  /// blocks ≥ 1 period and ≥ 1 s, both tolerances 1e-3, at most 4 blocks).
  static OmctOptions short_run();
  /// The full run (the defaults above).
  static OmctOptions full_run() { return OmctOptions{}; }
  /// Throws ConfigError naming the CLI flag (e.g. "--cycles") of the first bad value.
  void validate() const;
};

/// One test at one frequency.
struct OmctPoint {
  const OmctTest* test = nullptr;
  double omega = 0.0;      ///< rad/s
  double amplitude = 0.0;  ///< of the input (rad or m/s²)
  std::complex<double> cueing{0.0, 0.0};  ///< output/input, commanded motion (SI/SI)
  std::complex<double> whole{0.0, 0.0};   ///< output/input, actual motion (plant on)
  bool has_whole = false;                 ///< false when the plant is off
  std::uint32_t cueing_limits = kOmctNone;  ///< what acted on the commanded motion
  std::uint32_t whole_limits = kOmctNone;   ///< … on the actual motion (includes cueing_limits)
  int blocks = 0;           ///< measurement blocks used
  double simulated = 0.0;   ///< s of engine time
};

/// The engine configuration as the OMCT runs it: the driver's head at the vehicle's CG
/// (vehicle.p_VoH_V = 0), everything else as given.
EngineConfig omct_engine_config(const EngineConfig& config);

/// Runs one test at one frequency on a fresh engine built from omct_engine_config(config).
OmctPoint run_omct_point(const EngineConfig& config, const OmctTest& test, double omega, const OmctOptions& options);

/// Runs `tests` at all twelve frequencies, `jobs` engines in parallel (0: one per core).
/// Results in test order, then frequency order; they do not depend on `jobs`.
std::vector<OmctPoint> run_omct(const EngineConfig& config, const std::vector<OmctTest>& tests,
                                const OmctOptions& options, int jobs = 0);

/// The exact discrete-time response of the configured linear cueing chain for `test` at ω:
/// composed from the washout's own discrete filters (ClassicalWashout::translational_filter,
/// rotational_filter, tilt_lowpass, tilt_smoothing), its gains and g, linearised about
/// rest (scaling linear, small angles), times e^{−jωτ} for an input delay τ. With
/// k the gains, T_a(z), R_a(z), L_a(z), S_a(z) the filters' responses (translational
/// acceleration output, rotational angle output, tilt low-pass, smoothing) and
/// G = g if rotation_tilts_gravity else 0:
///   pitch          k_θ R_θ jω + G/g · k_x k_tx L_x S_x
///   roll           k_φ R_φ jω + G/g · k_y k_ty L_y S_y
///   yaw            k_ψ R_ψ jω
///   surge, sway    k (T + k_t L S)          heave  k_z T_z
///   pitch_to_surge −G k_x T_x − g (k_θ R_θ jω + G/g · k_x k_tx L_x S_x)
///   roll_to_sway    G k_y T_y + g (k_φ R_φ jω + G/g · k_y k_ty L_y S_y)
///   surge_to_pitch −k_x k_tx L_x S_x / g     sway_to_roll  k_y k_ty L_y S_y / g
/// (jω: the rotational channel integrates the Euler rate, whose samples are jω times the
/// angle's; head-point kinematics cancel because the washout moves the head point itself.)
/// With translational_frame = "reid_nahon" the translational channel also filters gravity's
/// share of the simulator's tilt, R_IS·g ẑ − g ẑ ≈ g (θ, −φ, 0): the surge output gains
/// T_x g θ_sim and the sway output −T_y g φ_sim, θ_sim and φ_sim the simulator's pitch and
/// roll responses above (this step's attitude: no delay between the channels).
/// With `input`, the engine's input conditioning's low-passes come first: the specific-
/// force deviation on axis k times its force filter's response, the rotation angle times
/// its rate filter's (the spike gate and the fade-in are not linear: the OMCT's sinusoids
/// stay below the spike rates, and its settle time covers the fade).
std::complex<double> omct_linear_response(const ClassicalWashout& washout, const OmctTest& test, double omega,
                                          const OmctOptions& options, const InputConditioning* input = nullptr);

/// The exact linear response of an engine configuration's cueing chain, classical washout
/// (omct_linear_response above) or MPC, built once for many tests and frequencies.
///
/// For the MPC, the unconstrained law (MpcCueing::LinearLaw) in closed loop at its step Ts
/// = m ticks with the delay D: with z = e^{jωTs}, the plan's first jerk J (a phasor) and the
/// model state X at the step instants,
///   J = K_x (A_D X + B_D J/z) + K_v (Φ_vD X_v + Γ_vD U) + K_u U,
///   z X = A_{m−D} (A_D X + B_D J/z) + B_{m−D} J,
/// X_v the vehicle's vestibular state phasor at 1 kHz (the engine's FOH filters), U the
/// vehicle input; the response is the average over the step's ticks τ of the output phasor
/// at sm + τ, times e^{−jωτdt} (the fundamental of the 1 kHz output). It is what the OMCT
/// measures while no constraint of the plan is active and the angles are small.
class OmctLinearModel {
 public:
  explicit OmctLinearModel(const EngineParams& config);
  ~OmctLinearModel();
  OmctLinearModel(const OmctLinearModel&) = delete;
  OmctLinearModel& operator=(const OmctLinearModel&) = delete;
  std::complex<double> response(const OmctTest& test, double omega, const OmctOptions& options) const;

 private:
  struct Mpc;
  std::unique_ptr<ClassicalWashout> washout_;
  std::unique_ptr<Mpc> mpc_;
  std::unique_ptr<InputConditioning> input_;
  double dt_;
};

}  // namespace motioncue
