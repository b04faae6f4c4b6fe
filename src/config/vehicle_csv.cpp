#include "motioncue/config/vehicle_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "motioncue/vehicle/specific_force.hpp"

namespace motioncue {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// The time of the file's last data row, read from its end (false if it cannot be parsed:
// the row is then checked, and reported, when the stream reaches it).
bool last_row_time(const std::filesystem::path& file, int time_column, std::size_t columns, double& t) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff n = std::min<std::streamoff>(size, 1 << 16);
  std::string tail(std::size_t(n), '\0');
  in.seekg(size - n);
  in.read(tail.data(), n);
  std::size_t end = tail.size();
  while (end > 0) {
    const std::size_t nl = tail.rfind('\n', end - 1);
    const std::size_t begin = nl == std::string::npos ? 0 : nl + 1;
    if (nl == std::string::npos && n < size) return false;  // a line longer than the tail
    const std::string line = tail.substr(begin, end - begin);
    end = nl == std::string::npos ? 0 : nl;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::vector<std::string> cells;
    try {
      cells = split_csv_line(line);
    } catch (const ConfigError&) {
      return false;  // the reader names the bad line when it gets there
    }
    if (cells.size() != columns) return false;
    char* stop = nullptr;
    t = std::strtod(cells[std::size_t(time_column)].c_str(), &stop);
    return stop != cells[std::size_t(time_column)].c_str() && *stop == '\0' && std::isfinite(t);
  }
  return false;
}

}  // namespace

VehicleCsvReader::VehicleCsvReader(const std::filesystem::path& file, double dt, const VehicleCsvOptions& options,
                                   std::vector<std::string>* warnings)
    : source_(file.string()), dt_(dt), options_(options), buffer_(1 << 20) {
  in_.rdbuf()->pubsetbuf(buffer_.data(), std::streamsize(buffer_.size()));
  in_.open(file);
  if (!in_) throw ConfigError(source_, 0, "", "cannot open the file");
  csv_ = std::make_unique<CsvRowReader>(in_, source_);
  const CsvRowReader& t = *csv_;
  ct_ = t.require("time_s");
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
    throw ConfigError(source_, 1, std::string(acc_names[acc_given]) + ", " + sf_names[sf_given],
                      "both acceleration (ax_mps2, ay_mps2, az_mps2: gravity excluded) and specific force (fx_mps2, "
                      "fy_mps2, fz_mps2: gravity included, as an IMU reads it) columns; give exactly one of the two sets");
  if (acc_given < 0 && sf_given < 0)
    throw ConfigError(source_, 1, "ax_mps2",
                      "missing column; give the CG's acceleration ax_mps2, ay_mps2, az_mps2 (gravity excluded) or its "
                      "specific force fx_mps2, fy_mps2, fz_mps2 (gravity included, as an IMU reads it)");
  specific_force_ = sf_given >= 0;
  const char* const* lin_names = specific_force_ ? sf_names : acc_names;
  for (int k = 0; k < 3; ++k) {
    ca_[k] = t.require(lin_names[k]);
    cw_[k] = t.require(std::string("w") + "xyz"[k] + "_radps");
    cd_[k] = t.find(std::string("dw") + "xyz"[k] + "_radps2");
  }
  const int n_dw = (cd_[0] >= 0) + (cd_[1] >= 0) + (cd_[2] >= 0);
  if (n_dw != 0 && n_dw != 3)
    throw ConfigError(source_, 1, cd_[0] < 0 ? "dwx_radps2" : (cd_[1] < 0 ? "dwy_radps2" : "dwz_radps2"),
                      "missing column; give all three of dwx_radps2, dwy_radps2, dwz_radps2 or none");
  has_dw_ = n_dw == 3;
  croll_ = t.find("roll_rad");
  cpitch_ = t.find("pitch_rad");
  cspeed_ = t.find("speed_mps");
  if (!read_sample(a_) || !read_sample(b_))
    throw ConfigError(source_, 0, "", "needs at least two data rows (found " + std::to_string(csv_->rows()) + ")");
  t0_ = a_.time;
  // Acceleration columns carrying gravity: an IMU's specific force given as acceleration
  // would be cued as a sustained 1 g heave. The first 2 s, read on their own.
  if (!specific_force_ && warnings) {
    std::ifstream head(file);
    CsvRowReader r(head, source_);
    std::vector<std::string> cells;
    double sum = 0.0, last = t0_;
    int n = 0;
    while (r.next_row(cells)) {
      const double tr = r.number(cells, ct_);
      if (tr > t0_ + 2.0) {
        last = t0_ + 2.0;
        break;
      }
      sum += r.number(cells, ca_[2]);
      ++n;
      last = tr;
    }
    const double mean = sum / n;
    if (std::abs(mean - options_.gravity) <= 0.1 * options_.gravity)
      warnings->push_back(source_ + ": az_mps2 averages " + num(mean) + " m/s² over the first " +
                          num(std::min(2.0, last - t0_)) +
                          " s, within 10 % of g: this looks like specific force (gravity included, as an IMU reads "
                          "it), which would be cued as a sustained 1 g heave; if it is, name the columns fx_mps2, "
                          "fy_mps2, fz_mps2");
  }
  // The ticks: k ≥ 1 with t₀ + k·dt ≤ t₁ (+ 1e-9·dt), t₁ the last row's time.
  double t1 = 0.0;
  const bool t1_known = last_row_time(file, ct_, t.header().size(), t1) && t1 >= b_.time;
  // The whole drive's span, known from its last row before anything runs (a two-row file
  // spanning a day is refused here); the row-by-row check above catches the rest.
  if (t1_known && drive_span_error(t0_, t1, dt_, options_.limits, true)) {
    // Refused: the row that goes beyond, found by reading from the start (or the last row,
    // for a drive shorter than one tick), for the message.
    std::ifstream again(file);
    CsvRowReader r(again, source_);
    std::vector<std::string> cells;
    double last = t0_;
    while (r.next_row(cells)) {
      last = r.number(cells, ct_);
      if (const auto why = drive_span_error(t0_, last, dt_, options_.limits, false))
        throw ConfigError(source_, r.line(), "time_s", "row " + std::to_string(r.rows()) + ": " + *why);
    }
    if (const auto why = drive_span_error(t0_, last, dt_, options_.limits, true))
      throw ConfigError(source_, r.line(), "time_s", "row " + std::to_string(r.rows()) + ": " + *why);
  }
  if (t1_known) {
    const double lim = t1 + 1e-9 * dt_;
    long k = std::max(0L, long(std::floor((lim - t0_) / dt_)));
    while (t0_ + double(k + 1) * dt_ <= lim) ++k;
    while (k > 0 && t0_ + double(k) * dt_ > lim) --k;
    expected_ = std::size_t(k);
  } else {  // estimated from the first rows' spacing and the file's size
    std::error_code ec;
    const double bytes = double(std::filesystem::file_size(file, ec));
    const double per_row = std::max(1.0, double(in_.tellg()) / 3.0);
    expected_ = std::size_t(std::max(1.0, bytes / per_row * (b_.time - a_.time) / dt_));
  }
}

bool VehicleCsvReader::read_sample(VehicleState& v) {
  if (!csv_->next_row(cells_)) return false;
  const CsvRowReader& t = *csv_;
  VehicleState s;
  s.time = t.number(cells_, ct_);
  Vector3 lin;
  for (int k = 0; k < 3; ++k) {
    lin[k] = t.number(cells_, ca_[k]);
    s.w_IV_V[k] = t.number(cells_, cw_[k]);
    if (has_dw_) s.dw_IV_V[k] = t.number(cells_, cd_[k]);
  }
  s.has_angular_acceleration = has_dw_;
  if (croll_ >= 0) s.roll = t.number(cells_, croll_);
  if (cpitch_ >= 0) s.pitch = t.number(cells_, cpitch_);
  if (cspeed_ >= 0) s.speed = t.number(cells_, cspeed_);
  s.a_IVo_V = specific_force_ ? acceleration_from_specific_force(lin, s.roll, s.pitch, options_.gravity) : lin;
  if (t.rows() > 1) {
    // Time stamps: any intervals, but strictly increasing and no gap the interpolation
    // would bridge with an invented motion.
    const double prev = last_time_;
    const std::string where = " (line " + std::to_string(last_line_) + ")";
    if (s.time == prev)
      throw ConfigError(source_, t.line(), "time_s",
                        "duplicate time stamp " + num(s.time) + " s, the same as the row before" + where +
                            "; time must increase strictly");
    if (s.time < prev)
      throw ConfigError(source_, t.line(), "time_s",
                        "time goes backwards: " + num(s.time) + " s after " + num(prev) + " s" + where +
                            "; time must increase strictly (a recording of two sessions? replay each alone)");
    if (s.time - prev > options_.max_sample_gap)
      throw ConfigError(source_, t.line(), "time_s",
                        "a gap of " + num(s.time - prev) + " s after " + num(prev) + " s" + where + "; at most " +
                            num(options_.max_sample_gap) +
                            " s between samples (the engine file's [input_conditioning] max_sample_gap_s)");
  }
  // The work the drive asks for (its span in time and ticks, its time resolution), row by
  // row as it streams in, after the row's own time checks.
  if (t.rows() == 1) first_time_ = s.time;
  if (const auto why = drive_span_error(first_time_, s.time, dt_, options_.limits, false))
    throw ConfigError(source_, t.line(), "time_s", "row " + std::to_string(t.rows()) + ": " + *why);
  last_time_ = s.time;
  last_line_ = t.line();
  v = s;
  return true;
}

bool VehicleCsvReader::next(VehicleState& v) {
  if (at_end_) return false;
  const double tk = t0_ + double(k_ + 1) * dt_;
  // Advance to the rows a < tk ≤ b (or the last two rows).
  while (b_.time < tk) {
    VehicleState c;
    if (!read_sample(c)) break;
    a_ = b_;
    b_ = c;
  }
  if (tk > b_.time + 1e-9 * dt_) {
    at_end_ = true;
    return false;
  }
  ++k_;
  const VehicleState& a = a_;
  const VehicleState& b = b_;
  const double u = std::clamp((tk - a.time) / (b.time - a.time), 0.0, 1.0);
  v = a;
  v.time = tk;
  v.a_IVo_V = a.a_IVo_V + u * (b.a_IVo_V - a.a_IVo_V);
  v.w_IV_V = a.w_IV_V + u * (b.w_IV_V - a.w_IV_V);
  v.dw_IV_V = a.dw_IV_V + u * (b.dw_IV_V - a.dw_IV_V);
  v.roll = a.roll + u * (b.roll - a.roll);
  v.pitch = a.pitch + u * (b.pitch - a.pitch);
  v.speed = a.speed + u * (b.speed - a.speed);
  return true;
}

}  // namespace motioncue
