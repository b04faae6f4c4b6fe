#pragma once
/// \file
/// Loading a scenario (config/scenarios/*.toml; keys in docs/config.md) and reading a
/// recorded drive (CSV of vehicle states). Offline: throws ConfigError naming file, line,
/// key or column, the bad value and what is allowed.

#include <filesystem>
#include <string>
#include <vector>

#include "motioncue/param_error.hpp"
#include "motioncue/vehicle/scenario.hpp"

namespace motioncue {

Scenario load_scenario(const std::filesystem::path& file);

/// How a recorded drive is read: the gravity that converts specific force, the longest
/// interval between samples (the engine file's [input_conditioning] max_sample_gap_s).
struct VehicleCsvOptions {
  double gravity = 9.81;         ///< m/s²
  double max_sample_gap = 0.25;  ///< s
};

/// A recorded drive: CSV with a header and at least time_s, the CG's linear motion as either
/// ax_mps2, ay_mps2, az_mps2 (acceleration, gravity excluded) or fx_mps2, fy_mps2, fz_mps2
/// (specific force f = a − g, gravity included, as an IMU at the CG reads it: +g on z at
/// rest), exactly one of the two, vehicle axes; wx_radps, wy_radps, wz_radps (angular
/// velocity, vehicle axes); optionally dwx_radps2, dwy_radps2, dwz_radps2 (all three),
/// roll_rad, pitch_rad (the attitude that converts specific force: 0 if absent), speed_mps.
/// Any sample intervals up to options.max_sample_gap; time strictly increasing (a duplicate,
/// a step back or a longer gap is an error naming its line). The samples are linearly
/// interpolated at t₀ + k·dt, k ≥ 1, up to the last sample's time (the engine derives the
/// angular acceleration from the interpolated rate unless it is given). With `warnings`, an
/// acceleration file whose az_mps2 averages within 10 % of g over its first 2 s gets one
/// (it looks like specific force).
std::vector<VehicleState> load_vehicle_csv(const std::filesystem::path& file, double dt,
                                           const VehicleCsvOptions& options = {},
                                           std::vector<std::string>* warnings = nullptr);

}  // namespace motioncue
