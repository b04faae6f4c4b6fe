#pragma once
/// \file
/// Model-predictive motion cueing (docs/cueing.md, "MPC"): every step Ts (10 ms) a quadratic
/// programme chooses the jerk of the driver's head — three translations and the z-y-x
/// attitude — over a horizon of about 2 s so that what the driver perceives on the simulator
/// (the vestibular models of perception/ on the linearised specific force and angular rate)
/// follows what they would perceive in the vehicle, returning to neutral and staying inside
/// every leg's stroke, velocity and acceleration limits (linearised through the leg Jacobian
/// around the previous plan, re-linearised every solve) and the tilt-rate thresholds.
///
/// Real time is split in two:
///  - step() and end_tick() run in the 1 kHz loop: they play the current plan (the cubic of
///    each step's jerk, exactly), switch to a new plan at its application tick, and post a
///    request every Ts. Noexcept, no allocation, no wait; they never solve.
///  - solve() takes the pending request, solves it and hands the plan back (allocation-free
///    after construction, but it takes about a millisecond: call it between ticks offline —
///    "inline" — or from a worker thread — "thread"; a plan requested at tick k applies from
///    tick k + delay either way, so both give the same commands while no solve is late).
/// A plan that arrives after its application tick is late; a solve that fails (infeasible,
/// iteration cap, a non-finite value) is failed. Either way the loop follows the last good
/// plan, and once it runs out it returns the head to neutral smoothly (the workspace guard
/// stays behind it as the last line).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "motioncue/cueing/head_input_gate.hpp"
#include "motioncue/cueing/mpc_params.hpp"
#include "motioncue/cueing/washout_output.hpp"
#include "motioncue/cueing/washout_params.hpp"
#include "motioncue/detail/triple_buffer.hpp"
#include "motioncue/engine/guard_params.hpp"
#include "motioncue/perception/vestibular_model.hpp"
#include "motioncue/platform_params.hpp"

namespace motioncue {

class MpcQp;

/// What the MPC reports, cumulated since reset (solve times in µs, over the solves done).
struct MpcStats {
  long requests = 0;
  long solves = 0;
  long late = 0;     ///< plans that arrived after their application tick (discarded)
  long failed = 0;   ///< solves that gave no usable plan (failed, or refused by the loop: a jerk not finite or absurd)
  long fallback_ticks = 0;  ///< ticks on the return-to-neutral law (no plan left)
  double solve_us_p50 = 0.0, solve_us_p99 = 0.0, solve_us_max = 0.0;
  long iterations_max = 0;
};

class MpcCueing {
 public:
  static constexpr int kCoords = 6;  ///< x_H, y_H, z_H (m), roll, pitch, yaw (rad)

  /// Validates `p` (ConfigError naming the field) and builds the prediction model, the
  /// condensed cost and the solver for the platform (configuration time; allocates).
  /// `reference` gives the head point, gravity and input limits (the cueing file's
  /// [reference] and [input_limits]); 0 ≤ `delay_ticks` < one step (so each plan is due
  /// before the next request).
  MpcCueing(const MpcParams& p, const WashoutParams& reference, const PlatformParams& platform,
            const GuardParams& guard, double dt, int delay_ticks);
  ~MpcCueing();
  MpcCueing(const MpcCueing&) = delete;
  MpcCueing& operator=(const MpcCueing&) = delete;

  /// Neutral, at rest, no plan, no pending request, counters cleared (both threads idle).
  void reset() noexcept;

  /// Tick `tick` (1, 2, … since reset) with the head motion in the vehicle: plays the plan
  /// (switching to a new one at its application tick) and writes the platform's reference
  /// motion into `out`. Real-time safe.
  WashoutStatus step(long tick, const HeadMotion& in, WashoutOutput& out) noexcept;

  /// After the tick's perception models have run: every Ts, posts the request for the plan
  /// that applies from tick + delay (the head's kinematic state, both vestibular states, the
  /// vehicle input). Real-time safe.
  void end_tick(long tick, const VestibularModel& vehicle, const VestibularModel& simulator) noexcept;

  /// This tick: a plan was late / a solve had failed (flags for EngineStatus).
  bool late_this_tick() const noexcept { return late_now_; }
  bool failed_this_tick() const noexcept { return failed_now_; }
  /// The plan in use covers this tick (false: the return-to-neutral law).
  bool planned_this_tick() const noexcept { return planned_now_; }
  /// The plan in use had a constraint active when it was solved (its legs or tilt at a limit).
  bool constrained_this_tick() const noexcept { return planned_now_ && current_.active_constraints > 0; }

  /// A request is waiting for solve().
  bool solve_pending() const noexcept { return pending_.load(std::memory_order_acquire); }
  /// Requests posted and solves finished so far (atomic counters, for a caller that waits).
  long requests_posted() const noexcept { return requests_n_.load(std::memory_order_acquire); }
  long solves_done() const noexcept { return solves_n_.load(std::memory_order_acquire); }
  /// Solves the pending request (if any) and hands the plan to the loop. Not real-time:
  /// call it between ticks (inline) or from one worker thread. Returns whether it solved.
  bool solve();

  /// Preview (offline): the vehicle's head motion at a tick, for MpcPrediction::Preview.
  /// Returns false beyond the drive's end (the last sample is then held).
  using Preview = std::function<bool(long tick, HeadMotion& head)>;
  void set_preview(Preview preview) { preview_ = std::move(preview); }

  /// Fault injection for tests: the next solve's plan is late (published after its
  /// application tick would have passed: the caller then steps on before solving), fails,
  /// or carries non-finite jerks (which the loop must refuse).
  enum class Fault { None, Fail, NotFinite };
  void inject_fault(Fault f) noexcept { fault_ = f; }

  /// The last QP solved, in the solver's scaled variables: min ½xᵀHx + fᵀx subject to
  /// lo ≤ A x ≤ hi (A row-major, rows × variables). For comparing solvers (the benchmark).
  /// Every row is soft in DAQP; the snapshot has no soft weights, so with the false-cue rows
  /// on (MpcParams::false_cue_weight) it is a harder problem than the one DAQP solved.
  struct QpSnapshot {
    int n = 0, m = 0;
    std::vector<double> H, f, A, lo, hi;
  };
  QpSnapshot last_qp() const;

  /// Thread-safe snapshot (the counters are written by both sides; read them when idle
  /// for exact figures).
  MpcStats stats() const;

  const MpcParams& params() const noexcept { return p_; }
  int step_ticks() const noexcept { return step_ticks_; }
  int delay_ticks() const noexcept { return delay_ticks_; }
  int horizon_steps() const noexcept { return horizon_; }
  /// The QP's size: variables and constraint rows.
  int qp_variables() const noexcept;
  int qp_rows() const noexcept;

  /// The unconstrained law (no constraint active): the first jerk of a plan is
  ///   J = K_x x̂ + K_v x̂_v + K_u u + K_r r
  /// with x̂ the model state (33) carried to the application tick, x̂_v the vehicle's
  /// vestibular state (15) likewise (input held), u the vehicle input (6, deviations) and r
  /// its trend (6: the step-to-step difference through two low-passes of gain trend_a each,
  /// r = [a / (1 − (1 − a) z⁻¹)]² (1 − z⁻¹) / Ts · u; K_r is 0 without a trend).
  /// With the continuous model (A, B: ẋ = A x + B·jerk; A_v, B_v: the vehicle's vestibular
  /// models; C_in: the linearised f and ω of x) it is the exact linear response that the
  /// OMCT measures while no limit is touched (tools/omct.hpp, OmctLinearModel).
  struct LinearLaw {
    Eigen::MatrixXd A, B, Av, Bv, C_in, Kx, Kv, Ku, Kr;
    double trend_a = 0.0;
    double step = 0.01, dt = 0.001;
    int step_ticks = 10, delay_ticks = 10;
  };
  LinearLaw linear_law() const;

  /// What one solve sees and returns (shared between the loop and the solver; public for
  /// the solver's implementation only).
  struct Request {
    long tick = -1;           ///< the state's tick (a multiple of the step)
    long apply_tick = -1;     ///< the plan drives the ticks after this one
    double kin[18] = {};      ///< q, q̇, q̈ per coordinate, at `tick`
    double jerk_next[6] = {}; ///< the jerk the current plan plays until apply_tick
    double sim_vest[15] = {}, veh_vest[15] = {};  ///< vestibular states, deviations from rest
    double veh_input[6] = {}; ///< the vehicle's f − (0, 0, g) and ω at the head, at `tick`
    double veh_rate[6] = {};  ///< its trend: the low-passed rate of change (units/s; MpcParams::trend_time)
  };
  struct Plan {
    long request_tick = -1, start_tick = -1;  ///< the plan's step j drives ticks (start + j·m, start + (j + 1)·m]
    bool ok = false;
    int active_constraints = 0;  ///< rows at a bound in the solution
    std::vector<double> jerk;  ///< steps × 6
  };

 private:
  void fallback_jerk(double* j) const noexcept;

  MpcParams p_;
  double dt_;
  int step_ticks_, delay_ticks_, horizon_;
  HeadInputGate gate_;
  WashoutInputLimits limits_;
  Vector3 p_PoH_P_;
  double g_;
  std::unique_ptr<MpcQp> qp_;
  // Loop side.
  double kin_[18] = {};
  Plan current_;                      // the plan being played (its own copy)
  bool have_plan_ = false;
  long awaited_request_ = -1;         // the request whose plan is expected
  long awaited_apply_ = -1;
  Vector3 f_dev_ = Vector3::Zero(), w_ = Vector3::Zero();
  // The trend of the vehicle's input (MpcParams::trend_time): the last request's sample and
  // the two low-pass stages of its step-to-step rate of change.
  double trend_prev_[6] = {}, trend_r1_[6] = {}, trend_r2_[6] = {};
  bool trend_primed_ = false;
  double trend_a_ = 0.0;  // 1 − e^(−Ts/τ_f)
  bool late_now_ = false, failed_now_ = false, planned_now_ = false;
  double rest_[15] = {};              // vestibular state at rest (f = (0, 0, g))
  // Hand-offs.
  detail::TripleBuffer<Request> requests_;
  detail::TripleBuffer<Plan> plans_;
  std::atomic<bool> pending_{false};
  Preview preview_;
  Fault fault_ = Fault::None;
  bool pending_plan_ = false;         // plans_.read_slot() waits for its application tick
  // Solver side.
  Plan solver_prev_;                  // the last plan solved (the next linearisation)
  std::vector<double> u_pred_;        // the predicted vehicle input, (steps + 1) × 6
  std::vector<double> trend_c_;       // the trend's T·(1 − e^(−t_k/T)) per step and axis, (steps + 1) × 6
  // Counters (loop: requests, late, fallback; solver: solves, failed, times).
  std::atomic<long> requests_n_{0}, late_n_{0}, fallback_n_{0}, solves_n_{0}, failed_n_{0}, rejected_n_{0};
  std::vector<std::uint32_t> solve_hist_;  // 10 µs bins, solver side
  double solve_max_us_ = 0.0;
  long iterations_max_ = 0;
};

}  // namespace motioncue
