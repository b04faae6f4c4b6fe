// The MPC's real-time side (playing plans, posting requests) and its solve (mpc_cueing.hpp).
#include "motioncue/cueing/mpc_cueing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "motioncue/cueing/simulator_cue.hpp"
#include "motioncue/detail/flush_subnormals.hpp"
#include "motioncue/kinematics/rotation.hpp"
#include "mpc_qp.hpp"

namespace motioncue {
namespace {
constexpr double kHistBin = 10.0;     // µs
constexpr std::size_t kHistBins = 100000;  // up to 1 s
constexpr double kFallbackFrequency = 2.0;  // rad/s: the return to neutral without a plan
// m/s³ or rad/s³: no plan of a platform needs more (a leg's acceleration limit of 10 m/s²
// reached in one 10 ms step is 1000 m/s³); beyond, or not finite, a plan is refused.
constexpr double kJerkBound = 1e5;

void vestibular_state(const VestibularModel& m, const Eigen::Matrix<double, 15, 1>& rest, double* out) noexcept {
  int o = 0;
  for (int a = 0; a < 3; ++a) {
    const auto& x = m.otolith_filter(a).state();
    for (int i = 0; i < 2; ++i, ++o) out[o] = x[i] - rest[o];
  }
  for (int a = 0; a < 3; ++a) {
    const auto& x = m.canal_filter(a).state();
    for (int i = 0; i < 3; ++i, ++o) out[o] = x[i] - rest[o];
  }
}
}  // namespace

MpcCueing::MpcCueing(const MpcParams& p, const WashoutParams& reference, const PlatformParams& platform,
                     const GuardParams& guard, double dt, int delay_ticks)
    : p_(p), dt_(dt), gate_(reference.input_limits, reference.gravity), limits_(reference.input_limits),
      p_PoH_P_(reference.p_PoH_P), g_(reference.gravity) {
  if (auto e = MpcParams::validate(p, dt)) throw ConfigError(*e);
  step_ticks_ = int(std::lround(p.step / dt));
  if (!(delay_ticks >= 0 && delay_ticks < step_ticks_))
    throw ConfigError(ParamError{"delay", "is " + std::to_string(delay_ticks) + " ticks; must be in [0, " +
                                              std::to_string(step_ticks_ - 1) +
                                              "] (less than one MPC step: each plan is due before the next request)"});
  delay_ticks_ = delay_ticks;
  horizon_ = p.horizon_steps();
  trend_a_ = p.trend_filter_gain();
  qp_ = std::make_unique<MpcQp>(p, reference, platform, guard, dt, delay_ticks);
  const std::size_t n = std::size_t(horizon_) * 6;
  current_.jerk.assign(n, 0.0);
  solver_prev_.jerk.assign(n, 0.0);
  plans_.for_each_slot([n](Plan& s) { s.jerk.assign(n, 0.0); });
  u_pred_.assign(std::size_t(horizon_ + 1) * 6, 0.0);
  trend_c_.assign(std::size_t(horizon_ + 1) * 6, 0.0);
  for (int k = 0; k <= horizon_; ++k)
    for (int i = 0; i < 6; ++i) trend_c_[std::size_t(6 * k + i)] = p.trend_gain(i, k);
  solve_hist_.assign(kHistBins, 0);
  for (int i = 0; i < 15; ++i) rest_[i] = qp_->rest_state()[i];
  reset();
}

MpcCueing::~MpcCueing() = default;

int MpcCueing::qp_variables() const noexcept { return qp_->variables(); }
int MpcCueing::qp_rows() const noexcept { return qp_->rows(); }
MpcCueing::LinearLaw MpcCueing::linear_law() const { return qp_->linear_law(); }
MpcCueing::QpSnapshot MpcCueing::last_qp() const { return qp_->snapshot(); }

void MpcCueing::reset() noexcept {
  std::fill(std::begin(kin_), std::end(kin_), 0.0);
  current_.ok = false;
  current_.request_tick = current_.start_tick = -1;
  have_plan_ = pending_plan_ = false;
  awaited_request_ = awaited_apply_ = -1;
  f_dev_.setZero();
  w_.setZero();
  std::fill(std::begin(trend_prev_), std::end(trend_prev_), 0.0);
  std::fill(std::begin(trend_r1_), std::end(trend_r1_), 0.0);
  std::fill(std::begin(trend_r2_), std::end(trend_r2_), 0.0);
  trend_primed_ = false;
  late_now_ = failed_now_ = planned_now_ = false;
  gate_.reset();
  requests_.clear();
  plans_.clear();
  pending_.store(false);
  solver_prev_.ok = false;
  solver_prev_.start_tick = -1;
  requests_n_ = late_n_ = fallback_n_ = solves_n_ = failed_n_ = rejected_n_ = 0;
  std::fill(solve_hist_.begin(), solve_hist_.end(), 0u);
  solve_max_us_ = 0.0;
  iterations_max_ = 0;
}

// Without a plan: each coordinate returns to neutral as a critically damped third-order
// system, j = −(ω³q + 3ω²q̇ + 3ωq̈), from wherever it is: smooth, and the guard stays behind.
void MpcCueing::fallback_jerk(double* j) const noexcept {
  const double w = kFallbackFrequency;
  for (int i = 0; i < 6; ++i)
    j[i] = -(w * w * w * kin_[3 * i] + 3.0 * w * w * kin_[3 * i + 1] + 3.0 * w * kin_[3 * i + 2]);
}

WashoutStatus MpcCueing::step(long tick, const HeadMotion& raw, WashoutOutput& out) noexcept {
  late_now_ = failed_now_ = false;
  HeadMotion in;
  const WashoutStatus status = gate_.check(raw, in, f_dev_);
  w_ = in.w_H;

  // A plan for the awaited request: it waits for its application tick.
  if (!pending_plan_ && plans_.take()) {
    const Plan& np = plans_.read_slot();
    if (np.request_tick == awaited_request_) {
      awaited_request_ = -1;
      // A plan is used only if every jerk is finite and within what a leg could follow.
      bool usable = np.ok;
      for (std::size_t i = 0; usable && i < np.jerk.size(); ++i) usable = std::abs(np.jerk[i]) < kJerkBound;
      if (usable) pending_plan_ = true;
      else {
        failed_now_ = true;
        if (np.ok) rejected_n_.fetch_add(1, std::memory_order_relaxed);  // the solver thought it fine
      }
    }  // else: a late plan of a request already given up (counted when it was late)
  }
  if (pending_plan_ && tick > plans_.read_slot().start_tick) {
    const Plan& np = plans_.read_slot();
    current_.request_tick = np.request_tick;
    current_.start_tick = np.start_tick;
    current_.ok = true;
    current_.active_constraints = np.active_constraints;
    std::copy(np.jerk.begin(), np.jerk.end(), current_.jerk.begin());
    have_plan_ = true;
    pending_plan_ = false;
  }
  if (awaited_request_ >= 0 && tick > awaited_apply_) {  // its tick has come and no plan
    late_now_ = true;
    late_n_.fetch_add(1, std::memory_order_relaxed);
    awaited_request_ = -1;
  }

  // This tick's jerk: the plan's step, or the return to neutral.
  double j[6];
  planned_now_ = false;
  if (have_plan_ && tick - 1 >= current_.start_tick) {
    const long idx = (tick - 1 - current_.start_tick) / step_ticks_;
    if (idx < long(horizon_)) {
      for (int i = 0; i < 6; ++i) j[i] = current_.jerk[std::size_t(idx * 6 + i)];
      planned_now_ = true;
    }
  }
  if (!planned_now_) {
    fallback_jerk(j);
    fallback_n_.fetch_add(1, std::memory_order_relaxed);
  }
  // The cubic over the tick, exactly.
  const double dt = dt_;
  for (int i = 0; i < 6; ++i) {
    double& q = kin_[3 * i];
    double& qd = kin_[3 * i + 1];
    double& qdd = kin_[3 * i + 2];
    q += dt * (qd + dt * (0.5 * qdd + dt * j[i] / 6.0));
    qd += dt * (qdd + 0.5 * dt * j[i]);
    qdd += dt * j[i];
  }
  out.p_head = Vector3(kin_[0], kin_[3], kin_[6]);
  out.v_head = Vector3(kin_[1], kin_[4], kin_[7]);
  out.a_head = Vector3(kin_[2], kin_[5], kin_[8]);
  out.rpy = Vector3(kin_[9], kin_[12], kin_[15]);
  out.rpy_dot = Vector3(kin_[10], kin_[13], kin_[16]);
  out.rpy_ddot = Vector3(kin_[11], kin_[14], kin_[17]);
  out.rpy_hp = out.rpy;
  out.rpy_tilt.setZero();
  out.f_scaled = f_dev_;
  out.w_scaled = w_;
  out.tilt_rate_limited = false;
  platform_motion_from_head(out.p_head, out.v_head, out.a_head, rotation_from_rpy(out.rpy), out.rpy, out.rpy_dot,
                            out.rpy_ddot, p_PoH_P_, out.platform);
  return status;
}

void MpcCueing::end_tick(long tick, const VestibularModel& vehicle, const VestibularModel& simulator) noexcept {
  if (tick % step_ticks_ != 0) return;
  Request& r = requests_.write_slot();
  r.tick = tick;
  r.apply_tick = tick + delay_ticks_;
  std::copy(std::begin(kin_), std::end(kin_), r.kin);
  // The jerk played from here to the application tick (one value: the delay is < a step):
  // that of the plan waiting to start here, else of the plan in use, else the fallback's.
  const Plan* plan = pending_plan_ && plans_.read_slot().start_tick <= tick ? &plans_.read_slot()
                     : have_plan_                                        ? &current_
                                                                         : nullptr;
  if (plan && tick >= plan->start_tick && (tick - plan->start_tick) / step_ticks_ < long(horizon_)) {
    const long idx = (tick - plan->start_tick) / step_ticks_;
    for (int i = 0; i < 6; ++i) r.jerk_next[i] = plan->jerk[std::size_t(idx * 6 + i)];
  } else {
    fallback_jerk(r.jerk_next);
  }
  vestibular_state(simulator, qp_->rest_state(), r.sim_vest);
  vestibular_state(vehicle, qp_->rest_state(), r.veh_vest);
  for (int i = 0; i < 3; ++i) r.veh_input[i] = f_dev_[i], r.veh_input[3 + i] = w_[i];
  // The trend: the step-to-step difference, twice low-passed (none on the first request,
  // so that a drive starting in motion does not start with a step of its rate).
  for (int i = 0; i < 6; ++i) {
    const double d = trend_primed_ ? (r.veh_input[i] - trend_prev_[i]) / p_.step : 0.0;
    trend_prev_[i] = r.veh_input[i];
    trend_r1_[i] += trend_a_ * (d - trend_r1_[i]);
    trend_r2_[i] += trend_a_ * (trend_r1_[i] - trend_r2_[i]);
    r.veh_rate[i] = trend_r2_[i];
  }
  trend_primed_ = true;
  requests_.publish();
  pending_.store(true, std::memory_order_release);
  awaited_request_ = tick;
  awaited_apply_ = r.apply_tick;
  requests_n_.fetch_add(1, std::memory_order_relaxed);
}

bool MpcCueing::solve() {
  // The solver thread's result must be the inline solve's, to the bit: the same mode as
  // Engine::step (detail/flush_subnormals.hpp).
  const detail::FlushSubnormals ftz;
  if (!pending_.exchange(false, std::memory_order_acq_rel)) return false;
  if (!requests_.take()) return false;
  const Request& r = requests_.read_slot();
  // The vehicle's input over the horizon, deviations from rest.
  const int N = horizon_;
  const auto clampv = [](double v, double lim) { return std::max(-lim, std::min(lim, v)); };
  const WashoutInputLimits& lim = limits_;
  if (p_.prediction == MpcPrediction::Preview && preview_) {
    double last[6];
    std::copy(r.veh_input, r.veh_input + 6, last);
    for (int k = 0; k <= N; ++k) {
      HeadMotion h;
      if (preview_(r.apply_tick + long(k) * step_ticks_, h) && h.f_H.allFinite() && h.w_H.allFinite())
        for (int i = 0; i < 3; ++i) {
          last[i] = clampv(h.f_H[i] - (i == 2 ? g_ : 0.0), lim.specific_force);
          last[3 + i] = clampv(h.w_H[i], lim.angular_rate);
        }
      std::copy(last, last + 6, u_pred_.begin() + 6 * k);
    }
  } else {
    // Hold or decay, each axis with its trend: u_k = w_k·(u₀ + r·c_k), c_k = T·(1 − e^(−t_k/T))
    // (from the application tick; the delay is carried with u₀ held, as in the QP). The
    // extrapolation is clamped to the input limits, as the preview is. Not in preview mode
    // (trend_c_ is 0 there), even when it has no recorded future and falls back to the hold.
    const double decay = p_.prediction == MpcPrediction::Decay ? std::exp(-p_.step / p_.decay_time) : 1.0;
    double w = 1.0;
    for (int k = 0; k <= N; ++k, w *= decay)
      for (int i = 0; i < 6; ++i) {
        const double c = trend_c_[std::size_t(6 * k + i)];
        u_pred_[std::size_t(6 * k + i)] =
            c > 0.0 ? w * clampv(r.veh_input[i] + r.veh_rate[i] * c, i < 3 ? lim.specific_force : lim.angular_rate)
                : w * r.veh_input[i];
      }
  }
  Plan& out = plans_.write_slot();
  out.request_tick = r.tick;
  out.start_tick = r.apply_tick;
  int iterations = 0, active = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const int flag = qp_->solve(r, solver_prev_, u_pred_.data(), out.jerk.data(), iterations, active);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  out.ok = flag > 0;
  out.active_constraints = active;
  if (fault_ == Fault::Fail) out.ok = false;
  if (fault_ == Fault::NotFinite) out.jerk[0] = std::numeric_limits<double>::quiet_NaN();
  fault_ = Fault::None;
  if (!out.ok) {
    failed_n_.fetch_add(1, std::memory_order_relaxed);
  } else if (std::isfinite(out.jerk[0])) {  // (a plan the loop refuses is counted there)
    solver_prev_.ok = true;
    solver_prev_.request_tick = out.request_tick;
    solver_prev_.start_tick = out.start_tick;
    std::copy(out.jerk.begin(), out.jerk.end(), solver_prev_.jerk.begin());
  }
  solve_hist_[std::min(kHistBins - 1, std::size_t(us / kHistBin))] += 1;
  solve_max_us_ = std::max(solve_max_us_, us);
  iterations_max_ = std::max<long>(iterations_max_, iterations);
  solves_n_.fetch_add(1, std::memory_order_relaxed);
  plans_.publish();
  return true;
}

MpcStats MpcCueing::stats() const {
  MpcStats s;
  s.requests = requests_n_.load();
  s.solves = solves_n_.load();
  s.late = late_n_.load();
  s.failed = failed_n_.load() + rejected_n_.load();
  s.fallback_ticks = fallback_n_.load();
  s.solve_us_max = solve_max_us_;
  s.iterations_max = iterations_max_;
  long total = 0;
  for (std::uint32_t c : solve_hist_) total += long(c);
  const auto percentile = [&](double q) {
    const long want = long(std::ceil(q * double(total)));
    long seen = 0;
    for (std::size_t b = 0; b < solve_hist_.size(); ++b)
      if ((seen += long(solve_hist_[b])) >= want) return double(b + 1) * kHistBin;  // bin upper edge
    return 0.0;
  };
  if (total > 0) {
    s.solve_us_p50 = percentile(0.5);
    s.solve_us_p99 = percentile(0.99);
  }
  return s;
}

}  // namespace motioncue
