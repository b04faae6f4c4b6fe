#include "motioncue/config/scenario_config.hpp"

#include <cctype>
#include <cmath>
#include <fstream>

#include "motioncue/config/vehicle_csv.hpp"
#include "toml_reader.hpp"

namespace motioncue {

Scenario load_scenario(const std::filesystem::path& file, double dt, const DriveLimits& limits) {
  using io::Range;
  io::TomlFile f(file);
  f.root({});
  f.allow_tables({"scenario", "profile", "double_lane_change", "brake_to_stop"});
  auto sc = f.section("scenario", {"name", "description", "manoeuvre", "duration_s", "initial_speed_mps"});
  const std::string name = sc.string("name");
  // The name becomes a report folder and file names: letters, digits, '_', '-', '.', not
  // starting with '.' (no path, no "..", nothing hidden).
  {
    bool ok = !name.empty() && name.size() <= 100 && name.front() != '.';
    for (char ch : name) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.');
    if (!ok)
      sc.fail("name", "is \"" + name + "\"; must be 1-100 letters, digits, '_', '-' or '.', not starting with '.' "
                      "(it names the report folder)");
  }
  const std::string description = sc.optional_string("description").value_or("");
  const std::string m = sc.choice("manoeuvre", {"profile", "double_lane_change", "brake_to_stop"});
  const double duration = sc.number("duration_s", {0.0, 24 * 3600.0, true, false});
  if (const auto why = drive_span_error(0.0, duration, dt, limits)) sc.fail("duration_s", *why);
  const double v0 = sc.number("initial_speed_mps", Range::closed(0.0, 100.0));
  // Only the manoeuvre's own table may be present.
  for (const char* t : {"profile", "double_lane_change", "brake_to_stop"})
    if (m != t && f.line_of(t, "") > 0)
      f.fail(f.line_of(t, ""), std::string("[") + t + "]",
             std::string("this table belongs to manoeuvre \"") + t + "\", but [scenario] manoeuvre is \"" + m + "\"");
  Scenario s;
  if (m == "profile") {
    auto p = f.section("profile", {"blend_s", "accel_mps2", "yaw_rate_radps"});
    const double blend = p.number("blend_s", {0.0, 10.0, true, false});
    std::vector<std::array<double, 2>> accel, yaw;
    for (const auto& [key, out] : {std::pair<const char*, std::vector<std::array<double, 2>>*>{"accel_mps2", &accel},
                                   {"yaw_rate_radps", &yaw}}) {
      const std::vector<double> flat = p.pairs(key);
      for (std::size_t i = 0; i + 1 < flat.size(); i += 2) {
        if (i >= 2 && flat[i] < (*out).back()[0])
          p.fail(key, "time " + std::to_string(flat[i]) + " s of point " + std::to_string(i / 2 + 1) +
                          " is earlier than the point before; times must not decrease");
        out->push_back({flat[i], flat[i + 1]});
      }
    }
    for (const auto& q : accel)
      if (std::abs(q[1]) > 20.0) p.fail("accel_mps2", "has " + std::to_string(q[1]) + " m/s²; |a_x| must be <= 20 m/s²");
    for (const auto& q : yaw)
      if (std::abs(q[1]) > 2.0) p.fail("yaw_rate_radps", "has " + std::to_string(q[1]) + " rad/s; |r| must be <= 2 rad/s");
    s = profile_scenario(name, duration, v0, accel, yaw, blend);
  } else if (m == "double_lane_change") {
    auto p = f.section("double_lane_change", {"start_s", "lane_offset_m", "change_length_m", "hold_length_m"});
    s = double_lane_change_scenario(name, duration, v0, p.number("start_s", Range::non_negative()),
                                    p.number("lane_offset_m", Range::closed(-10.0, 10.0)),
                                    p.number("change_length_m", {1.0, 1000.0, false, false}),
                                    p.number("hold_length_m", Range::closed(0.0, 1000.0)));
    if (v0 <= 0.0) sc.fail("initial_speed_mps", "is 0; a lane change needs a speed > 0");
  } else {
    auto p = f.section("brake_to_stop", {"start_s", "deceleration_mps2", "onset_s"});
    const double start = p.number("start_s", Range::non_negative());
    const double decel = p.number("deceleration_mps2", {0.0, 15.0, true, false});
    const double onset = p.number("onset_s", {0.01, 5.0, false, false});
    // The ramp-in must end before the car stops (found by fuzz_scenario: the profile's points
    // went back in time and the core's invalid_argument escaped the loader).
    if (onset > v0 / decel)
      p.fail("onset_s", "is " + detail::fmt(onset) + " s; the car stops " + detail::fmt(v0 / decel) +
                            " s after the brake starts (initial_speed_mps / deceleration_mps2): onset_s must be at most that");
    s = brake_to_stop_scenario(name, duration, v0, start, decel, onset);
  }
  s.description = description;
  return s;
}

std::vector<VehicleState> load_vehicle_csv(const std::filesystem::path& file, double dt, const VehicleCsvOptions& options,
                                           std::vector<std::string>* warnings) {
  VehicleCsvReader reader(file, dt, options, warnings);
  std::vector<VehicleState> out;
  out.reserve(reader.expected_ticks());
  for (VehicleState v; reader.next(v);) out.push_back(v);
  return out;
}

}  // namespace motioncue
