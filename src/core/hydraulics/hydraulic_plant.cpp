// The six-actuator hydraulic plant: CVODE (BDF + Newton, analytic Jacobian, three
// linear solvers) and two fixed-step integrators over one model (actuator_model.hpp).
//
// State vector, interleaved per leg (18 entries): y[3i] = x_i (leg length, m),
// y[3i+1] = v_i (m/s), y[3i+2] = P_L,i (Pa). Interleaving makes the Jacobian banded
// (upper bandwidth 1, lower 2) in the reference load model; the coupled model fills the
// velocity rows.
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

PlantStatus plant_status_from_cvode_flag(int flag) noexcept {
  switch (flag) {
    case CV_SUCCESS:
    case CV_TSTOP_RETURN:
    case CV_ROOT_RETURN:
    case CV_WARNING: return PlantStatus::Ok;
    case CV_TOO_MUCH_WORK: return PlantStatus::WorkLimit;
    case CV_TOO_MUCH_ACC: return PlantStatus::AccuracyNotReached;
    case CV_ERR_FAILURE:
    case CV_TOO_CLOSE: return PlantStatus::ErrorTestFailure;
    case CV_CONV_FAILURE:
    case CV_NLS_INIT_FAIL:
    case CV_NLS_SETUP_FAIL:
    case CV_NLS_FAIL:
    case CV_CONSTR_FAIL: return PlantStatus::ConvergenceFailure;
    case CV_LINIT_FAIL:
    case CV_LSETUP_FAIL:
    case CV_LSOLVE_FAIL: return PlantStatus::LinearSolverFailure;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR: return PlantStatus::RhsFailure;
    default: return flag > 0 ? PlantStatus::Ok : PlantStatus::SolverFailure;
  }
}

namespace {
constexpr int kN = 3 * int(kLegs);
using StateArray = std::array<double, kN>;

void silent_error_handler(int, const char*, const char*, char*, void*) {}
}  // namespace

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
  bool block_factor(const std::array<ActuatorPartials, kLegs>& J, double gamma) noexcept {
    BlockFactor& f = factor;
    f.gamma = gamma;
    for (std::size_t i = 0; i < kLegs; ++i) {
      const ActuatorPartials& d = J[i];
      f.k[i] = -d.force_x;
      f.a[i] = d.force_p;
      f.e[i] = d.pdot_v;
      f.g[i] = d.pdot_x;
      f.den[i] = 1.0 - gamma * d.pdot_p;  // ≥ 1: ∂Ṗ/∂P ≤ 0
      f.diag[static_cast<Eigen::Index>(i)] = gamma * gamma * f.k[i] - gamma * d.force_v -
                                             gamma * gamma * f.a[i] * (f.e[i] + gamma * f.g[i]) / f.den[i];
    }
    if (coupled) {
      Matrix6 S = mass;
      S.diagonal() += f.diag;
      schur_llt.compute(S);
      return schur_llt.info() == Eigen::Success;
    }
    f.diag.array() += params.moving_mass;
    return f.diag.allFinite() && (f.diag.array() > 0.0).all();
  }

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
  bool block_solve(const double* yv, double gamma, const double* r, double* z) noexcept {
    ++block_solves;
    evaluate_partials(yv, partials_scratch);
    return block_factor(partials_scratch, gamma) && block_apply(r, z);
  }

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

  static int cv_rhs(realtype, N_Vector yv, N_Vector yd, void* user) {
    auto* self = static_cast<Impl*>(user);
    const double* a = N_VGetArrayPointer(yv);
    for (int i = 0; i < kN; ++i)
      if (!std::isfinite(a[i])) return 1;  // recoverable: CVODE retries with a smaller step
    self->rhs(a, N_VGetArrayPointer(yd));
    return 0;
  }

  // Error weights: the leg length is controlled absolutely (its accuracy does not scale
  // with the length itself); velocity and pressure relatively plus absolutely.
  static int cv_ewt(N_Vector yv, N_Vector w, void* user) {
    auto* self = static_cast<Impl*>(user);
    const PlantSettings& s = self->settings;
    const double* a = N_VGetArrayPointer(yv);
    double* e = N_VGetArrayPointer(w);
    for (std::size_t i = 0; i < kLegs; ++i) {
      e[3 * i] = 1.0 / s.position_tolerance;
      e[3 * i + 1] = 1.0 / (s.relative_tolerance * std::abs(a[3 * i + 1]) + s.velocity_tolerance);
      e[3 * i + 2] = 1.0 / (s.relative_tolerance * std::abs(a[3 * i + 2]) + s.pressure_tolerance);
    }
    return 0;
  }

  static int cv_jac(realtype, N_Vector yv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    const double* a = N_VGetArrayPointer(yv);
    if (self->settings.linear_solver == PlantLinearSolver::Dense) {
      self->jacobian(a, [&](long r, long c, double v) { SM_ELEMENT_D(J, r, c) = v; });
    } else {
      self->jacobian(a, [&](long r, long c, double v) { SM_ELEMENT_B(J, r, c) = v; });
    }
    return 0;
  }

  // The block linear solver as a CVODE direct solver: CVODE's "matrix" is the per-leg
  // partials plus γ (BlockMatrix below), so CVODE keeps its own Jacobian reuse and γ-change
  // heuristics (as with the dense and band solvers) while a setup is 6 small factorisations
  // and a solve 18 multiply-adds.
  struct BlockMatrix {
    std::array<ActuatorPartials, kLegs> partials{};
    double gamma = 0.0;
  };
  static BlockMatrix& content(SUNMatrix M) { return *static_cast<BlockMatrix*>(M->content); }
  static SUNMatrix new_block_matrix(SUNContext sunctx) {
    SUNMatrix M = SUNMatNewEmpty(sunctx);
    if (!M) return nullptr;
    M->content = new BlockMatrix;  // configuration time: CVodeInit and the constructor's warm-up
    M->ops->getid = [](SUNMatrix) { return SUNMATRIX_CUSTOM; };
    M->ops->clone = [](SUNMatrix A) { return new_block_matrix(A->sunctx); };
    M->ops->destroy = [](SUNMatrix A) {
      delete static_cast<BlockMatrix*>(A->content);
      A->content = nullptr;
      SUNMatFreeEmpty(A);
    };
    M->ops->zero = [](SUNMatrix A) {
      content(A) = BlockMatrix{};
      return 0;
    };
    M->ops->copy = [](SUNMatrix from, SUNMatrix to) {
      content(to) = content(from);
      return 0;
    };
    // A ← c·A + I: the matrix held J, so it now is I − γJ with γ = −c.
    M->ops->scaleaddi = [](realtype c, SUNMatrix A) {
      content(A).gamma = -c;
      return 0;
    };
    return M;
  }
  static int block_jac(realtype, N_Vector yv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    self->evaluate_partials(N_VGetArrayPointer(yv), content(J).partials);
    return 0;
  }
  static SUNLinearSolver_Type ls_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID ls_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int ls_init(SUNLinearSolver) { return SUNLS_SUCCESS; }
  static int ls_setup(SUNLinearSolver S, SUNMatrix A) {
    auto* self = static_cast<Impl*>(S->content);
    ++self->block_solves;
    return self->block_factor(content(A).partials, content(A).gamma) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  }
  static int ls_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto* self = static_cast<Impl*>(S->content);
    return self->block_apply(N_VGetArrayPointer(b), N_VGetArrayPointer(x)) ? SUNLS_SUCCESS
                                                                            : SUNLS_PACKAGE_FAIL_REC;
  }
  static int ls_free(SUNLinearSolver S) {
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
  }

  void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string("HydraulicPlant: CVODE setup failed in ") + what +
                                           " (flag " + std::to_string(flag) + ")");
  }

  void create_cvode() {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("HydraulicPlant: SUNContext_Create failed");
    y = N_VNew_Serial(kN, ctx);
    if (!y) throw std::runtime_error("HydraulicPlant: N_VNew_Serial failed");
    detail::FixedNVector<kN>::install(y);  // halves the cost of a period (docs/hydraulics.md)
    write_state(N_VGetArrayPointer(y));
    cvode = CVodeCreate(CV_BDF, ctx);
    if (!cvode) throw std::runtime_error("HydraulicPlant: CVodeCreate failed");
    check(CVodeInit(cvode, cv_rhs, 0.0, y), "CVodeInit");
    check(CVodeSetUserData(cvode, this), "CVodeSetUserData");
    check(CVodeSetErrHandlerFn(cvode, silent_error_handler, nullptr), "CVodeSetErrHandlerFn");
    check(CVodeWFtolerances(cvode, cv_ewt), "CVodeWFtolerances");
    check(CVodeSetMaxNumSteps(cvode, settings.max_steps_per_period), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxHnilWarns(cvode, -1), "CVodeSetMaxHnilWarns");
    switch (settings.linear_solver) {
      case PlantLinearSolver::Block: {
        A = new_block_matrix(ctx);
        LS = SUNLinSolNewEmpty(ctx);
        if (!A || !LS) throw std::runtime_error("HydraulicPlant: block solver creation failed");
        LS->content = this;
        LS->ops->gettype = ls_type;
        LS->ops->getid = ls_id;
        LS->ops->initialize = ls_init;
        LS->ops->setup = ls_setup;
        LS->ops->solve = ls_solve;
        LS->ops->free = ls_free;
        check(CVodeSetLinearSolver(cvode, LS, A), "CVodeSetLinearSolver");
        check(CVodeSetJacFn(cvode, block_jac), "CVodeSetJacFn");
        break;
      }
      case PlantLinearSolver::Dense:
        A = SUNDenseMatrix(kN, kN, ctx);
        LS = SUNLinSol_Dense(y, A, ctx);
        if (!A || !LS) throw std::runtime_error("HydraulicPlant: dense solver creation failed");
        check(CVodeSetLinearSolver(cvode, LS, A), "CVodeSetLinearSolver");
        check(CVodeSetJacFn(cvode, cv_jac), "CVodeSetJacFn");
        break;
      case PlantLinearSolver::Band:
        A = SUNBandMatrix(kN, /*mu=*/1, /*ml=*/2, ctx);
        LS = SUNLinSol_Band(y, A, ctx);
        if (!A || !LS) throw std::runtime_error("HydraulicPlant: band solver creation failed");
        check(CVodeSetLinearSolver(cvode, LS, A), "CVodeSetLinearSolver");
        check(CVodeSetJacFn(cvode, cv_jac), "CVodeSetJacFn");
        break;
    }
    // The first CVode call after CVodeInit allocates the rest of CVODE's work space (the
    // saved Jacobian among it): make that call here, over a nanosecond, not in step().
    // Its result does not matter (every period re-initialises), unless the setup itself is bad.
    check(CVodeSetInitStep(cvode, 1e-9), "CVodeSetInitStep");
    check(CVodeSetStopTime(cvode, 1e-9), "CVodeSetStopTime");
    realtype tret = 0.0;
    const int warm = CVode(cvode, 1e-9, y, &tret, CV_NORMAL);
    if (warm == CV_ILL_INPUT || warm == CV_MEM_FAIL || warm == CV_LINIT_FAIL || warm == CV_NO_MALLOC)
      check(warm, "CVode (warm-up)");
    need_reinit = true;
  }

  void write_state(double* a) const noexcept {
    for (std::size_t i = 0; i < kLegs; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      a[3 * i] = state.length[k];
      a[3 * i + 1] = state.velocity[k];
      a[3 * i + 2] = state.pressure[k];
    }
  }
  void read_state(const double* a) noexcept {
    for (std::size_t i = 0; i < kLegs; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      state.length[k] = a[3 * i];
      state.velocity[k] = a[3 * i + 1];
      state.pressure[k] = a[3 * i + 2];
    }
  }

  PlantStatus integrate_cvode(double dt, bool inputs_changed) noexcept {
    double* a = N_VGetArrayPointer(y);
    const bool reinit = need_reinit || (inputs_changed && settings.reinit == ReinitPolicy::OnInputChange);
    if (reinit) {
      write_state(a);
      cv_t = 0.0;
      if (CVodeReInit(cvode, cv_t, y) != CV_SUCCESS) return PlantStatus::SolverFailure;
      CVodeSetInitStep(cvode, std::min(next_initial_step, dt));
      prev_steps = prev_rhs = prev_jac = prev_lsolves = prev_nli = prev_etf = 0;
      block_solves = 0;
      need_reinit = false;
    }
    stats.reinitialised = reinit;
    const double tout = cv_t + dt;
    CVodeSetStopTime(cvode, tout);
    realtype tret = cv_t;
    const int flag = CVode(cvode, tout, y, &tret, CV_NORMAL);
    long nst = 0, nfe = 0, nje = 0, nls = 0, nni = 0, netf = 0;
    CVodeGetNumSteps(cvode, &nst);
    CVodeGetNumRhsEvals(cvode, &nfe);
    CVodeGetNumNonlinSolvIters(cvode, &nni);
    CVodeGetNumErrTestFails(cvode, &netf);
    CVodeGetNumJacEvals(cvode, &nje);
    nls = nni;  // a direct solver solves once per Newton iteration
    stats.steps = nst - prev_steps;
    stats.rhs_evaluations = nfe - prev_rhs;
    stats.jacobian_evaluations = nje - prev_jac;
    stats.linear_solves = nls - prev_lsolves;
    stats.nonlinear_iterations = nni - prev_nli;
    stats.error_test_failures = netf - prev_etf;
    prev_steps = nst, prev_rhs = nfe, prev_jac = nje, prev_lsolves = nls, prev_nli = nni, prev_etf = netf;
    realtype h = 0.0;
    if (reinit && CVodeGetActualInitStep(cvode, &h) == CV_SUCCESS && h > 0.0) {
      stats.first_step = h;
      // The next period starts from this one's first step: a little larger when the
      // period passed every error test, half as large when one failed.
      next_initial_step = std::clamp((stats.error_test_failures == 0 ? 1.2 : 0.5) * h, 1e-9, dt);
    }
    if (CVodeGetLastStep(cvode, &h) == CV_SUCCESS) stats.last_step = h;
    const PlantStatus st = plant_status_from_cvode_flag(flag);
    if (is_error(st)) {
      need_reinit = true;
      return st;
    }
    for (int i = 0; i < kN; ++i)
      if (!std::isfinite(a[i])) {
        need_reinit = true;
        return PlantStatus::NonFinite;
      }
    cv_t = tret;
    read_state(a);
    return PlantStatus::Ok;
  }

  // ---- fixed step ------------------------------------------------------------------

  static bool finite(const StateArray& s) noexcept {
    for (double v : s)
      if (!std::isfinite(v)) return false;
    return true;
  }

  PlantStatus integrate_rk4(double dt) noexcept {
    const int n = std::max(1, int(std::ceil(dt / settings.rk4_step - 1e-9)));
    const double h = dt / n;
    write_state(y0.data());
    for (int s = 0; s < n; ++s) {
      rhs(y0.data(), k1.data());
      for (int i = 0; i < kN; ++i) tmp[i] = y0[i] + 0.5 * h * k1[i];
      rhs(tmp.data(), k2.data());
      for (int i = 0; i < kN; ++i) tmp[i] = y0[i] + 0.5 * h * k2[i];
      rhs(tmp.data(), k3.data());
      for (int i = 0; i < kN; ++i) tmp[i] = y0[i] + h * k3[i];
      rhs(tmp.data(), k4.data());
      for (int i = 0; i < kN; ++i) y0[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    stats = PlantStats{};
    stats.steps = n;
    stats.rhs_evaluations = 4L * n;
    stats.first_step = stats.last_step = h;
    if (!finite(y0)) return PlantStatus::NonFinite;
    read_state(y0.data());
    return PlantStatus::Ok;
  }

  // Linearly implicit trapezoidal rule: y ← y + h·(I − h/2·J(y))⁻¹·f(y). One RHS, one
  // Jacobian and one structured solve per sub-step; A-stable and second order.
  PlantStatus integrate_trapezoidal(double dt) noexcept {
    const int n = std::max(1, int(std::ceil(dt / settings.trapezoidal_step - 1e-9)));
    const double h = dt / n;
    write_state(y0.data());
    const long solves0 = block_solves;
    for (int s = 0; s < n; ++s) {
      rhs(y0.data(), k1.data());
      if (!block_solve(y0.data(), 0.5 * h, k1.data(), k2.data())) return PlantStatus::NonFinite;
      for (int i = 0; i < kN; ++i) y0[i] += h * k2[i];
    }
    stats = PlantStats{};
    stats.steps = n;
    stats.rhs_evaluations = n;
    stats.jacobian_evaluations = stats.linear_solves = block_solves - solves0;
    stats.first_step = stats.last_step = h;
    if (!finite(y0)) return PlantStatus::NonFinite;
    read_state(y0.data());
    return PlantStatus::Ok;
  }

  // ---- one period --------------------------------------------------------------------

  PlantStatus period(const LegVector& i_cmd, double supply, double dt, bool inputs_changed_by_load) noexcept {
    const double imax = params.valve_rated_current;
    conditions = PlantConditions{};
    LegVector i_held;
    for (Eigen::Index k = 0; k < 6; ++k) {
      const double c = i_cmd[k];
      if (std::abs(c) >= imax * (1.0 - 1e-12)) conditions.current_saturated |= std::uint8_t(1u << k);
      i_held[k] = std::clamp(c, -imax, imax);
    }
    const double ps = std::max(supply, 0.0);
    const bool changed = inputs_changed_by_load || (i_held.array() != current.array()).any() || ps != Ps;
    current = i_held;
    Ps = ps;
    const PlantState start = state;
    PlantStatus st = PlantStatus::Ok;
    switch (settings.integrator) {
      case PlantIntegrator::Cvode: st = integrate_cvode(dt, changed); break;
      case PlantIntegrator::Rk4: st = integrate_rk4(dt); break;
      case PlantIntegrator::Trapezoidal: st = integrate_trapezoidal(dt); break;
    }
    t += dt;
    if (is_error(st)) {
      state = start;  // park at the last good state
      mean_flow.setZero();
      return st;
    }
    // Mean load flow over the period from continuity (eq. 4.3).
    const double area = params.piston_area, Vc = params.total_volume / (4.0 * params.bulk_modulus);
    mean_flow = (area * (state.length - start.length) + Vc * (state.pressure - start.pressure)) / dt +
                params.leakage * 0.5 * (state.pressure + start.pressure);
    for (Eigen::Index k = 0; k < 6; ++k) {
      const double x = state.length[k];
      if (x > params.stroke_max || x < params.stroke_min) conditions.end_stop |= std::uint8_t(1u << k);
      if (std::abs(state.pressure[k]) >= settings.pressure_saturation_ratio * Ps)
        conditions.pressure_saturated |= std::uint8_t(1u << k);
    }
    conditions.supply_pressure_low = Ps < settings.supply_pressure_low_ratio * params.supply_pressure;
    if (conditions.supply_pressure_low) return PlantStatus::SupplyPressureLow;
    if (conditions.pressure_saturated) return PlantStatus::PressureSaturated;
    if (conditions.end_stop) return PlantStatus::EndStop;
    if (conditions.current_saturated) return PlantStatus::CurrentSaturated;
    return PlantStatus::Ok;
  }
};

HydraulicPlant::HydraulicPlant(const HydraulicParams& params, const PlantSettings& settings) {
  if (auto e = HydraulicParams::validate(params)) throw ConfigError(*e);
  if (auto e = PlantSettings::validate(settings)) throw ConfigError(*e);
  impl_ = std::make_unique<Impl>(params, settings);
}

HydraulicPlant::~HydraulicPlant() = default;

PlantStatus HydraulicPlant::reset(const LegVector& leg_length, const LegVector& load) noexcept {
  if (!leg_length.allFinite() || !load.allFinite()) return PlantStatus::InvalidInput;
  PlantState s;
  s.length = leg_length;
  s.velocity.setZero();
  s.pressure = load / impl_->params.piston_area;
  return reset(s);
}

PlantStatus HydraulicPlant::reset(const PlantState& s) noexcept {
  if (!s.length.allFinite() || !s.velocity.allFinite() || !s.pressure.allFinite()) return PlantStatus::InvalidInput;
  Impl& m = *impl_;
  m.state = s;
  m.need_reinit = true;
  m.next_initial_step = m.settings.initial_step;
  m.stats = PlantStats{};
  m.conditions = PlantConditions{};
  m.mean_flow.setZero();
  m.t = 0.0;
  return PlantStatus::Ok;
}

PlantStatus HydraulicPlant::step(const LegVector& valve_current, const LegVector& external_load,
                                 double supply_pressure, double dt) noexcept {
  Impl& m = *impl_;
  if (m.coupled || !valve_current.allFinite() || !external_load.allFinite() || !std::isfinite(supply_pressure) ||
      !(dt > 0.0 && std::isfinite(dt)))
    return PlantStatus::InvalidInput;
  const bool changed = (external_load.array() != m.load.array()).any();
  m.load = external_load;
  return m.period(valve_current, supply_pressure, dt, changed);
}

PlantStatus HydraulicPlant::step(const LegVector& valve_current, const CoupledLoad& load, double supply_pressure,
                                 double dt) noexcept {
  Impl& m = *impl_;
  if (!m.coupled || !valve_current.allFinite() || !load.inertia.allFinite() || !load.bias.allFinite() ||
      !std::isfinite(supply_pressure) || !(dt > 0.0 && std::isfinite(dt)))
    return PlantStatus::InvalidInput;
  const Matrix6 mass = m.params.moving_mass * Matrix6::Identity() + load.inertia;
  const bool changed = (mass.array() != m.mass.array()).any() || (load.bias.array() != m.bias.array()).any();
  if (changed) {
    m.llt.compute(mass);
    if (m.llt.info() != Eigen::Success) return PlantStatus::InvalidInput;  // not positive definite
    m.mass = mass;
    m.mass_inv = m.llt.solve(Matrix6::Identity());
    m.bias = load.bias;
  }
  return m.period(valve_current, supply_pressure, dt, changed);
}

const PlantState& HydraulicPlant::state() const noexcept { return impl_->state; }
const LegVector& HydraulicPlant::valve_current() const noexcept { return impl_->current; }
double HydraulicPlant::supply_pressure() const noexcept { return impl_->Ps; }
LegVector HydraulicPlant::load_flow() const noexcept {
  LegVector q;
  for (Eigen::Index k = 0; k < 6; ++k)
    q[k] = impl_->model.load_flow(impl_->current[k], impl_->state.pressure[k], impl_->Ps);
  return q;
}
const LegVector& HydraulicPlant::mean_load_flow() const noexcept { return impl_->mean_flow; }
const PlantStats& HydraulicPlant::stats() const noexcept { return impl_->stats; }
const PlantConditions& HydraulicPlant::conditions() const noexcept { return impl_->conditions; }
double HydraulicPlant::time() const noexcept { return impl_->t; }
const HydraulicParams& HydraulicPlant::params() const noexcept { return impl_->params; }
const PlantSettings& HydraulicPlant::settings() const noexcept { return impl_->settings; }
const HydraulicActuatorModel& HydraulicPlant::model() const noexcept { return impl_->model; }

}  // namespace motioncue
