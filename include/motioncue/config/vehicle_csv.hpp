#pragma once
/// \file
/// A recorded drive (CSV of vehicle states, columns in config/scenario_config.hpp) read as
/// a stream: rows are read as the ticks need them, so memory does not depend on the drive's
/// length. Offline: throws ConfigError naming file, line and column of bad input.

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "motioncue/config/csv_table.hpp"
#include "motioncue/config/scenario_config.hpp"
#include "motioncue/vehicle/vehicle_state_source.hpp"

namespace motioncue {

/// The states at t₀ + k·dt, k ≥ 1, up to the last row's time, linearly interpolated
/// between the rows; columns, checks and warnings as load_vehicle_csv() (which is all of
/// them at once): each row is checked when the stream reaches it.
class VehicleCsvReader final : public VehicleStateSource {
 public:
  /// Opens `file`, reads the header and the first two rows (throws ConfigError); with
  /// `warnings`, the az-looks-like-g check reads the first 2 s now.
  VehicleCsvReader(const std::filesystem::path& file, double dt, const VehicleCsvOptions& options = {},
                   std::vector<std::string>* warnings = nullptr);
  bool next(VehicleState& v) override;
  /// Exact when the file's last row can be read from its end; else estimated from the size.
  std::size_t expected_ticks() const override { return expected_; }

 private:
  bool read_sample(VehicleState& v);

  std::string source_;
  double dt_;
  VehicleCsvOptions options_;
  bool specific_force_ = false;
  int last_line_ = 0;
  std::vector<char> buffer_;
  std::ifstream in_;
  std::unique_ptr<CsvRowReader> csv_;
  std::vector<std::string> cells_;
  int ct_ = -1, ca_[3] = {-1, -1, -1}, cw_[3] = {-1, -1, -1}, cd_[3] = {-1, -1, -1};
  int croll_ = -1, cpitch_ = -1, cspeed_ = -1;
  bool has_dw_ = false;
  VehicleState a_, b_;  // the rows around the next tick's time
  bool at_end_ = false;
  double t0_ = 0.0, first_time_ = 0.0, last_time_ = 0.0;
  long k_ = 0;
  std::size_t expected_ = 0;
};

}  // namespace motioncue
