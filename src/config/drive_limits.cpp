#include "motioncue/config/drive_limits.hpp"

#include <cmath>

#include "motioncue/param_error.hpp"

namespace motioncue {

std::optional<std::string> drive_span_error(double t0, double t1, double dt, const DriveLimits& limits, bool complete) {
  using detail::fmt;
  const double span = t1 - t0;
  if (!std::isfinite(span)) return "the drive from " + fmt(t0) + " s to " + fmt(t1) + " s has no finite length";
  if (span > limits.max_duration_s)
    return "the drive spans " + fmt(span) + " s (from " + fmt(t0) + " s to " + fmt(t1) + " s); at most " +
           fmt(limits.max_duration_s) + " s (replay --max-duration-s)";
  // The tick count as a double: no integer conversion of a huge quotient.
  if (span / dt > double(limits.max_ticks))
    return "the drive spans " + fmt(span) + " s, " + fmt(span / dt) + " ticks of " + fmt(dt * 1e3) + " ms; at most " +
           std::to_string(limits.max_ticks) + " ticks (replay --max-ticks)";
  const double t = std::max(std::abs(t0), std::abs(t1));
  const double resolution = std::nextafter(t, HUGE_VAL) - t;
  if (resolution > 1e-3 * dt)
    return "a time of " + fmt(t) + " s is resolved to " + fmt(resolution) + " s only (the spacing of doubles there); " +
           "the engine tick of " + fmt(dt * 1e3) + " ms needs at least " + fmt(1e-3 * dt) +
           " s: give times from the drive's start";
  if (complete && !(span >= dt))
    return "the drive spans " + fmt(span) + " s (from " + fmt(t0) + " s to " + fmt(t1) + " s), less than one engine tick of " +
           fmt(dt * 1e3) + " ms: nothing to replay";
  return std::nullopt;
}

}  // namespace motioncue
