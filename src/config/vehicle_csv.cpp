#include "motioncue/config/vehicle_csv.hpp"

#include <algorithm>
#include <cmath>

namespace motioncue {

namespace {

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
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != columns) return false;
    char* stop = nullptr;
    t = std::strtod(cells[std::size_t(time_column)].c_str(), &stop);
    return stop != cells[std::size_t(time_column)].c_str() && *stop == '\0' && std::isfinite(t);
  }
  return false;
}

}  // namespace

VehicleCsvReader::VehicleCsvReader(const std::filesystem::path& file, double dt)
    : source_(file.string()), dt_(dt), buffer_(1 << 20) {
  in_.rdbuf()->pubsetbuf(buffer_.data(), std::streamsize(buffer_.size()));
  in_.open(file);
  if (!in_) throw ConfigError(source_, 0, "", "cannot open the file");
  csv_ = std::make_unique<CsvRowReader>(in_, source_);
  const CsvRowReader& t = *csv_;
  ct_ = t.require("time_s");
  for (int k = 0; k < 3; ++k) {
    ca_[k] = t.require(std::string("a") + "xyz"[k] + "_mps2");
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
  // The ticks: k ≥ 1 with t₀ + k·dt ≤ t₁ (+ 1e-9·dt), t₁ the last row's time.
  double t1 = 0.0;
  if (last_row_time(file, ct_, t.header().size(), t1) && t1 >= b_.time) {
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
  for (int k = 0; k < 3; ++k) {
    s.a_IVo_V[k] = t.number(cells_, ca_[k]);
    s.w_IV_V[k] = t.number(cells_, cw_[k]);
    if (has_dw_) s.dw_IV_V[k] = t.number(cells_, cd_[k]);
  }
  s.has_angular_acceleration = has_dw_;
  if (croll_ >= 0) s.roll = t.number(cells_, croll_);
  if (cpitch_ >= 0) s.pitch = t.number(cells_, cpitch_);
  if (cspeed_ >= 0) s.speed = t.number(cells_, cspeed_);
  if (t.rows() > 1 && !(s.time > last_time_))
    throw ConfigError(source_, t.line(), "time_s",
                      "row " + std::to_string(t.rows()) + ": time " + std::to_string(s.time) +
                          " s is not after the previous row's " + std::to_string(last_time_) +
                          " s; time must increase strictly");
  last_time_ = s.time;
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
