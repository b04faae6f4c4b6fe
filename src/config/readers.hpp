#pragma once
// Private: the readers of one parsed file each, shared by the public loaders and
// load_engine_config(), which parses every file once and reads it with these. Each
// validates what it read and maps a stage's field error to file:line:key (fail_field).

#include "motioncue/config/engine_config.hpp"
#include "motioncue/cueing/mpc_params.hpp"
#include "motioncue/cueing/washout_params.hpp"
#include "motioncue/hydraulics/hydraulic_params.hpp"
#include "motioncue/platform_params.hpp"
#include "motioncue/servo/servo_config.hpp"
#include "motioncue/vehicle/vehicle_params.hpp"
#include "toml_reader.hpp"

namespace motioncue::io {

/// The platform file's geometry, limits, inertia and friction (PlatformModel::validate).
PlatformParams read_platform(const TomlFile& f);
/// Its [hydraulics], the end stops from `platform`'s limits.
HydraulicParams read_hydraulics(const TomlFile& f, const PlatformParams& platform);
bool has_hydraulics(const TomlFile& f);
/// A cueing file; `gravity_given` tells whether [reference] gravity_mps2 was in it.
WashoutParams read_washout(const TomlFile& f, bool* gravity_given = nullptr);
/// An MPC cueing file ([mpc] tables); its [reference] and [input_limits] go into `reference`.
MpcParams read_mpc(const TomlFile& f, WashoutParams& reference, bool* gravity_given, double dt);
/// [reference] and [input_limits] of a cueing file.
void read_reference(const TomlFile& f, WashoutParams& p, bool* gravity_given, bool frame);
ServoConfig read_servo(const TomlFile& f);
VehicleParams read_vehicle(const TomlFile& f);
/// The engine file and every file it names, each parsed once (the engine file by the caller).
EngineConfig read_engine(const TomlFile& f);

}  // namespace motioncue::io
