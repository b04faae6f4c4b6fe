#pragma once
/// \file
/// A vehicle: the driver's head position and the built-in half-car's parameters (a vehicle
/// file, config/vehicles/*.toml, loaded by motioncue/config/vehicle_config.hpp).

#include <string>

#include "motioncue/types.hpp"
#include "motioncue/vehicle/half_car_params.hpp"

namespace motioncue {

struct VehicleParams {
  std::string name;
  /// The driver's head relative to the vehicle's CG, vehicle axes (m).
  Vector3 p_VoH_V = Vector3(-0.25, 0.37, 0.60);
  HalfCarParams half_car;
};

}  // namespace motioncue
