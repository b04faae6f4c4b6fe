#pragma once
/// \file
/// The hydraulic plant's state and its solver work per period (hydraulic_plant.hpp runs it).

#include "motioncue/types.hpp"

namespace motioncue {

/// The plant's state. The piston position is measured as the leg length (joint centre
/// to joint centre), so x is the leg length.
struct PlantState {
  LegVector length = LegVector::Zero();    ///< m, x
  LegVector velocity = LegVector::Zero();  ///< m/s, ẋ
  LegVector pressure = LegVector::Zero();  ///< Pa, load pressure P_L (positive extends)
};

/// Solver work of the last period (all six actuators together).
struct PlantStats {
  long steps = 0;                 ///< internal integration steps
  long rhs_evaluations = 0;       ///< right-hand-side evaluations (18 states each)
  long jacobian_evaluations = 0;  ///< analytic Jacobian evaluations
  long linear_solves = 0;         ///< Newton linear solves (CVODE) or implicit solves (trapezoidal)
  long nonlinear_iterations = 0;  ///< Newton iterations (CVODE)
  long error_test_failures = 0;   ///< rejected steps (CVODE)
  bool reinitialised = false;     ///< CVodeReInit was called at the start of the period
  double first_step = 0.0;        ///< s, first internal step of the period
  double last_step = 0.0;         ///< s, last internal step of the period
};

}  // namespace motioncue
