#include "motioncue/config/scenario_config.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "motioncue/config/csv_table.hpp"
#include "motioncue/vehicle/specific_force.hpp"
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

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
}  // namespace

std::vector<VehicleState> load_vehicle_csv(const std::filesystem::path& file, double dt, const VehicleCsvOptions& options,
                                           std::vector<std::string>* warnings) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "", "cannot open the file");
  const CsvTable t = CsvTable::read(in, file.string());
  if (t.rows() < 2) throw ConfigError(file.string(), 0, "", "needs at least two data rows (found " + std::to_string(t.rows()) + ")");
  const int ct = t.require("time_s");
  // The linear motion: CG acceleration (gravity excluded) or specific force (gravity
  // included, as an IMU reads it), exactly one of the two.
  const char* const acc_names[3] = {"ax_mps2", "ay_mps2", "az_mps2"};
  const char* const sf_names[3] = {"fx_mps2", "fy_mps2", "fz_mps2"};
  int acc_given = -1, sf_given = -1;
  for (int k = 0; k < 3; ++k) {
    if (acc_given < 0 && t.find(acc_names[k]) >= 0) acc_given = k;
    if (sf_given < 0 && t.find(sf_names[k]) >= 0) sf_given = k;
  }
  if (acc_given >= 0 && sf_given >= 0)
    throw ConfigError(file.string(), 1, std::string(acc_names[acc_given]) + ", " + sf_names[sf_given],
                      "both acceleration (ax_mps2, ay_mps2, az_mps2: gravity excluded) and specific force (fx_mps2, "
                      "fy_mps2, fz_mps2: gravity included, as an IMU reads it) columns; give exactly one of the two sets");
  if (acc_given < 0 && sf_given < 0)
    throw ConfigError(file.string(), 1, "ax_mps2",
                      "missing column; give the CG's acceleration ax_mps2, ay_mps2, az_mps2 (gravity excluded) or its "
                      "specific force fx_mps2, fy_mps2, fz_mps2 (gravity included, as an IMU reads it)");
  const bool specific_force = sf_given >= 0;
  const char* const* lin_names = specific_force ? sf_names : acc_names;
  const int ca[3] = {t.require(lin_names[0]), t.require(lin_names[1]), t.require(lin_names[2])};
  const int cw[3] = {t.require("wx_radps"), t.require("wy_radps"), t.require("wz_radps")};
  const int cd[3] = {t.find("dwx_radps2"), t.find("dwy_radps2"), t.find("dwz_radps2")};
  const int n_dw = (cd[0] >= 0) + (cd[1] >= 0) + (cd[2] >= 0);
  if (n_dw != 0 && n_dw != 3)
    throw ConfigError(file.string(), 1, cd[0] < 0 ? "dwx_radps2" : (cd[1] < 0 ? "dwy_radps2" : "dwz_radps2"),
                      "missing column; give all three of dwx_radps2, dwy_radps2, dwz_radps2 or none");
  const int croll = t.find("roll_rad"), cpitch = t.find("pitch_rad"), cspeed = t.find("speed_mps");
  std::vector<VehicleState> samples(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    VehicleState& v = samples[r];
    v.time = t.number(r, ct);
    Vector3 lin;
    for (int k = 0; k < 3; ++k) {
      lin[k] = t.number(r, ca[k]);
      v.w_IV_V[k] = t.number(r, cw[k]);
      if (n_dw == 3) v.dw_IV_V[k] = t.number(r, cd[k]);
    }
    v.has_angular_acceleration = n_dw == 3;
    if (croll >= 0) v.roll = t.number(r, croll);
    if (cpitch >= 0) v.pitch = t.number(r, cpitch);
    if (cspeed >= 0) v.speed = t.number(r, cspeed);
    v.a_IVo_V = specific_force ? acceleration_from_specific_force(lin, v.roll, v.pitch, options.gravity) : lin;
    // The work the drive asks for (its span in time and ticks, its time resolution), row by
    // row, before the ticks are allocated: after the row's own time checks.
    const auto span_check = [&] {
      if (const auto why = drive_span_error(samples.front().time, v.time, dt, options.limits, r + 1 == t.rows()))
        throw ConfigError(file.string(), t.line_of(r), "time_s", "row " + std::to_string(r + 1) + ": " + *why);
    };
    if (r == 0) {
      span_check();
      continue;
    }
    // Time stamps: any intervals, but strictly increasing and no gap the interpolation
    // would bridge with an invented motion.
    const double prev = samples[r - 1].time;
    const std::string where = " (line " + std::to_string(t.line_of(r - 1)) + ")";
    if (v.time == prev)
      throw ConfigError(file.string(), t.line_of(r), "time_s",
                        "duplicate time stamp " + num(v.time) + " s, the same as the row before" + where +
                            "; time must increase strictly");
    if (v.time < prev)
      throw ConfigError(file.string(), t.line_of(r), "time_s",
                        "time goes backwards: " + num(v.time) + " s after " + num(prev) + " s" + where +
                            "; time must increase strictly (a recording of two sessions? replay each alone)");
    span_check();
    if (v.time - prev > options.max_sample_gap)
      throw ConfigError(file.string(), t.line_of(r), "time_s",
                        "a gap of " + num(v.time - prev) + " s after " + num(prev) + " s" + where + "; at most " +
                            num(options.max_sample_gap) +
                            " s between samples (the engine file's [input_conditioning] max_sample_gap_s)");
  }
  // Acceleration columns carrying gravity: an IMU's specific force given as acceleration
  // would be cued as a sustained 1 g heave.
  if (!specific_force && warnings) {
    double sum = 0.0;
    int n = 0;
    for (const VehicleState& v : samples)
      if (v.time <= samples.front().time + 2.0) sum += v.a_IVo_V.z(), ++n;
    const double mean = sum / n;
    if (std::abs(mean - options.gravity) <= 0.1 * options.gravity)
      warnings->push_back(file.string() + ": az_mps2 averages " + num(mean) + " m/s² over the first " +
                          num(std::min(2.0, samples.back().time - samples.front().time)) +
                          " s, within 10 % of g: this looks like specific force (gravity included, as an IMU reads "
                          "it), which would be cued as a sustained 1 g heave; if it is, name the columns fx_mps2, "
                          "fy_mps2, fz_mps2");
  }
  // Linear interpolation at t0 + k·dt.
  std::vector<VehicleState> out;
  const double t0 = samples.front().time, t1 = samples.back().time;
  out.reserve(std::size_t((t1 - t0) / dt) + 1);
  std::size_t j = 0;
  for (long k = 1;; ++k) {
    const double tk = t0 + double(k) * dt;
    if (tk > t1 + 1e-9 * dt) break;
    while (j + 2 < samples.size() && samples[j + 1].time < tk) ++j;
    const VehicleState& a = samples[j];
    const VehicleState& b = samples[j + 1];
    const double u = std::clamp((tk - a.time) / (b.time - a.time), 0.0, 1.0);
    VehicleState v = a;
    v.time = tk;
    v.a_IVo_V = a.a_IVo_V + u * (b.a_IVo_V - a.a_IVo_V);
    v.w_IV_V = a.w_IV_V + u * (b.w_IV_V - a.w_IV_V);
    v.dw_IV_V = a.dw_IV_V + u * (b.dw_IV_V - a.dw_IV_V);
    v.roll = a.roll + u * (b.roll - a.roll);
    v.pitch = a.pitch + u * (b.pitch - a.pitch);
    v.speed = a.speed + u * (b.speed - a.speed);
    out.push_back(v);
  }
  return out;
}

}  // namespace motioncue
