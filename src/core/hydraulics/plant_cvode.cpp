// CVODE (BDF + Newton with an analytic Jacobian) on the plant: setup, the callbacks and
// one period, with the dense, band or block linear solver (plant_block_solver.cpp).
#include "plant_impl.hpp"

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

int HydraulicPlant::Impl::cv_rhs(realtype, N_Vector yv, N_Vector yd, void* user) {
  auto* self = static_cast<Impl*>(user);
  const double* a = N_VGetArrayPointer(yv);
  for (int i = 0; i < kN; ++i)
    if (!std::isfinite(a[i])) return 1;  // recoverable: CVODE retries with a smaller step
  self->rhs(a, N_VGetArrayPointer(yd));
  return 0;
}

int HydraulicPlant::Impl::cv_ewt(N_Vector yv, N_Vector w, void* user) {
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

int HydraulicPlant::Impl::cv_jac(realtype, N_Vector yv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
  auto* self = static_cast<Impl*>(user);
  const double* a = N_VGetArrayPointer(yv);
  if (self->settings.linear_solver == PlantLinearSolver::Dense) {
    self->jacobian(a, [&](long r, long c, double v) { SM_ELEMENT_D(J, r, c) = v; });
  } else {
    self->jacobian(a, [&](long r, long c, double v) { SM_ELEMENT_B(J, r, c) = v; });
  }
  return 0;
}

void HydraulicPlant::Impl::check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("HydraulicPlant: CVODE setup failed in ") + what +
                                         " (flag " + std::to_string(flag) + ")");
}

void HydraulicPlant::Impl::create_cvode() {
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

void HydraulicPlant::Impl::read_state(const double* a) noexcept {
  for (std::size_t i = 0; i < kLegs; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    state.length[k] = a[3 * i];
    state.velocity[k] = a[3 * i + 1];
    state.pressure[k] = a[3 * i + 2];
  }
}

PlantStatus HydraulicPlant::Impl::integrate_cvode(double dt, bool inputs_changed) noexcept {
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

}  // namespace motioncue
