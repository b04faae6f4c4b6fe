// The MPC's model, condensing and QP (mpc_qp.hpp; docs/cueing.md, "MPC").
#include "mpc_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

#include "motioncue/cueing/euler_rates.hpp"
#include "motioncue/cueing/simulator_cue.hpp"
#include "motioncue/kinematics/rotation.hpp"

namespace motioncue {
namespace {

using Mat = MpcQp::Mat;

// Indices: coordinate i's position, rate, acceleration.
constexpr int iq(int i) { return 3 * i; }
constexpr int iqd(int i) { return 3 * i + 1; }
constexpr int iqdd(int i) { return 3 * i + 2; }
constexpr int kRoll = 3, kPitch = 4;

// The six vestibular channels (otolith x, y, z; canal x, y, z) as continuous systems, and
// where their states sit in x (offset from 18) and in the vehicle's 15-state vector.
struct Channel {
  Mat A, B, C;
  int offset;
};
std::vector<Channel> vestibular_channels() {
  const OtolithParams o;
  const CanalParams c;
  std::vector<Channel> ch;
  int off = 0;
  for (int k = 0; k < 3; ++k) {
    const auto s = otolith_lti(o.tau_L(k), o.tau_s(k), o.tau_a(k), o.gain(k));
    ch.push_back({s.A, s.B, s.C, off});
    off += 2;
  }
  for (int k = 0; k < 3; ++k) {
    const auto s = canal_lti(c.T_L(k), c.T_s(k), c.T_a(k));
    ch.push_back({s.A, s.B, s.C, off});
    off += 3;
  }
  return ch;
}

// exp([[A·T, B·T], [0, 0]]) → (Φ, Γ) of the ZOH discretisation.
void zoh(const Mat& A, const Mat& B, double T, Mat& Phi, Mat& Gam) {
  const int n = int(A.rows()), m = int(B.cols());
  Mat M = Mat::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * T;
  M.topRightCorner(n, m) = B * T;
  const Mat X = M.exp();
  Phi = X.topLeftCorner(n, n);
  Gam = X.topRightCorner(n, m);
}

// The first-order-hold discretisation of lti_filter.hpp for a single-input block.
void foh(const Mat& A, const Mat& B, double T, Mat& Phi, Mat& Ga, Mat& Gb) {
  const int n = int(A.rows());
  Mat G = Mat::Zero(n + 2, n + 2);
  G.topLeftCorner(n, n) = A * T;
  G.block(0, n, n, 1) = B * T;
  G(n, n + 1) = 1.0;
  const Mat X = G.exp();
  Phi = X.topLeftCorner(n, n);
  Ga = X.block(0, n, n, 1);
  Gb = X.block(0, n + 1, n, 1);
}

// Discrete algebraic Riccati equation by the structured doubling algorithm:
// P = Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA.
Mat dare(const Mat& A, const Mat& B, const Mat& Q, const Mat& R) {
  const int n = int(A.rows());
  Mat Ak = A, Gk = B * R.ldlt().solve(B.transpose()), Hk = Q;
  const Mat I = Mat::Identity(n, n);
  for (int it = 0; it < 200; ++it) {
    const Eigen::PartialPivLU<Mat> W(I + Gk * Hk);
    const Mat WA = W.solve(Ak), WG = W.solve(Gk);
    const Mat H_next = Hk + Ak.transpose() * Hk * WA;
    Gk = Gk + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    const double change = (H_next - Hk).norm(), size = H_next.norm();
    Hk = 0.5 * (H_next + H_next.transpose());
    if (change <= 1e-12 * size) return Hk;
  }
  throw ConfigError(ParamError{"jerk_weight", "the MPC's terminal cost (a Riccati equation) did not converge; "
                                              "the weights leave a mode of the platform uncontrolled"});
}

}  // namespace

MpcQp::MpcQp(const MpcParams& p, const WashoutParams& reference, const PlatformParams& platform,
             const GuardParams& guard, double dt, int delay_ticks)
    : p_(p), model_(platform), h_(reference.p_PoH_P), g_(reference.gravity), Ts_(p.step) {
  m_step_ = int(std::lround(p.step / dt));
  D_ = delay_ticks;
  N_ = p.horizon_steps();
  nb_ = int(p.blocks.size());
  nU_ = kNu * nb_;
  for (int b = 0; b < nb_; ++b)
    for (int k = 0; k < p.blocks[std::size_t(b)]; ++k) block_of_.push_back(b);

  // ---- continuous model ---------------------------------------------------------------------
  Mat A = Mat::Zero(kNx, kNx), B = Mat::Zero(kNx, kNu);
  for (int i = 0; i < 6; ++i) {
    A(iq(i), iqd(i)) = 1.0;
    A(iqd(i), iqdd(i)) = 1.0;
    B(iqdd(i), i) = 1.0;
  }
  Cin_ = Mat::Zero(6, kNx);
  Cin_(0, iqdd(0)) = 1.0, Cin_(0, iq(kPitch)) = -g_;  // f_x = ẍ − g·pitch
  Cin_(1, iqdd(1)) = 1.0, Cin_(1, iq(kRoll)) = g_;    // f_y = ÿ + g·roll
  Cin_(2, iqdd(2)) = 1.0;                              // f_z = z̈
  Cin_(3, iqd(3)) = 1.0, Cin_(4, iqd(4)) = 1.0, Cin_(5, iqd(5)) = 1.0;
  Cy_ = Mat::Zero(6, kNx);
  const std::vector<Channel> ch = vestibular_channels();
  Phiv_ = Mat::Zero(kNv, kNv), Gav_ = Mat::Zero(kNv, 6), Gbv_ = Mat::Zero(kNv, 6), Cv_ = Mat::Zero(6, kNv);
  PhivD_ = Mat::Identity(kNv, kNv), GavD_ = Mat::Zero(kNv, 6);
  Avc_ = Mat::Zero(kNv, kNv), Bvc_ = Mat::Zero(kNv, 6);
  for (int a = 0; a < 6; ++a) {
    const Channel& c = ch[std::size_t(a)];
    const int n = int(c.A.rows()), o = 18 + c.offset;
    A.block(o, o, n, n) = c.A;
    A.block(o, 0, n, kNx) += c.B * Cin_.row(a);
    Cy_.block(a, o, 1, n) = c.C;
    Mat P, Ga, Gb;
    foh(c.A, c.B, Ts_, P, Ga, Gb);
    Phiv_.block(c.offset, c.offset, n, n) = P;
    Gav_.block(c.offset, a, n, 1) = Ga;
    Gbv_.block(c.offset, a, n, 1) = Gb;
    Cv_.block(a, c.offset, 1, n) = c.C;
    Avc_.block(c.offset, c.offset, n, n) = c.A;
    Bvc_.block(c.offset, a, n, 1) = c.B;
    if (D_ > 0) {
      foh(c.A, c.B, D_ * dt, P, Ga, Gb);
      PhivD_.block(c.offset, c.offset, n, n) = P;
      GavD_.block(c.offset, a, n, 1) = Ga;  // held input over the delay: x' = Φx + Γa u
    }
    // At rest the otoliths see (0, 0, g): the engine's states minus this are deviations.
    const Eigen::VectorXd x_rest = -c.A.fullPivLu().solve(c.B * (a == 2 ? g_ : 0.0));
    rest_.segment(c.offset, n) = x_rest;
  }
  Ac_ = A, Bc_ = B;
  zoh(A, B, Ts_, Ad_, Bd_);
  if (D_ > 0) zoh(A, B, D_ * dt, AdD_, BdD_);
  else AdD_ = Mat::Identity(kNx, kNx), BdD_ = Mat::Zero(kNx, kNu);

  // ---- cost -----------------------------------------------------------------------------------
  const OtolithParams oto;
  const CanalParams can;
  Mat W = Mat::Zero(6, 6);
  for (int a = 0; a < 6; ++a) {
    threshold_[std::size_t(a)] = a < 3 ? oto.threshold(a) : can.threshold(a - 3);
    W(a, a) = p.perception_weight[std::size_t(a)] / (threshold_[std::size_t(a)] * threshold_[std::size_t(a)]);
  }
  // The legs' Jacobian with respect to the head coordinates at neutral: the neutral-return
  // terms weigh each coordinate by the stroke it costs.
  Matrix6 J0;
  {
    LegVector L, bias;
    const double z[6] = {0, 0, 0, 0, 0, 0};
    legs_at(z, z, z, L, J0, bias);
  }
  Mat Sq = Mat::Zero(6, kNx), Sqd = Mat::Zero(6, kNx), Sqdd = Mat::Zero(6, kNx);
  for (int i = 0; i < 6; ++i) Sq(i, iq(i)) = 1.0, Sqd(i, iqd(i)) = 1.0, Sqdd(i, iqdd(i)) = 1.0;
  const Mat JSq = Mat(J0) * Sq / 0.25, JSqd = Mat(J0) * Sqd / 0.5;
  const Mat Q = Cy_.transpose() * W * Cy_ + p.neutral_position_weight * JSq.transpose() * JSq +
                p.neutral_velocity_weight * JSqd.transpose() * JSqd +
                p.acceleration_weight * Sqdd.transpose() * Sqdd;
  Mat R = Mat::Zero(kNu, kNu);
  for (int i = 0; i < kNu; ++i) R(i, i) = p.jerk_weight[std::size_t(i)];
  const Mat P_inf = dare(Ad_, Bd_, Q, R);
  const Mat Pt = P_inf + p.terminal_position_weight * JSq.transpose() * JSq +
                 p.terminal_velocity_weight * JSqd.transpose() * JSqd;

  // ---- condensing: x_k = Φ_k x0 + X_k U ----------------------------------------------------------
  // Knots: the end of every block (the constraints are imposed there).
  std::vector<int> knot_steps;
  {
    int s = 0;
    for (int b : p.blocks) knot_steps.push_back(s += b);
  }
  H_ = Mat::Zero(nU_, nU_);
  F_ = Mat::Zero(nU_, kNx);
  L_.assign(std::size_t(N_ + 1), Mat());
  Mat X = Mat::Zero(kNx, nU_), Phi = Mat::Identity(kNx, kNx);
  const Mat CyW = Cy_.transpose() * W;  // 33 × 6
  std::size_t next_knot = 0;
  for (int k = 0; k < N_; ++k) {
    X = Ad_ * X;
    X.middleCols(kNu * block_of_[std::size_t(k)], kNu) += Bd_;
    Phi = Ad_ * Phi;
    H_.block(kNu * block_of_[std::size_t(k)], kNu * block_of_[std::size_t(k)], kNu, kNu) += 2.0 * R;
    const Mat QX = Q * X;
    H_ += 2.0 * X.transpose() * QX;
    F_ += 2.0 * QX.transpose() * Phi;
    L_[std::size_t(k + 1)] = -2.0 * X.transpose() * CyW;
    if (k + 1 == N_) {
      const Mat PX = Pt * X;
      H_ += 2.0 * X.transpose() * PX;
      F_ += 2.0 * PX.transpose() * Phi;
    }
    if (next_knot < knot_steps.size() && k + 1 == knot_steps[next_knot]) {
      Knot kn;
      kn.step = k + 1;
      kn.SqX = Sq * X, kn.SqdX = Sqd * X, kn.SqddX = Sqdd * X;
      kn.SqPhi = Sq * Phi, kn.SqdPhi = Sqd * Phi, kn.SqddPhi = Sqdd * Phi;
      // Rows too close to the start hardly depend on the decision (a jerk moves the length
      // only by T³/6 in the first step): they are fixed by the state and left out.
      kn.acc = kn.step >= 1;
      kn.vel = kn.step >= 2;
      kn.len = kn.step >= 3;
      kn.tilt = kn.step >= 2;
      kn.CyX = Cy_ * X, kn.CyPhi = Cy_ * Phi;
      kn.steps = p.blocks[std::size_t(next_knot)];
      knots_.push_back(std::move(kn));
      ++next_knot;
    }
  }
  H_ = 0.5 * (H_ + H_.transpose());
  // Jacobi scaling: the blocks' jerks differ by orders of magnitude in their effect.
  scale_ = H_.diagonal().cwiseSqrt().cwiseInverse();
  const Mat Hs = scale_.asDiagonal() * H_ * scale_.asDiagonal();

  // ---- the plan's limits ----------------------------------------------------------------------------
  const PlatformLimits& lim = platform.limits;
  const double lo = guard.usable_stroke_min(lim) + p.stroke_margin, hi = guard.usable_stroke_max(lim) - p.stroke_margin;
  for (Eigen::Index l = 0; l < Eigen::Index(kLegs); ++l) {
    const double L0 = model_.neutral_lengths()[l];
    len_lo_[l] = std::max(lo, L0 - p.stroke_use_max * (L0 - lim.leg_length_min));
    len_hi_[l] = std::min(hi, L0 + p.stroke_use_max * (lim.leg_length_max - L0));
    if (!(len_lo_[l] < L0 && L0 < len_hi_[l]))
      throw ConfigError(ParamError{"stroke_margin", "leaves leg " + std::to_string(l + 1) +
                                                        " no stroke around its neutral length"});
  }
  // The lateral stroke budget: the share of each leg's excursion that the head's sway and
  // roll cause, Σ_{c ∈ {y, roll}} ∂L/∂q_c · q_c, within this fraction of the leg's stroke on
  // either side of neutral (docs/cueing.md, "The lateral stroke budget").
  lat_on_ = p.lateral_stroke_use_max > 0.0;
  for (Eigen::Index l = 0; l < Eigen::Index(kLegs); ++l) {
    const double L0 = model_.neutral_lengths()[l];
    lat_lo_[l] = -p.lateral_stroke_use_max * (L0 - lim.leg_length_min);
    lat_hi_[l] = p.lateral_stroke_use_max * (lim.leg_length_max - L0);
  }
  app_lo_ = lo, app_hi_ = hi;
  // Rows per knot: the legs' (length, lateral budget, speed, approach line, acceleration) and
  // the two tilt rates; then, where the knot has tilt rows, one per capped perceived-rate axis
  // and one per false-cue axis.
  const int lat_rows = int(lat_on_);
  const auto fixed_rows = [lat_rows](const Knot& kn) {
    return int(kLegs) * (int(kn.len) * (1 + lat_rows) + int(kn.vel) + int(kn.acc) + int(kn.vel)) + 2 * int(kn.tilt);
  };
  int n_pe = 0, n_fc = 0;
  for (double c : p.perceived_rate_error_max) n_pe += c > 0.0;
  for (double w : p.false_cue_weight) n_fc += w > 0.0;
  for (const Knot& kn : knots_) m_ += fixed_rows(kn) + (n_pe + n_fc) * int(kn.tilt);
  yv_knot_.assign(6 * knots_.size(), 0.0);

  // ---- DAQP ---------------------------------------------------------------------------------------
  Hs_.resize(std::size_t(nU_ * nU_));
  for (int i = 0; i < nU_; ++i)
    for (int j = 0; j < nU_; ++j) Hs_[std::size_t(i * nU_ + j)] = Hs(i, j);
  f_.assign(std::size_t(nU_), 0.0);
  A_.assign(std::size_t(m_ * nU_), 0.0);
  bu_.assign(std::size_t(m_), 1.0);
  bl_.assign(std::size_t(m_), -1.0);
  sense_.assign(std::size_t(m_), DAQP_SOFT);  // every row soft: a state outside a limit never makes the QP infeasible
  for (int i = 0; i < m_; ++i) A_[std::size_t(i * nU_ + (i % nU_))] = 1.0;  // placeholder rows for the setup
  qp_.n = nU_;
  qp_.m = m_;
  qp_.ms = 0;
  qp_.H = Hs_.data();
  qp_.f = f_.data();
  qp_.A = A_.data();
  qp_.bupper = bu_.data();
  qp_.blower = bl_.data();
  qp_.sense = sense_.data();
  daqp_default_settings(&settings_);
  settings_.iter_limit = p.max_iterations;
  settings_.rho_soft = 1e-6;  // the soft rows' slack costs 1/ρ: limits are kept unless infeasible
  work_.settings = &settings_;
  double setup_time = 0.0;
  const int flag = setup_daqp(&qp_, &work_, &setup_time);
  if (flag < 0) throw ConfigError(ParamError{"blocks", "the MPC's QP could not be set up (DAQP " + std::to_string(flag) + ")"});
  bool pe_soft = false;  // a capped axis with a weight
  for (int a = 0; a < 3; ++a) pe_soft |= p.perceived_rate_error_max[std::size_t(a)] > 0.0 && p.perceived_rate_error_weight[std::size_t(a)] > 0.0;
  if (n_fc > 0 || pe_soft) {
    // A false-cue row's slack s costs s²/(2ρ) in DAQP's objective, which is the condensed cost
    // (½ŨᵀH̃Ũ + f̃ᵀŨ = the sum of the stage costs): for the excess δ = s·n beyond the band
    // (n: the row's norm in the scaled variables, constant) to cost as w·(δ/θ)² at each of
    // the block's b steps, ρ = θ²/(2·w·b·n²). The same for a perceived-rate cap's row when
    // it has a weight (else it keeps the hard rows' ρ: 0 selects settings_.rho_soft).
    rho_l_.assign(std::size_t(m_), 0.0);
    rho_u_.assign(std::size_t(m_), 0.0);
    const auto rho_of = [&](const Knot& kn, int a, double w) {
      const double th = threshold_[std::size_t(a)];
      const double n = (kn.CyX.row(a).cwiseProduct(scale_.transpose())).norm();
      return n > 1e-12 ? th * th / (2.0 * w * kn.steps * n * n) : 0.0;
    };
    int row = 0;
    for (const Knot& kn : knots_) {
      row += fixed_rows(kn);
      if (!kn.tilt) continue;
      for (int a = 0; a < 3; ++a) {
        if (!(p.perceived_rate_error_max[std::size_t(a)] > 0.0)) continue;
        if (p.perceived_rate_error_weight[std::size_t(a)] > 0.0)
          rho_l_[std::size_t(row)] = rho_u_[std::size_t(row)] = rho_of(kn, 3 + a, p.perceived_rate_error_weight[std::size_t(a)]);
        ++row;
      }
      for (int a = 0; a < 6; ++a) {
        if (!(p.false_cue_weight[std::size_t(a)] > 0.0)) continue;
        rho_l_[std::size_t(row)] = rho_u_[std::size_t(row)] = rho_of(kn, a, p.false_cue_weight[std::size_t(a)]);
        ++row;
      }
    }
    if (!daqp_allocate_soft_weights(&work_) || !daqp_set_soft_weights(&work_, rho_l_.data(), rho_u_.data(), nullptr, nullptr))
      throw ConfigError(ParamError{n_fc > 0 ? "false_cue_weight" : "perceived_rate_error_weight",
                                   "needs DAQP's per-row soft weights: this build of DAQP has none, "
                                   "or their memory could not be allocated"});
  }
  setup_ = true;
  x_sol_.assign(std::size_t(nU_), 0.0);
  a_row_.setZero(nU_);
  v_row_.setZero(nU_);
  lam_.assign(std::size_t(m_), 0.0);
  g_vec_ = Vec::Zero(nU_), x0_ = Vec::Zero(kNx), xv_ = Vec::Zero(kNv), yref_ = Vec::Zero(6 * (N_ + 1));
  U_ = Vec::Zero(nU_);
}

MpcQp::~MpcQp() {
  if (setup_) {
    work_.settings = nullptr;  // ours, not DAQP's
    free_daqp_workspace(&work_);
    free_daqp_ldp(&work_);
  }
}

void MpcQp::head_pose(const double* q, PlatformPose& pose) const noexcept {
  const Vector3 rpy(q[3], q[4], q[5]);
  pose.R_BP = rotation_from_rpy(rpy);
  pose.p_NoPo_B = Vector3(q[0], q[1], q[2]) + h_ - pose.R_BP * h_;
}

// Leg lengths, their Jacobian with respect to the head coordinates (central differences;
// 12 inverse kinematics at 20 ns each) and the velocity terms of their acceleration
// (L̈ − J q̈) at a head state.
void MpcQp::legs_at(const double* q, const double* qd, const double* qdd, LegVector& L, Matrix6& J,
                    LegVector& bias) noexcept {
  PlatformPose pose;
  head_pose(q, pose);
  L = leg_lengths(model_, pose);
  constexpr double d = 1e-6;
  double qq[6];
  for (int i = 0; i < 6; ++i) {
    std::copy(q, q + 6, qq);
    qq[i] = q[i] + d;
    head_pose(qq, pose);
    const LegVector Lp = leg_lengths(model_, pose);
    qq[i] = q[i] - d;
    head_pose(qq, pose);
    J.col(i) = (Lp - leg_lengths(model_, pose)) / (2.0 * d);
  }
  const Vector3 rpy(q[3], q[4], q[5]), rpy_d(qd[3], qd[4], qd[5]), rpy_dd(qdd[3], qdd[4], qdd[5]);
  PlatformMotion pm;
  platform_motion_from_head(Vector3(q[0], q[1], q[2]), Vector3(qd[0], qd[1], qd[2]), Vector3(qdd[0], qdd[1], qdd[2]),
                            rotation_from_rpy(rpy), rpy, rpy_d, rpy_dd, h_, pm);
  LegState s;
  leg_state(model_, pm, geo_, s);
  Vector6 a;
  for (int i = 0; i < 6; ++i) a[i] = qdd[i];
  bias = s.acceleration - J * a;
}

int MpcQp::solve(const MpcCueing::Request& r, const MpcCueing::Plan& prev, const double* u_pred, double* jerk,
                 int& iterations, int& active) {
  iterations = 0;
  active = 0;
  // The initial state at the application tick: the request's state carried over the delay
  // with the jerk being played.
  Eigen::Matrix<double, kNx, 1> x;
  for (int i = 0; i < 18; ++i) x[i] = r.kin[i];
  for (int i = 0; i < kNv; ++i) x[18 + i] = r.sim_vest[i];
  Eigen::Matrix<double, kNu, 1> jn;
  for (int i = 0; i < kNu; ++i) jn[i] = r.jerk_next[i];
  x0_.noalias() = AdD_ * x + BdD_ * jn;
  // u0: the vehicle's six inputs (GavD_ is kNv x 6). It was a kNv-vector with nine elements
  // unset: an invalid product that Eigen's assertion caught in the sanitizer build (Release,
  // without assertions, read the first six, so its results are unchanged).
  Eigen::Matrix<double, kNv, 1> xv;
  Eigen::Matrix<double, 6, 1> u0;
  for (int i = 0; i < kNv; ++i) xv[i] = r.veh_vest[i];
  for (int i = 0; i < 6; ++i) u0[i] = r.veh_input[i];
  xv_.noalias() = PhivD_ * xv + GavD_ * u0;

  // The perceived vehicle over the horizon (FOH on the predicted input samples).
  g_vec_.noalias() = F_ * x0_;
  {
    Eigen::Matrix<double, kNv, 1> s = xv_;
    std::size_t kk = 0;
    for (int k = 0; k < N_; ++k) {
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> uk(u_pred + 6 * k), uk1(u_pred + 6 * (k + 1));
      const Eigen::Matrix<double, kNv, 1> next = Phiv_ * s + (Gav_ - Gbv_) * uk + Gbv_ * uk1;
      s = next;
      const Eigen::Matrix<double, 6, 1> y = Cv_ * s;
      g_vec_.noalias() += L_[std::size_t(k + 1)] * y;
      if (kk < knots_.size() && knots_[kk].step == k + 1) {
        for (int a = 0; a < 6; ++a) yv_knot_[6 * kk + std::size_t(a)] = y[a];
        ++kk;
      }
    }
  }
  for (int i = 0; i < nU_; ++i) f_[std::size_t(i)] = scale_[i] * g_vec_[i];

  // Constraint rows around the previous plan, shifted to this application tick.
  double qk[18];
  for (int i = 0; i < 18; ++i) qk[i] = x0_[i];
  std::size_t next_knot = 0;
  int row = 0;
  const double T = Ts_;
  LegVector L, bias;
  Matrix6 J;
  Eigen::Matrix<double, 1, Eigen::Dynamic>& a_row = a_row_;  // the workspace: no allocation per solve
  Eigen::Matrix<double, 1, Eigen::Dynamic>& v_row = v_row_;
  Eigen::Matrix<double, 6, 1> q_fix, qd_fix, qdd_fix, qbar, qdbar, qddbar;
  const auto put = [&](const Eigen::Matrix<double, 1, Eigen::Dynamic>& unscaled, double lo, double hi) {
    const double n = (unscaled.cwiseProduct(scale_.transpose())).norm();
    const double inv = n > 1e-12 ? 1.0 / n : 0.0;
    for (int c = 0; c < nU_; ++c) A_[std::size_t(row * nU_ + c)] = unscaled[c] * scale_[c] * inv;
    // ±1e30: no bound (DAQP_INF); a NaN bound stays NaN (the solve then fails, as it should).
    bl_[std::size_t(row)] = n > 1e-12 && !(lo <= -1e30) ? lo * inv : -1e30;
    bu_[std::size_t(row)] = n > 1e-12 && !(hi >= 1e30) ? hi * inv : 1e30;
    ++row;
  };
  for (int k = 1; k <= N_ && next_knot < knots_.size(); ++k) {
    // Previous plan's jerk for this step (the plan being played, one step on), else none.
    double j[6] = {0, 0, 0, 0, 0, 0};
    if (prev.ok) {
      const long tick0 = r.apply_tick + long(k - 1) * m_step_;
      const long idx = (tick0 - prev.start_tick) / m_step_;
      if (tick0 >= prev.start_tick && idx < long(N_))
        for (int i = 0; i < 6; ++i) j[i] = prev.jerk[std::size_t(idx * 6 + i)];
    }
    for (int i = 0; i < 6; ++i) {
      double& q = qk[3 * i];
      double& qd = qk[3 * i + 1];
      double& qdd = qk[3 * i + 2];
      q += T * (qd + T * (0.5 * qdd + T * j[i] / 6.0));
      qd += T * (qdd + 0.5 * T * j[i]);
      qdd += T * j[i];
    }
    const Knot& kn = knots_[next_knot];
    if (k != kn.step) continue;
    ++next_knot;
    for (int i = 0; i < 6; ++i) qbar[i] = qk[3 * i], qdbar[i] = qk[3 * i + 1], qddbar[i] = qk[3 * i + 2];
    legs_at(qbar.data(), qdbar.data(), qddbar.data(), L, J, bias);
    q_fix.noalias() = kn.SqPhi * x0_;
    qd_fix.noalias() = kn.SqdPhi * x0_;
    qdd_fix.noalias() = kn.SqddPhi * x0_;
    for (Eigen::Index l = 0; l < Eigen::Index(kLegs); ++l) {
      const auto Jl = J.row(l);
      const double len0 = L[l] + Jl.dot(q_fix - qbar);  // the length at U = 0
      const double vel0 = Jl.dot(qd_fix), acc0 = Jl.dot(qdd_fix) + bias[l];
      if (kn.len) {
        a_row.noalias() = Jl * kn.SqX;
        put(a_row, len_lo_[l] - len0, len_hi_[l] - len0);
        if (lat_on_) {
          // the excursion from sway (q_y) and roll (q_roll) alone, at U = 0 and per unit U
          a_row.noalias() = Jl[1] * kn.SqX.row(1) + Jl[3] * kn.SqX.row(3);
          const double lat0 = Jl[1] * q_fix[1] + Jl[3] * q_fix[3];
          put(a_row, lat_lo_[l] - lat0, lat_hi_[l] - lat0);
        }
      }
      if (kn.vel) {
        v_row.noalias() = Jl * kn.SqdX;
        put(v_row, -p_.leg_velocity_max - vel0, p_.leg_velocity_max - vel0);
        // The approach line: L̇ + κ L within [κ lo, κ hi] towards the usable stroke's ends.
        a_row.noalias() = Jl * kn.SqX;
        a_row = v_row + p_.approach_rate * a_row;
        const double c0 = vel0 + p_.approach_rate * len0;
        put(a_row, p_.approach_rate * app_lo_ - c0, p_.approach_rate * app_hi_ - c0);
      }
      if (kn.acc) {
        a_row.noalias() = Jl * kn.SqddX;
        put(a_row, -p_.leg_acceleration_max - acc0, p_.leg_acceleration_max - acc0);
      }
    }
    if (kn.tilt) {
      v_row = kn.SqdX.row(kRoll);
      put(v_row, -p_.roll_rate_max - qd_fix[kRoll], p_.roll_rate_max - qd_fix[kRoll]);
      v_row = kn.SqdX.row(kPitch);
      put(v_row, -p_.pitch_rate_max - qd_fix[kPitch], p_.pitch_rate_max - qd_fix[kPitch]);
      // The perceived angular-rate error within its caps, about the vehicle's predicted perception.
      for (int a = 0; a < 3; ++a) {
        const double cap = p_.perceived_rate_error_max[std::size_t(a)];
        if (!(cap > 0.0)) continue;
        const double v = yv_knot_[6 * (next_knot - 1) + std::size_t(3 + a)];
        const double s0 = kn.CyPhi.row(3 + a).dot(x0_);
        v_row = kn.CyX.row(3 + a);
        put(v_row, v - cap - s0, v + cap - s0);
      }
      // No false cue: beyond ±margin·θ the simulator's perceived deviation only on the side
      // of the vehicle's predicted one (both sides closed while that is within ±θ/10).
      for (int a = 0; a < 6; ++a) {
        if (!(p_.false_cue_weight[std::size_t(a)] > 0.0)) continue;
        const double th = threshold_[std::size_t(a)];
        const double v = yv_knot_[6 * (next_knot - 1) + std::size_t(a)];
        const double s0 = kn.CyPhi.row(a).dot(x0_);
        const double m = p_.false_cue_margin * th;
        v_row = kn.CyX.row(a);
        put(v_row, v < -0.1 * th ? -1e30 : -m - s0, v > 0.1 * th ? 1e30 : m - s0);
      }
    }
  }
  if (row != m_) return DAQP_EXIT_UNSUPPORTED;  // cannot happen: the layout is fixed at construction

  const int upd = daqp_update_ldp(DAQP_UPDATE_M | DAQP_UPDATE_v | DAQP_UPDATE_d, &work_, &qp_);
  if (upd < 0) return upd;
  DAQPResult res{};
  res.x = x_sol_.data();
  res.lam = lam_.data();
  daqp_solve(&res, &work_);
  iterations = res.iter;
  active = work_.n_active;
  if (res.exitflag <= 0) {
    // A failed hot start (the working set of another linearisation): once more, cold.
    daqp_deactivate_constraints(&work_);
    reset_daqp_workspace(&work_);
    daqp_solve(&res, &work_);
    iterations += res.iter;
    active = work_.n_active;
    if (res.exitflag <= 0) return res.exitflag;
  }
  for (int i = 0; i < nU_; ++i) {
    U_[i] = scale_[i] * x_sol_[std::size_t(i)];
    if (!std::isfinite(U_[i])) return DAQP_EXIT_UNBOUNDED;
  }
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < 6; ++i) jerk[k * 6 + i] = U_[kNu * block_of_[std::size_t(k)] + i];
  return res.exitflag;
}

MpcCueing::LinearLaw MpcQp::linear_law() const {
  // U* = −H⁻¹(F x0 + G_v x_v + G_u u) with the perceived vehicle predicted from (x_v, u)
  // by the FOH recursion and the hold/decay input: ŷ_k = M_k x_v + N_k u.
  const Eigen::LDLT<Mat> Hf(H_);
  Mat Gv = Mat::Zero(nU_, kNv), Gu = Mat::Zero(nU_, 6), Gr = Mat::Zero(nU_, 6);
  Mat Ms = Mat::Identity(kNv, kNv), Ns = Mat::Zero(kNv, 6), Nr = Mat::Zero(kNv, 6);
  const double decay = p_.prediction == MpcPrediction::Decay ? std::exp(-Ts_ / p_.decay_time) : 1.0;
  // The trend's input at step k per unit rate: w_k·T·(1 − e^(−k·Ts/T)) on each axis with one.
  const auto trend = [&](int k, double w) {
    Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
    for (int i = 0; i < 6; ++i) c(i, i) = w * p_.trend_gain(i, k);
    return c;
  };
  const bool has_trend = p_.has_trend();
  double w_k = 1.0;
  for (int k = 0; k < N_; ++k) {
    const double w_next = w_k * decay;
    Ns = Phiv_ * Ns + (Gav_ - Gbv_) * w_k + Gbv_ * w_next;
    if (has_trend) Nr = Phiv_ * Nr + (Gav_ - Gbv_) * trend(k, w_k) + Gbv_ * trend(k + 1, w_next);
    Ms = Phiv_ * Ms;
    w_k = w_next;
    Gv += L_[std::size_t(k + 1)] * Cv_ * Ms;
    Gu += L_[std::size_t(k + 1)] * Cv_ * Ns;
    if (has_trend) Gr += L_[std::size_t(k + 1)] * Cv_ * Nr;
  }
  MpcCueing::LinearLaw law;
  law.A = Ac_;
  law.B = Bc_;
  law.Av = Avc_;
  law.Bv = Bvc_;
  law.C_in = Cin_;
  law.Kx = -Hf.solve(F_).topRows(kNu);
  law.Kv = -Hf.solve(Gv).topRows(kNu);
  law.Ku = -Hf.solve(Gu).topRows(kNu);
  law.Kr = -Hf.solve(Gr).topRows(kNu);
  law.trend_a = has_trend ? p_.trend_filter_gain() : 0.0;
  law.step = Ts_;
  law.dt = Ts_ / m_step_;
  law.step_ticks = m_step_;
  law.delay_ticks = D_;
  return law;
}

}  // namespace motioncue
