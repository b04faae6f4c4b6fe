#include "motioncue/bridges/generic_mapping.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "motioncue/param_error.hpp"
#include "motioncue/vehicle/specific_force.hpp"

namespace motioncue::bridges {

namespace {

struct Unit {
  const char* name;
  Quantity kind;  // Accel also stands for AngularVelocity etc. by the table below
  double scale;
};
constexpr double kPi = 3.14159265358979323846;
constexpr double kStandardGravity = 9.80665;

// The units each quantity accepts and their scale to SI (time: to µs). "g" is [source]
// gravity_mps2 (standard gravity by default), resolved when the mapping is read.
const Unit kUnits[] = {
    {"m/s^2", Quantity::Accel, 1.0},          {"mps2", Quantity::Accel, 1.0},
    {"g", Quantity::Accel, kStandardGravity}, {"ft/s^2", Quantity::Accel, 0.3048},
    {"rad/s", Quantity::AngularVelocity, 1.0}, {"radps", Quantity::AngularVelocity, 1.0},
    {"deg/s", Quantity::AngularVelocity, kPi / 180.0}, {"degps", Quantity::AngularVelocity, kPi / 180.0},
    {"rad/s^2", Quantity::AngularAccel, 1.0}, {"radps2", Quantity::AngularAccel, 1.0},
    {"deg/s^2", Quantity::AngularAccel, kPi / 180.0}, {"degps2", Quantity::AngularAccel, kPi / 180.0},
    {"rad", Quantity::Roll, 1.0},             {"deg", Quantity::Roll, kPi / 180.0},
    {"m/s", Quantity::Speed, 1.0},            {"mps", Quantity::Speed, 1.0},
    {"km/h", Quantity::Speed, 1.0 / 3.6},     {"kph", Quantity::Speed, 1.0 / 3.6},
    {"mph", Quantity::Speed, 0.44704},
    {"s", Quantity::Time, 1e6},               {"ms", Quantity::Time, 1e3},
    {"us", Quantity::Time, 1.0},
};

Quantity unit_kind(Quantity q) { return q == Quantity::Pitch ? Quantity::Roll : q; }

const char* quantity_name(Quantity q) {
  switch (q) {
    case Quantity::Accel: return "accel";
    case Quantity::AngularVelocity: return "angular_velocity";
    case Quantity::AngularAccel: return "angular_accel";
    case Quantity::Roll: return "roll";
    case Quantity::Pitch: return "pitch";
    case Quantity::Speed: return "speed";
    case Quantity::Time: return "time";
  }
  return "?";
}

std::string units_of(Quantity q) {
  std::string s;
  for (const Unit& u : kUnits)
    if (u.kind == unit_kind(q)) s += (s.empty() ? "" : ", ") + std::string("\"") + u.name + "\"";
  return s;
}

int line_of(const toml::node& n) { return int(n.source().begin.line); }

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(int line, const std::string& key, const std::string& msg) const {
    throw ConfigError(file_, line, key, msg);
  }
  void only_keys(const toml::table& t, const std::string& where, std::initializer_list<const char*> keys) const {
    for (const auto& [k, v] : t) {
      bool known = false;
      std::string allowed;
      for (const char* a : keys) {
        known = known || k.str() == a;
        allowed += (allowed.empty() ? "" : ", ") + std::string(a);
      }
      if (!known) fail(line_of(v), where + std::string(k.str()), "unknown key; allowed: " + allowed);
    }
  }
  std::string str(const toml::table& t, const std::string& where, const char* key, const std::string& def, bool required) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(line_of(t), where + key, "missing (required)");
      return def;
    }
    if (!n->is_string()) fail(line_of(*n), where + key, "must be a string");
    return std::string(n->as_string()->get());
  }
  bool boolean(const toml::table& t, const std::string& where, const char* key, bool def) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    if (!n->is_boolean()) fail(line_of(*n), where + key, "must be true or false");
    return n->as_boolean()->get();
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace

GenericMapping parse_generic_mapping(std::string_view text, const std::string& name) {
  Reader rd(name);
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    rd.fail(int(e.source().begin.line), "", std::string("not valid TOML: ") + std::string(e.description()));
  }
  rd.only_keys(root, "", {"source", "field"});
  GenericMapping m;
  m.file = name;
  const toml::table* src = root["source"].as_table();
  if (!src) rd.fail(0, "[source]", "missing (required: format, gravity_included)");
  rd.only_keys(*src, "[source] ", {"format", "delimiter", "header", "gravity_included", "gravity_mps2"});
  const std::string fmt = rd.str(*src, "[source] ", "format", "", true);
  if (fmt == "csv") m.format = GenericMapping::Format::Csv;
  else if (fmt == "json") m.format = GenericMapping::Format::Json;
  else rd.fail(line_of(*src->get("format")), "[source] format", "is \"" + fmt + "\"; allowed: \"csv\", \"json\"");
  const std::string delim = rd.str(*src, "[source] ", "delimiter", ",", false);
  if (delim == "\\t" || delim == "\t") m.delimiter = '\t';
  else if (delim.size() == 1 && delim != "\"" && delim != "#") m.delimiter = delim[0];
  else rd.fail(line_of(*src->get("delimiter")), "[source] delimiter", "is \"" + delim + "\"; must be one character (or \"\\t\"), not '\"' or '#'");
  m.header = rd.boolean(*src, "[source] ", "header", true);
  if (!src->get("gravity_included"))
    rd.fail(line_of(*src), "[source] gravity_included",
            "missing (required): true if the accelerations are specific force (an accelerometer's reading, +1 g up at "
            "rest), false if they are the CG's acceleration with gravity excluded");
  m.gravity_included = rd.boolean(*src, "[source] ", "gravity_included", true);
  if (const toml::node* g = src->get("gravity_mps2")) {
    const auto v = g->value<double>();
    if (!v || !(*v >= 9.7 && *v <= 9.9))
      rd.fail(line_of(*g), "[source] gravity_mps2", "must be a number in [9.7, 9.9] m/s^2");
    m.gravity = *v;
    m.gravity_set = true;
  }

  const toml::array* fields = root["field"].as_array();
  if (!fields || fields->empty()) rd.fail(0, "[[field]]", "missing: at least accel x, y and z must be mapped");
  int count[7][3] = {};
  std::set<std::string> names;
  for (std::size_t i = 0; i < fields->size(); ++i) {
    const toml::table* t = (*fields)[i].as_table();
    const std::string where = "[[field]] #" + std::to_string(i + 1) + " ";
    if (!t) rd.fail(line_of((*fields)[i]), where, "must be a table");
    rd.only_keys(*t, where, {"quantity", "axis", "column", "unit", "sign"});
    FieldMap f;
    const std::string q = rd.str(*t, where, "quantity", "", true);
    bool found = false;
    for (Quantity c : {Quantity::Accel, Quantity::AngularVelocity, Quantity::AngularAccel, Quantity::Roll, Quantity::Pitch,
                       Quantity::Speed, Quantity::Time})
      if (q == quantity_name(c)) {
        f.quantity = c;
        found = true;
      }
    if (!found)
      rd.fail(line_of(*t->get("quantity")), where + "quantity",
              "is \"" + q + "\"; allowed: accel, angular_velocity, angular_accel, roll, pitch, speed, time");
    const bool vector = f.quantity == Quantity::Accel || f.quantity == Quantity::AngularVelocity ||
                        f.quantity == Quantity::AngularAccel;
    if (vector) {
      const std::string a = rd.str(*t, where, "axis", "", true);
      if (a != "x" && a != "y" && a != "z")
        rd.fail(line_of(*t->get("axis")), where + "axis",
                "is \"" + a + "\"; allowed: \"x\" (forward), \"y\" (left), \"z\" (up) of the vehicle");
      f.axis = a[0] - 'x';
    } else if (t->get("axis")) {
      rd.fail(line_of(*t->get("axis")), where + "axis", std::string("not allowed for quantity ") + quantity_name(f.quantity));
    }
    const toml::node* col = t->get("column");
    if (!col) rd.fail(line_of(*t), where + "column", "missing (required): a header name, a 1-based index or a JSON key");
    if (col->is_integer()) {
      const std::int64_t k = col->as_integer()->get();
      if (m.format == GenericMapping::Format::Json)
        rd.fail(line_of(*col), where + "column", "is an index; JSON fields are named by key or /json/pointer");
      if (k < 1 || k > 1000) rd.fail(line_of(*col), where + "column", "is " + std::to_string(k) + "; a CSV index is 1 to 1000");
      f.index = int(k - 1);
      f.label = "column " + std::to_string(k);
    } else if (col->is_string()) {
      f.column = std::string(col->as_string()->get());
      if (f.column.empty()) rd.fail(line_of(*col), where + "column", "is empty");
      if (m.format == GenericMapping::Format::Csv && !m.header)
        rd.fail(line_of(*col), where + "column",
                "is the name \"" + f.column + "\" but [source] header = false: give the 1-based index");
      f.label = f.column;
    } else {
      rd.fail(line_of(*col), where + "column", "must be a string (name) or an integer (1-based index)");
    }
    f.unit = rd.str(*t, where, "unit", "", true);
    found = false;
    for (const Unit& u : kUnits)
      if (u.kind == unit_kind(f.quantity) && f.unit == u.name) {
        f.scale = u.scale;  // "g" is standard gravity, the unit's definition
        found = true;
      }
    if (!found)
      rd.fail(line_of(*t->get("unit")), where + "unit",
              "is \"" + f.unit + "\"; allowed for " + quantity_name(f.quantity) + ": " + units_of(f.quantity));
    if (const toml::node* s = t->get("sign")) {
      const auto v = s->value<double>();
      if (!v || (*v != 1.0 && *v != -1.0)) rd.fail(line_of(*s), where + "sign", "must be 1 or -1");
      f.sign = *v;
    }
    if (f.quantity == Quantity::Time && f.sign != 1.0) rd.fail(line_of(*t->get("sign")), where + "sign", "time cannot be negated");
    int& c = count[int(f.quantity)][vector ? f.axis : 0];
    if (++c > 1)
      rd.fail(line_of(*t), where + "quantity",
              std::string(quantity_name(f.quantity)) + (vector ? std::string(" ") + char('x' + f.axis) : "") +
                  " is mapped twice");
    m.fields.push_back(f);
  }
  for (int k = 0; k < 3; ++k)
    if (count[int(Quantity::Accel)][k] == 0)
      rd.fail(0, "[[field]]", std::string("accel ") + char('x' + k) + " is not mapped (accel x, y and z are required)");
  const int naa = count[int(Quantity::AngularAccel)][0] + count[int(Quantity::AngularAccel)][1] +
                  count[int(Quantity::AngularAccel)][2];
  if (naa != 0 && naa != 3) rd.fail(0, "[[field]]", "angular_accel: map all three axes or none (the daemon derives it)");
  return m;
}

GenericMapping load_generic_mapping(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "", "cannot open the mapping file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_generic_mapping(ss.str(), file.string());
}

// ---- decoding ----------------------------------------------------------------------------

GenericDecoder::GenericDecoder(GenericMapping mapping) : m_(std::move(mapping)) {
  csv_index_.assign(m_.fields.size(), -1);
  bool all_by_index = true;
  for (std::size_t i = 0; i < m_.fields.size(); ++i) {
    csv_index_[i] = m_.fields[i].index;
    all_by_index = all_by_index && m_.fields[i].index >= 0;
  }
  have_header_ = all_by_index;
}

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}
bool parse_number(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}
DecodeResult parse_error(const char* field, double v = 0.0) {
  DecodeResult r;
  r.status = DecodeStatus::Parse;
  r.field = field;
  r.value = v;
  return r;
}
}  // namespace

DecodeResult GenericDecoder::decode(std::string_view line, BridgeSample& out) {
  header_taken_ = skipped_ = false;
  const std::string_view t = trim(line);
  if (t.empty() || t.front() == '#') {
    skipped_ = true;
    return parse_error("(blank or comment line)");
  }
  double values[32];
  if (m_.fields.size() > 32) return parse_error("(too many fields)");
  DecodeResult r = m_.format == GenericMapping::Format::Csv ? decode_csv(line, values) : decode_json(line, values);
  if (!r.ok()) return r;
  return finish(values, out);
}

DecodeResult GenericDecoder::decode_csv(std::string_view line, double* values) {
  cells_.clear();
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == m_.delimiter) {
      cells_.push_back(trim(line.substr(start, i - start)));
      start = i + 1;
    }
  // A header line: every named field's column is among the cells.
  if (m_.header) {
    bool all_named = true, any_named = false;
    std::vector<int> idx(m_.fields.size(), -1);
    for (std::size_t f = 0; f < m_.fields.size(); ++f) {
      if (m_.fields[f].index >= 0) {
        idx[f] = m_.fields[f].index;
        continue;
      }
      any_named = true;
      for (std::size_t c = 0; c < cells_.size(); ++c)
        if (cells_[c] == m_.fields[f].column) idx[f] = int(c);
      all_named = all_named && idx[f] >= 0;
    }
    double first_as_number;  // a header's first named cell is not a number; a data line's is
    if (any_named && all_named && !parse_number(cells_[std::size_t(idx[0])], first_as_number)) {
      csv_index_ = idx;
      have_header_ = true;
      header_taken_ = true;
      return parse_error("header");
    }
  }
  if (!have_header_) {
    for (const FieldMap& f : m_.fields)
      if (f.index < 0) return parse_error(f.label.c_str());  // no header line yet names it
  }
  for (std::size_t f = 0; f < m_.fields.size(); ++f) {
    const int c = csv_index_[f];
    if (c < 0 || std::size_t(c) >= cells_.size()) return parse_error(m_.fields[f].label.c_str());
    if (!parse_number(cells_[std::size_t(c)], values[f])) return parse_error(m_.fields[f].label.c_str());
  }
  return {};
}

DecodeResult GenericDecoder::decode_json(std::string_view line, double* values) {
  const nlohmann::json j = nlohmann::json::parse(line.begin(), line.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return parse_error("(line: not a JSON object)");
  for (std::size_t f = 0; f < m_.fields.size(); ++f) {
    const FieldMap& fm = m_.fields[f];
    const nlohmann::json* v = nullptr;
    if (!fm.column.empty() && fm.column.front() == '/') {
      const nlohmann::json::json_pointer p(fm.column);  // checked at load? keep: invalid pointers fail here
      if (j.contains(p)) v = &j.at(p);
    } else {
      const auto it = j.find(fm.column);
      if (it != j.end()) v = &*it;
    }
    if (!v || !v->is_number()) return parse_error(fm.label.c_str());
    values[f] = v->get<double>();
  }
  return {};
}

DecodeResult GenericDecoder::finish(const double* values, BridgeSample& out) const {
  BridgeSample s;
  Vector3 acc = Vector3::Zero();
  s.has_angular_accel = false;
  for (std::size_t f = 0; f < m_.fields.size(); ++f) {
    const FieldMap& fm = m_.fields[f];
    const double raw = values[f];
    if (!std::isfinite(raw)) {
      DecodeResult r;
      r.status = DecodeStatus::NonFinite;
      r.field = fm.label.c_str();
      r.value = raw;
      return r;
    }
    const double v = fm.sign * fm.scale * raw + fm.offset;
    switch (fm.quantity) {
      case Quantity::Accel: acc[fm.axis] = v; break;
      case Quantity::AngularVelocity: s.w_V[fm.axis] = v; break;
      case Quantity::AngularAccel:
        s.dw_V[fm.axis] = v;
        s.has_angular_accel = true;
        break;
      case Quantity::Roll: s.roll = v; break;
      case Quantity::Pitch: s.pitch = v; break;
      case Quantity::Speed: s.speed = v; break;
      case Quantity::Time:
        s.source_time_us = std::int64_t(std::llround(v));
        s.has_source_time = true;
        break;
    }
  }
  s.f_V = m_.gravity_included ? acc : specific_force_from_acceleration(acc, s.roll, s.pitch, m_.gravity);
  out = s;
  return {};
}

LineDecoder generic_line_decoder(GenericMapping mapping) {
  auto dec = std::make_shared<GenericDecoder>(std::move(mapping));
  LineDecoder ld;
  ld.decode = [dec](std::string_view line, BridgeSample& s) { return dec->decode(line, s); };
  ld.header_taken = [dec] { return dec->header_taken(); };
  ld.skipped = [dec] { return dec->skipped(); };
  return ld;
}

}  // namespace motioncue::bridges
