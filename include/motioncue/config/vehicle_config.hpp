#pragma once
/// \file
/// Loading a vehicle description (config/vehicles/*.toml): the driver's head position in
/// the vehicle and the half-car parameters. Configuration time only (throws ConfigError).

#include <filesystem>
#include "motioncue/param_error.hpp"
#include "motioncue/vehicle/vehicle_params.hpp"

namespace motioncue {

VehicleParams load_vehicle_params(const std::filesystem::path& file);

}  // namespace motioncue
