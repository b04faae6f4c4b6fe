#pragma once
/// \file
/// A drive as a stream: vehicle states pulled one per engine tick, so that a drive of any
/// length runs in constant memory (the replay, the Python package). Offline: next() may
/// read a file and throw (a ConfigError naming the line of bad input).

#include <cstddef>

#include "motioncue/vehicle/vehicle_state.hpp"

namespace motioncue {

class VehicleStateSource {
 public:
  virtual ~VehicleStateSource() = default;
  /// The next tick's state into `v`; false at the end of the drive.
  virtual bool next(VehicleState& v) = 0;
  /// The number of ticks the drive has: exact for a scenario and a CSV whose last row is
  /// readable; otherwise an estimate (used for the progress bar and the figures' thinning).
  virtual std::size_t expected_ticks() const = 0;
};

}  // namespace motioncue
