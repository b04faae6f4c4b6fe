// The six-actuator hydraulic plant: CVODE (BDF + Newton, analytic Jacobian, three
// linear solvers) and two fixed-step integrators over one model (actuator_model.hpp).
//
// State vector, interleaved per leg (18 entries): y[3i] = x_i (leg length, m),
// y[3i+1] = v_i (m/s), y[3i+2] = P_L,i (Pa). Interleaving makes the Jacobian banded
// (upper bandwidth 1, lower 2) in the reference load model; the coupled model fills the
// velocity rows.
#pragma once
// Private: the plant's state and model, shared by its integrators (one .cpp each:
// plant_cvode.cpp with plant_block_solver.cpp, plant_rk4.cpp, plant_trapezoidal.cpp) and
// hydraulic_plant.cpp (one period, the API).

#include "motioncue/hydraulics/hydraulic_plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "fixed_nvector.hpp"

namespace motioncue {

namespace plant_detail {
constexpr int kN = 3 * int(kLegs);
using StateArray = std::array<double, kN>;

inline void silent_error_handler(int, const char*, const char*, char*, void*) {}
}  // namespace plant_detail

using namespace plant_detail;

struct HydraulicPlant::Impl {
  HydraulicParams params;
  PlantSettings settings;
  HydraulicActuatorModel model;

  // Held inputs of the current period.
  LegVector current = LegVector::Zero();
  LegVector load = LegVector::Zero();
  double Ps = 0.0;
  bool coupled = false;
  Matrix6 mass = Matrix6::Zero();      // M·I + M_e (coupled)
  Matrix6 mass_inv = Matrix6::Zero();  // its inverse
  LegVector bias = LegVector::Zero();
  Eigen::LLT<Matrix6> llt{Matrix6::Identity()};
  Eigen::LLT<Matrix6> schur_llt{Matrix6::Identity()};

  PlantState state;
  LegVector mean_flow = LegVector::Zero();
  PlantStats stats;
  PlantConditions conditions;
  double t = 0.0;
  bool need_reinit = true;
  double next_initial_step = 0.0;
  long block_solves = 0;

  // Fixed-step work space.
  StateArray y0{}, k1{}, k2{}, k3{}, k4{}, tmp{};

  // CVODE objects, created once.
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* cvode = nullptr;
  double cv_t = 0.0;
  long prev_steps = 0, prev_rhs = 0, prev_jac = 0, prev_lsolves = 0, prev_nli = 0, prev_etf = 0;

  Impl(const HydraulicParams& p, const PlantSettings& s)
      : params(p), settings(s), model(p, s.orifice_transition_pressure, s.sign_transition_current) {
    coupled = s.load_model == LoadModel::Coupled;
    Ps = p.supply_pressure;
    next_initial_step = s.initial_step;
    const double mid = 0.5 * (p.stroke_min + p.stroke_max);
    state.length.setConstant(mid);
    mass = p.moving_mass * Matrix6::Identity();
    mass_inv = mass.inverse();
    if (s.integrator == PlantIntegrator::Cvode) {
      try {
        create_cvode();
      } catch (...) {
        release();
        throw;
      }
    }
  }

  ~Impl() { release(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void release() noexcept {
    if (cvode) CVodeFree(&cvode);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
    cvode = nullptr, LS = nullptr, A = nullptr, y = nullptr, ctx = nullptr;
  }

  // ---- model -----------------------------------------------------------------------

  /// ẏ = f(y) for the held inputs.
  void rhs(const double* yv, double* yd) const noexcept {
    LegVector f;
    for (std::size_t i = 0; i < kLegs; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      const double x = yv[3 * i], v = yv[3 * i + 1], p = yv[3 * i + 2];
      yd[3 * i] = v;
      f[k] = model.actuator_force(x, v, p);
      yd[3 * i + 2] = model.pressure_rate(x, v, p, current[k], Ps);
    }
    if (!coupled) {
      const double inv_m = 1.0 / params.moving_mass;
      for (std::size_t i = 0; i < kLegs; ++i)
        yd[3 * i + 1] = (f[static_cast<Eigen::Index>(i)] - load[static_cast<Eigen::Index>(i)]) * inv_m;
    } else {
      const LegVector a = mass_inv * (f - bias);
      for (std::size_t i = 0; i < kLegs; ++i) yd[3 * i + 1] = a[static_cast<Eigen::Index>(i)];
    }
  }

  // ---- the structured Newton matrix I − γ·J -----------------------------------------
  //
  // Per leg, with k = −∂f/∂x, b = −∂f/∂v, a = ∂f/∂P (= A), e = ∂Ṗ/∂v, d = ∂Ṗ/∂P, g = ∂Ṗ/∂x
  // (f the force on the moving mass, M the 6×6 mass matrix, diagonal in the reference model):
  //   z_x = r_x + γ·z_v
  //   z_P = (r_P + γg·r_x + (γe + γ²g)·z_v)/(1 − γd)
  //   [M + diag(γ²k + γb − γ²a(e + γg)/(1 − γd))]·z_v = M·r_v − γk∘r_x + γa∘(r_P + γg·r_x)/(1 − γd)
  // so a solve is six divisions (reference model) or one 6×6 Cholesky solve (coupled).

  struct BlockFactor {
    std::array<double, kLegs> den{}, k{}, a{}, e{}, g{};
    LegVector diag = LegVector::Zero();
    double gamma = 0.0;
  };
  BlockFactor factor;
  std::array<ActuatorPartials, kLegs> partials_scratch{};

  void evaluate_partials(const double* yv, std::array<ActuatorPartials, kLegs>& out) const noexcept {
    for (std::size_t i = 0; i < kLegs; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      out[i] = model.partials(yv[3 * i], yv[3 * i + 1], yv[3 * i + 2], current[k], Ps);
    }
  }

  /// Factors I − γ·J for the given partials. Returns false if not finite.
  bool block_factor(const std::array<ActuatorPartials, kLegs>& J, double gamma) noexcept;

  /// z = (I − γ·J)⁻¹·r with the last factorisation. `z` may alias `r`.
  bool block_apply(const double* r, double* z) const noexcept {
    const BlockFactor& f = factor;
    const double gm = f.gamma;
    LegVector rhs, rv;
    for (std::size_t i = 0; i < kLegs; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      rv[k] = r[3 * i + 1];
      rhs[k] = -gm * f.k[i] * r[3 * i] + gm * f.a[i] * (r[3 * i + 2] + gm * f.g[i] * r[3 * i]) / f.den[i];
    }
    LegVector zv;
    if (coupled) {
      zv = schur_llt.solve(mass * rv + rhs);
    } else {
      zv = (params.moving_mass * rv + rhs).cwiseQuotient(f.diag);
    }
    for (std::size_t i = 0; i < kLegs; ++i) {
      const double zvi = zv[static_cast<Eigen::Index>(i)];
      const double rx = r[3 * i];
      z[3 * i + 2] = (r[3 * i + 2] + gm * f.g[i] * rx + (gm * f.e[i] + gm * gm * f.g[i]) * zvi) / f.den[i];
      z[3 * i] = rx + gm * zvi;
      z[3 * i + 1] = zvi;
    }
    return zv.allFinite();
  }

  /// Factor and apply at the state `yv` (the fixed-step trapezoidal rule).
  bool block_solve(const double* yv, double gamma, const double* r, double* z) noexcept;

  /// The analytic Jacobian into a dense or band SUNMatrix.
  template <class Set>
  void jacobian(const double* yv, Set&& set) const noexcept {
    for (std::size_t i = 0; i < kLegs; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      const ActuatorPartials d = model.partials(yv[3 * i], yv[3 * i + 1], yv[3 * i + 2], current[k], Ps);
      const long r = long(3 * i);
      set(r, r + 1, 1.0);
      set(r + 2, r, d.pdot_x);
      set(r + 2, r + 1, d.pdot_v);
      set(r + 2, r + 2, d.pdot_p);
      if (!coupled) {
        const double inv_m = 1.0 / params.moving_mass;
        set(r + 1, r, d.force_x * inv_m);
        set(r + 1, r + 1, d.force_v * inv_m);
        set(r + 1, r + 2, d.force_p * inv_m);
      } else {
        for (std::size_t j = 0; j < kLegs; ++j) {
          const double mij = mass_inv(static_cast<Eigen::Index>(j), k);
          const long rj = long(3 * j) + 1;
          set(rj, r, mij * d.force_x);
          set(rj, r + 1, mij * d.force_v);
          set(rj, r + 2, mij * d.force_p);
        }
      }
    }
  }

  // ---- CVODE -----------------------------------------------------------------------

  static int cv_rhs(realtype, N_Vector yv, N_Vector yd, void* user);

  // Error weights: the leg length is controlled absolutely (its accuracy does not scale
  // with the length itself); velocity and pressure relatively plus absolutely.
  static int cv_ewt(N_Vector yv, N_Vector w, void* user);

  static int cv_jac(realtype, N_Vector yv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector);

  // The block linear solver as a CVODE direct solver: CVODE's "matrix" is the per-leg
  // partials plus γ (BlockMatrix below), so CVODE keeps its own Jacobian reuse and γ-change
  // heuristics (as with the dense and band solvers) while a setup is 6 small factorisations
  // and a solve 18 multiply-adds.
  struct BlockMatrix {
    std::array<ActuatorPartials, kLegs> partials{};
    double gamma = 0.0;
  };
  static BlockMatrix& content(SUNMatrix M);
  static SUNMatrix new_block_matrix(SUNContext sunctx);
  static int block_jac(realtype, N_Vector yv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector);
  static SUNLinearSolver_Type ls_type(SUNLinearSolver);
  static SUNLinearSolver_ID ls_id(SUNLinearSolver);
  static int ls_init(SUNLinearSolver);
  static int ls_setup(SUNLinearSolver S, SUNMatrix A);
  static int ls_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype);
  static int ls_free(SUNLinearSolver S);

  void check(int flag, const char* what);

  void create_cvode();

  void write_state(double* a) const noexcept {
    for (std::size_t i = 0; i < kLegs; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      a[3 * i] = state.length[k];
      a[3 * i + 1] = state.velocity[k];
      a[3 * i + 2] = state.pressure[k];
    }
  }
  void read_state(const double* a) noexcept;

  PlantStatus integrate_cvode(double dt, bool inputs_changed) noexcept;

  // ---- fixed step ------------------------------------------------------------------

  static bool finite(const StateArray& s) noexcept {
    for (double v : s)
      if (!std::isfinite(v)) return false;
    return true;
  }

  PlantStatus integrate_rk4(double dt) noexcept;

  // Linearly implicit trapezoidal rule: y ← y + h·(I − h/2·J(y))⁻¹·f(y). One RHS, one
  // Jacobian and one structured solve per sub-step; A-stable and second order.
  PlantStatus integrate_trapezoidal(double dt) noexcept;

  // ---- one period --------------------------------------------------------------------

  PlantStatus period(const LegVector& i_cmd, double supply, double dt, bool inputs_changed_by_load) noexcept;
};

}  // namespace motioncue
