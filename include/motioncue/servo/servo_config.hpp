#pragma once
/// \file
/// The leg servo's setup: its PID gains and feedforward switches, and the numerical settings
/// of the hydraulic plant the servo loop runs against (a servo file, config/servo/*.toml,
/// loaded by motioncue/config/servo_config.hpp).

#include "motioncue/hydraulics/plant_settings.hpp"
#include "motioncue/servo/servo_params.hpp"

namespace motioncue {

struct ServoConfig {
  ServoParams servo;    ///< PID and feedforward
  PlantSettings plant;  ///< the plant's integrator and its settings
};

}  // namespace motioncue
