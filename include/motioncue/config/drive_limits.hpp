#pragma once
/// \file
/// A bound on the work a drive may ask for (issue 20). Replay streams its input (memory does
/// not depend on the drive's length), but a two-line file could still ask for days of engine
/// ticks, hours of CPU and a time series of terabytes; and time
/// stamps so large that a double cannot resolve the tick (near 1e17 s the spacing of
/// doubles is 16 s) would be replayed as a different drive. Both are refused before anything
/// is allocated, by the loader, with the file, line and key (docs/config.md).

#include <cstdint>
#include <optional>
#include <string>

namespace motioncue {

struct DriveLimits {
  double max_duration_s = 36000.0;      ///< s, the longest drive (replay --max-duration-s): 10 h
  std::int64_t max_ticks = 36'000'000;  ///< engine ticks (replay --max-ticks): 10 h at 1 kHz
};

/// Why a drive from time t0 to t1 (s, the sender's clock) sampled every dt (s) may not be
/// replayed: a span that is not finite or not positive, longer than limits.max_duration_s
/// or than limits.max_ticks ticks, or time stamps whose resolution near max(|t0|, |t1|) is
/// coarser than dt/1000 (the spacing of doubles there); when `complete` (t1 is the drive's
/// end, not a sample on the way there), also a span shorter than one tick (nothing to
/// replay). nullopt when it may. The message names the value and the bound; the caller
/// names file, line and key.
std::optional<std::string> drive_span_error(double t0, double t1, double dt, const DriveLimits& limits,
                                            bool complete = true);

}  // namespace motioncue
