#include "motioncue/tools/timeseries.hpp"

#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace motioncue::report {

namespace {

// The unit of a column from its name's suffix (the one place that reads the suffixes).
std::string unit_of(const std::string& name) {
  static const std::pair<const char*, const char*> kSuffix[] = {
      {"_mps2", "m/s^2"}, {"_radps", "rad/s"}, {"_mps", "m/s"}, {"_rad", "rad"}, {"_mA", "mA"},
      {"_bar", "bar"},    {"_N", "N"},         {"_m", "m"},     {"_s", "s"}};
  for (const auto& [suffix, unit] : kSuffix) {
    const std::string s(suffix);
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) return unit;
  }
  return "1";  // status, guard_active, engine_flags: codes and flags
}

std::vector<TimeseriesColumn> make_table() {
  std::vector<std::string> h{"time_s", "status"};
  for (const char* c : {"ax_mps2", "ay_mps2", "az_mps2", "wx_radps", "wy_radps", "wz_radps", "speed_mps"}) h.push_back(c);
  for (const char* c : {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"}) h.push_back(c);
  for (const char* c : {"x_act_m", "y_act_m", "z_act_m", "roll_act_rad", "pitch_act_rad", "yaw_act_rad"}) h.push_back(c);
  for (const char* c : {"head_x_m", "head_y_m", "head_z_m"}) h.push_back(c);
  for (int i = 1; i <= int(kLegs); ++i) {
    const std::string l = "leg" + std::to_string(i);
    for (const char* c : {"_length_cmd_m", "_length_m", "_velocity_cmd_mps", "_force_N", "_current_mA", "_pressure_bar"})
      h.push_back(l + c);
  }
  for (const char* pre : {"", "perceived_"})
    for (const char* who : {"veh", "sim"}) {
      for (const char* ax : {"x", "y", "z"}) h.push_back(std::string(pre) + "f_" + who + "_" + ax + "_mps2");
      for (const char* ax : {"x", "y", "z"}) h.push_back(std::string(pre) + "w_" + who + "_" + ax + "_radps");
    }
  for (const char* c : {"tilt_pitch_rad", "tilt_roll_rad", "guard_active", "stroke_margin_m", "engine_flags"})
    h.push_back(c);
  std::vector<TimeseriesColumn> t;
  for (const std::string& n : h) {
    const ColumnKind kind = n == "time_s" ? ColumnKind::Time
                            : (n == "status" || n == "guard_active" || n == "engine_flags") ? ColumnKind::Integer
                                                                                            : ColumnKind::Real;
    t.push_back({n, unit_of(n), kind});
  }
  return t;
}

// ",%.9g" without printf's parsing and locale work: std::to_chars with a precision is
// specified to give printf's digits (a third of the time per number here).
void put_real(std::string& line, double v) {
  char b[40];
  b[0] = ',';
  const auto r = std::to_chars(b + 1, b + sizeof b, v, std::chars_format::general, 9);
  line.append(b, std::size_t(r.ptr - b));
}

class CsvWriter final : public TimeseriesWriter {
 public:
  explicit CsvWriter(const std::filesystem::path& file) : file_(file) {
    f_ = std::fopen(file.c_str(), "w");
    if (!f_) throw std::runtime_error("cannot write " + file.string());
    std::setvbuf(f_, buffer_.data(), _IOFBF, buffer_.size());
    std::string h;
    for (const auto& c : timeseries_columns()) h += (h.empty() ? "" : ",") + c;
    h += "\n";
    std::fputs(h.c_str(), f_);
    line_.reserve(4096);
  }
  ~CsvWriter() override {
    if (f_) std::fclose(f_);
  }
  void write(const double* row) override {
    const auto& t = timeseries_table();
    line_.clear();
    for (std::size_t k = 0; k < t.size(); ++k) {
      switch (t[k].kind) {
        case ColumnKind::Time: {
          char b[48];
          line_.append(b, std::size_t(std::snprintf(b, sizeof b, "%.3f", row[k])));
          break;
        }
        case ColumnKind::Integer: {
          char b[32];
          b[0] = ',';
          const auto r = std::to_chars(b + 1, b + sizeof b, static_cast<long long>(row[k]));
          line_.append(b, std::size_t(r.ptr - b));
          break;
        }
        case ColumnKind::Real: put_real(line_, row[k]); break;
      }
    }
    line_ += '\n';
    std::fwrite(line_.data(), 1, line_.size(), f_);
  }
  void close() override {
    const bool ok = std::ferror(f_) == 0;
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (rc != 0 || !ok) throw std::runtime_error("writing " + file_.string() + " failed");
  }

 private:
  std::filesystem::path file_;
  std::FILE* f_ = nullptr;
  std::vector<char> buffer_ = std::vector<char>(1 << 20);
  std::string line_;
};

}  // namespace

const std::vector<TimeseriesColumn>& timeseries_table() {
  static const std::vector<TimeseriesColumn> t = make_table();
  return t;
}

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& c : timeseries_table()) n.push_back(c.name);
    return n;
  }();
  return names;
}

std::size_t timeseries_width() { return timeseries_table().size(); }

void timeseries_row(const EngineOutput& o, double* row) noexcept {
  double* p = row;
  *p++ = o.time;
  *p++ = double(int(o.status.code));
  for (int k = 0; k < 3; ++k) *p++ = o.vehicle.a_IVo_V[k];
  for (int k = 0; k < 3; ++k) *p++ = o.vehicle.w_IV_V[k];
  *p++ = o.vehicle.speed;
  const Vector6 qc = o.command.pose.xyzrpy(), qa = o.actual.pose.xyzrpy();
  for (int k = 0; k < kPoseAxes; ++k) *p++ = qc[k];
  for (int k = 0; k < kPoseAxes; ++k) *p++ = qa[k];
  for (int k = 0; k < 3; ++k) *p++ = o.washout.p_head[k];
  for (int i = 0; i < int(kLegs); ++i) {
    *p++ = o.legs_command.length[i];
    *p++ = o.plant.length[i];
    *p++ = o.legs_command.velocity[i];
    *p++ = o.force[i];
    *p++ = o.valve_current[i] * 1e3;
    *p++ = o.plant.pressure[i] * 1e-5;
  }
  for (const HeadMotion* h : {&o.vehicle_head, &o.simulator_head}) {
    for (int k = 0; k < 3; ++k) *p++ = h->f_H[k];
    for (int k = 0; k < 3; ++k) *p++ = h->w_H[k];
  }
  for (const Perceived* q : {&o.perceived_vehicle, &o.perceived_simulator}) {
    for (int k = 0; k < 3; ++k) *p++ = q->f[k];
    for (int k = 0; k < 3; ++k) *p++ = q->w[k];
  }
  *p++ = o.washout.rpy_tilt.y();
  *p++ = o.washout.rpy_tilt.x();
  *p++ = (o.status.flags & kEngineGuardActive) ? 1.0 : 0.0;
  *p++ = o.stroke_margin;
  *p++ = double(o.status.flags);
}

const char* to_string(TimeseriesFormat f) noexcept { return f == TimeseriesFormat::Hdf5 ? "hdf5" : "csv"; }

const char* timeseries_file_name(TimeseriesFormat f) noexcept {
  return f == TimeseriesFormat::Hdf5 ? "timeseries.h5" : "timeseries.csv";
}

std::unique_ptr<TimeseriesWriter> make_csv_timeseries_writer(const std::filesystem::path& file) {
  return std::make_unique<CsvWriter>(file);
}

}  // namespace motioncue::report
