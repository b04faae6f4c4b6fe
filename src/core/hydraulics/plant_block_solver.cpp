// The block-structured linear solver for CVODE's Newton matrix I − γJ: a custom
// SUNMatrix and SUNLinearSolver that factor the per-leg 3×3 structure (and the coupled
// 6×6 mass matrix) directly.
#include "plant_impl.hpp"

namespace motioncue {

bool HydraulicPlant::Impl::block_factor(const std::array<ActuatorPartials, kLegs>& J, double gamma) noexcept {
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

bool HydraulicPlant::Impl::block_solve(const double* yv, double gamma, const double* r, double* z) noexcept {
  ++block_solves;
  evaluate_partials(yv, partials_scratch);
  return block_factor(partials_scratch, gamma) && block_apply(r, z);
}

HydraulicPlant::Impl::BlockMatrix& HydraulicPlant::Impl::content(SUNMatrix M) { return *static_cast<BlockMatrix*>(M->content); }

SUNMatrix HydraulicPlant::Impl::new_block_matrix(SUNContext sunctx) {
  SUNMatrix M = SUNMatNewEmpty(sunctx);
  if (!M) return nullptr;
  M->content = new BlockMatrix;  // configuration time: CVodeInit and the constructor's warm-up
  M->ops->getid = [](SUNMatrix) { return SUNMATRIX_CUSTOM; };
  M->ops->clone = [](SUNMatrix a) { return new_block_matrix(a->sunctx); };
  M->ops->destroy = [](SUNMatrix a) {
    delete static_cast<BlockMatrix*>(a->content);
    a->content = nullptr;
    SUNMatFreeEmpty(a);
  };
  M->ops->zero = [](SUNMatrix a) {
    content(a) = BlockMatrix{};
    return 0;
  };
  M->ops->copy = [](SUNMatrix from, SUNMatrix to) {
    content(to) = content(from);
    return 0;
  };
  // A ← c·A + I (SUNMatScaleAddI; A is `a` here): the matrix held J, so it now is I − γJ with γ = −c.
  M->ops->scaleaddi = [](realtype c, SUNMatrix a) {
    content(a).gamma = -c;
    return 0;
  };
  return M;
}

int HydraulicPlant::Impl::block_jac(realtype, N_Vector yv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
  auto* self = static_cast<Impl*>(user);
  self->evaluate_partials(N_VGetArrayPointer(yv), content(J).partials);
  return 0;
}

SUNLinearSolver_Type HydraulicPlant::Impl::ls_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }

SUNLinearSolver_ID HydraulicPlant::Impl::ls_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int HydraulicPlant::Impl::ls_init(SUNLinearSolver) { return SUNLS_SUCCESS; }

int HydraulicPlant::Impl::ls_setup(SUNLinearSolver S, SUNMatrix A) {
  auto* self = static_cast<Impl*>(S->content);
  ++self->block_solves;
  return self->block_factor(content(A).partials, content(A).gamma) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

int HydraulicPlant::Impl::ls_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  auto* self = static_cast<Impl*>(S->content);
  return self->block_apply(N_VGetArrayPointer(b), N_VGetArrayPointer(x)) ? SUNLS_SUCCESS
                                                                          : SUNLS_PACKAGE_FAIL_REC;
}

int HydraulicPlant::Impl::ls_free(SUNLinearSolver S) {
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace motioncue
