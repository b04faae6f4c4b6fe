#pragma once
/// \file
/// Loading a scenario (config/scenarios/*.toml; keys in docs/config.md) and reading a
/// recorded drive (CSV of vehicle states). Offline: throws ConfigError naming file, line,
/// key or column, the bad value and what is allowed.

#include <filesystem>
#include <vector>

#include "motioncue/config/drive_limits.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/vehicle/scenario.hpp"

namespace motioncue {

/// `dt` (s) is the engine tick the scenario will be sampled at: a duration_s beyond `limits`
/// (in time or ticks) is refused at its line.
Scenario load_scenario(const std::filesystem::path& file, double dt = 1e-3, const DriveLimits& limits = {});

/// A recorded drive: CSV with a header and at least time_s, ax_mps2, ay_mps2, az_mps2 (CG
/// acceleration in vehicle axes, gravity excluded), wx_radps, wy_radps, wz_radps (angular
/// velocity, vehicle axes); optionally dwx_radps2, dwy_radps2, dwz_radps2 (all three),
/// roll_rad, pitch_rad, speed_mps. Any sample rate; time strictly increasing. The samples
/// are linearly interpolated at t₀ + k·dt, k ≥ 1, up to the last sample's time (the engine
/// derives the angular acceleration from the interpolated rate unless it is given).
/// A drive beyond `limits` (its span in time or ticks, or time stamps too large to resolve
/// dt) is refused at the row where it goes beyond, before the ticks are allocated.
std::vector<VehicleState> load_vehicle_csv(const std::filesystem::path& file, double dt, const DriveLimits& limits = {});

}  // namespace motioncue
