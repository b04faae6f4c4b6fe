#pragma once
// Private: the MPC's prediction model, condensed cost and constraints, and the QP solver
// (DAQP). Built once at configuration time; solve() allocates nothing.
//
// State x (33), deviations from neutral and from the at-rest perception:
//   0..17  per coordinate i of (x_H, y_H, z_H, roll, pitch, yaw): x[3i] = q_i, x[3i+1] = q̇_i,
//          x[3i+2] = q̈_i (head displacement in {B}, m; z-y-x Euler angles, rad)
//   18..23 otolith states (2 per axis x, y, z), 24..32 canal states (3 per axis): the
//          phase-variable realisations of perception/vestibular_model.hpp
// Input u (6): the jerk of each coordinate, held over one MPC step.
// The vestibular models are driven by the linearised specific force and rate
//   f = (q̈_x − g·pitch, q̈_y + g·roll, q̈_z),  ω = (roll̇, pitcḣ, yaẇ).

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/kinematics/inverse_kinematics.hpp"
#include "motioncue/platform_model.hpp"

extern "C" {
#include "api.h"
#include "auxiliary.h"
#include "daqp.h"
#include "utils.h"
}

namespace motioncue {

class MpcQp {
 public:
  static constexpr int kNx = 33, kNu = 6, kNv = 15;
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;

  MpcQp(const MpcParams& p, const WashoutParams& reference, const PlatformParams& platform, const GuardParams& guard,
        double dt, int delay_ticks);
  ~MpcQp();
  MpcQp(const MpcQp&) = delete;
  MpcQp& operator=(const MpcQp&) = delete;

  /// Solves request `r`; `prev` is the plan being played (for the linearisation; may be
  /// !ok), `u_pred` the predicted vehicle input (horizon + 1 samples of 6, deviations).
  /// Writes the new jerks (steps × 6) and returns DAQP's exit flag (> 0: a solution).
  int solve(const MpcCueing::Request& r, const MpcCueing::Plan& prev, const double* u_pred, double* jerk,
            int& iterations, int& active);

  int variables() const noexcept { return nU_; }
  int rows() const noexcept { return m_; }
  int horizon() const noexcept { return N_; }
  /// The vestibular deviation state at rest (f = (0, 0, g)): the engine's states minus this.
  const Eigen::Matrix<double, kNv, 1>& rest_state() const noexcept { return rest_; }
  MpcCueing::LinearLaw linear_law() const;
  MpcCueing::QpSnapshot snapshot() const { return {nU_, m_, Hs_, f_, A_, bl_, bu_}; }

 private:
  struct Knot {
    int step;                         // 1..N
    Mat SqX, SqdX, SqddX;             // 6 × nU: q, q̇, q̈ at the knot per unit decision
    Mat SqPhi, SqdPhi, SqddPhi;       // 6 × 33: … per unit initial state
    bool len, vel, acc, tilt;         // which rows this knot has (tilt: also the false-cue rows)
    Mat CyX, CyPhi;                   // 6 × nU, 6 × 33: the perceived deviations per unit decision / initial state
    int steps = 1;                    // length of the block this knot ends (steps)
  };
  void head_pose(const double* q, PlatformPose& pose) const noexcept;
  void legs_at(const double* q, const double* qd, const double* qdd, LegVector& L, Matrix6& J, LegVector& bias) noexcept;

  MpcParams p_;
  PlatformModel model_;
  Vector3 h_;
  double g_, Ts_;
  int m_step_, D_, N_, nb_, nU_, m_ = 0;
  std::vector<int> block_of_;         // step → block
  Mat Ad_, Bd_, AdD_, BdD_;           // model at Ts and over the delay
  Mat Phiv_, Gav_, Gbv_, Cv_, PhivD_, GavD_;  // vehicle vestibular (FOH), at Ts and over the delay
  Mat Cin_, Cy_;
  Mat Ac_, Bc_, Avc_, Bvc_;           // the continuous models (the linear law's response)
  Mat H_, F_;                         // ½UᵀHU + (F x0 + Σ L_k ŷ_k)ᵀU
  std::vector<Mat> L_;                // per step k = 1..N: nU × 6
  Vec scale_;                         // U = diag(scale) Ũ
  std::vector<Knot> knots_;
  Eigen::Matrix<double, kNv, 1> rest_;
  LegVector len_lo_, len_hi_;         // the plan's length bounds per leg
  LegVector lat_lo_, lat_hi_;         // the lateral stroke budget per leg (excursion from neutral; lat_on_)
  bool lat_on_ = false;               // MpcParams::lateral_stroke_use_max > 0
  double app_lo_, app_hi_;            // the approach line's stroke ends
  // DAQP data (row-major A: m × nU).
  std::vector<double> Hs_, f_, A_, bu_, bl_;
  Eigen::Matrix<double, 1, Eigen::Dynamic> a_row_, v_row_;  // one constraint row, unscaled (solve's workspace)
  std::vector<int> sense_;
  DAQPProblem qp_{};
  DAQPWorkspace work_{};
  DAQPSettings settings_{};
  bool setup_ = false;
  std::vector<double> x_sol_, lam_;
  // The false-cue rows (MpcParams::false_cue_weight > 0): the perception thresholds, the
  // vehicle's predicted perception at each knot (6 per knot), their soft weights (DAQP's ρ,
  // 0: settings' rho_soft).
  std::array<double, 6> threshold_{};
  std::vector<double> yv_knot_, rho_l_, rho_u_;
  // Scratch.
  Vec g_vec_, x0_, xv_, yref_, U_;
  LegGeometry geo_;
};

}  // namespace motioncue
