#include "toml_reader.hpp"

#include "motioncue/config/parse_count.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <toml++/toml.h>

namespace motioncue::io {
namespace {

const toml::table* tbl(const void* p) { return static_cast<const toml::table*>(p); }
const toml::node* nod(const void* p) { return static_cast<const toml::node*>(p); }

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

std::string show(const toml::node& n) {
  std::ostringstream os;
  if (auto s = n.as_string()) return "\"" + s->get() + "\"";
  n.visit([&](auto&& v) { os << v; });
  std::string t = os.str();
  for (auto& c : t)
    if (c == '\n') c = ' ';
  if (t.size() > 60) t = t.substr(0, 57) + "...";
  return t;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string join(std::initializer_list<std::string_view> l) {
  std::string s;
  for (auto k : l) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

std::string unit_hint(std::string_view key, std::string_view suggestion) {
  // Same stem, different unit suffix: say which unit the format takes.
  const auto stem = [](std::string_view k) {
    const auto p = k.rfind('_');
    return p == std::string_view::npos ? k : k.substr(0, p);
  };
  if (!suggestion.empty() && stem(key) == stem(suggestion) && key != suggestion)
    return " (the unit is part of the key: this format takes '" + std::string(suggestion) + "')";
  if (!suggestion.empty()) return "; did you mean '" + std::string(suggestion) + "'?";
  return "";
}

// toml++ 3.3.0 (Debian 12) reaches TOML_UNREACHABLE -- __builtin_unreachable(), undefined
// behaviour -- in is_non_ascii_horizontal_whitespace() for most code points in U+00A1-U+0499,
// U+1486-U+187F and U+1C8E-U+2087 (°, ², µ, é, –, ’, …) wherever it asks whether a
// character is whitespace: after a bare key (`x° = 1`), after a value, and after a
// line-ending backslash in a multi-line basic string (marzer/tomlplusplus#190, fixed in 3.4).
// TOML 1.0 allows non-ASCII only inside strings and comments, so before toml++ sees a file
// this refuses every non-ASCII byte outside them, and one right after a backslash and
// whitespace inside a basic string (never valid there). Comments and string contents stay
// free to use any UTF-8. Returns the 1-based line and column of the first such byte, or 0.
std::pair<int, int> toml_unsafe_non_ascii(std::string_view d) {
  enum { Normal, Comment, Basic, MlBasic, Literal, MlLiteral } st = Normal;
  int line = 1;
  std::size_t line_start = 0;
  const auto at = [&](std::size_t i) { return std::pair<int, int>(line, int(i - line_start) + 1); };
  const auto quotes = [&](std::size_t i, char q) {
    std::size_t n = 0;
    while (i + n < d.size() && d[i + n] == q) ++n;
    return n;
  };
  const std::size_t bom = d.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // toml++ skips a UTF-8 byte-order mark
  for (std::size_t i = bom; i < d.size(); ++i) {
    const char c = d[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      if (st == Comment || st == Basic || st == Literal) st = Normal;  // (an open one-line string: toml++'s error)
      continue;
    }
    switch (st) {
      case Normal:
        if (static_cast<unsigned char>(c) >= 0x80) return at(i);
        if (c == '#') {
          st = Comment;
        } else if (c == '"' || c == '\'') {
          const std::size_t n = quotes(i, c);
          if (n >= 3) {
            st = c == '"' ? MlBasic : MlLiteral;
            i += 2;
          } else if (n == 2) {
            ++i;  // an empty string
          } else {
            st = c == '"' ? Basic : Literal;
          }
        }
        break;
      case Comment: break;
      case Literal:
        if (c == '\'') st = Normal;
        break;
      case MlLiteral:
      case MlBasic: {
        const char q = st == MlBasic ? '"' : '\'';
        if (st == MlBasic && c == '\\') goto escape;
        if (c == q) {
          const std::size_t n = quotes(i, q);
          if (n >= 3) {  // the closing delimiter, after up to two quotes of the content
            st = Normal;
            i += n - 1;
          }
        }
        break;
      }
      case Basic:
        if (c == '"') st = Normal;
        if (c == '\\') goto escape;
        break;
    }
    continue;
  escape:
    // After a backslash: an escaped character (one byte; \uXXXX are ASCII), or whitespace
    // up to a line end (line-ending backslash): what follows the whitespace must be ASCII.
    if (i + 1 < d.size() && (d[i + 1] == ' ' || d[i + 1] == '\t' || d[i + 1] == '\r' || d[i + 1] == '\n')) {
      std::size_t j = i + 1;
      while (j < d.size() && (d[j] == ' ' || d[j] == '\t' || d[j] == '\r' || d[j] == '\n')) {
        if (d[j] == '\n') {
          ++line;
          line_start = j + 1;
        }
        ++j;
      }
      if (j < d.size() && static_cast<unsigned char>(d[j]) >= 0x80) return at(j);
      i = j - 1;
    } else {
      if (i + 1 < d.size() && static_cast<unsigned char>(d[i + 1]) >= 0x80) return at(i + 1);  // never an escape
      ++i;
    }
  }
  return {0, 0};
}

}  // namespace

std::string closest(std::string_view key, std::initializer_list<std::string_view> allowed) {
  std::string best;
  std::size_t bd = std::max<std::size_t>(3, key.size() / 3) + 1;
  for (auto a : allowed) {
    const std::size_t d = edit_distance(key, a);
    if (d < bd) {
      bd = d;
      best = std::string(a);
    }
  }
  return best;
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = lo > -1e299, has_hi = hi < 1e299;
  if (has_lo && !has_hi) return std::string(lo_open ? "> " : ">= ") + num(lo);
  if (!has_lo && has_hi) return std::string(hi_open ? "< " : "<= ") + num(hi);
  if (has_lo && has_hi)
    return std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  return "a finite number";
}

// ---- TomlFile --------------------------------------------------------------------

struct TomlFile::Impl {
  toml::table root;
  struct Binding {
    std::string field, table, key;
  };
  std::vector<Binding> bindings;
};

namespace {
std::mutex parse_mutex;
// Parses per file (the tests' check that each file is read once per load). A long-lived
// process loading ever new files (a sweep's worker: new temporary paths every task) would
// grow it without end: past kMaxCountedFiles distinct files it starts again.
constexpr std::size_t kMaxCountedFiles = 4096;
long parse_total = 0;
std::map<std::string, long>& parse_counts() {
  static std::map<std::string, long> counts;
  return counts;
}
}  // namespace

std::string without_unit(const std::string& key) {
  // Longest first: "_Lpm_per_bar" before "_bar", "_mps2" before "_mps" before "_m".
  static const char* const kUnits[] = {"_Lpm_per_bar", "_mA_per_mm_s", "_mA_s_per_mm", "_Nms_per_rad", "_mA_per_mm",
                                       "_Ns_per_m",    "_N_per_m",     "_radps2",      "_radps",       "_degps",
                                       "_mps2",        "_kgm2",        "_mps",         "_cm2",         "_bar",
                                       "_Lpm",         "_deg",         "_rad",         "_mA",          "_kg",
                                       "_kW",          "_Hz",          "_ms",          "_us",          "_L",
                                       "_m",           "_s",           "_N"};
  for (const char* u : kUnits) {
    const std::size_t n = std::char_traits<char>::length(u);
    if (key.size() > n && key.compare(key.size() - n, n, u) == 0) return key.substr(0, key.size() - n);
  }
  return key;
}

long TomlFile::parse_count() {
  std::lock_guard<std::mutex> g(parse_mutex);
  return parse_total;
}

long TomlFile::parse_count(const std::filesystem::path& path) {
  std::lock_guard<std::mutex> g(parse_mutex);
  const auto it = parse_counts().find(std::filesystem::absolute(path).lexically_normal().string());
  return it == parse_counts().end() ? 0 : it->second;
}

void TomlFile::bind(std::string field, std::string table, std::string key) const {
  impl_->bindings.push_back({std::move(field), std::move(table), std::move(key)});
}

void TomlFile::fail_field(const ParamError& e) const {
  for (auto it = impl_->bindings.rbegin(); it != impl_->bindings.rend(); ++it)
    if (it->field == e.field)
      fail(line_of(it->table, it->key), it->table.empty() ? it->key : "[" + it->table + "] " + it->key, e.message);
  fail(0, e.field, e.message);
}

TomlFile::TomlFile(const std::filesystem::path& path) : path_(path.string()), impl_(new Impl) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    delete impl_;
    throw ConfigError(path_, 0, "", "no such file (or not a regular file)");
  }
  {
    std::lock_guard<std::mutex> g(parse_mutex);
    const std::string key = std::filesystem::absolute(path).lexically_normal().string();
    auto& counts = parse_counts();
    if (counts.size() >= kMaxCountedFiles && counts.find(key) == counts.end()) counts.clear();
    ++counts[key];
    ++parse_total;
  }
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      delete impl_;
      throw ConfigError(path_, 0, "", "cannot open the file");
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  if (const auto [line, column] = toml_unsafe_non_ascii(text); line > 0) {
    delete impl_;
    throw ConfigError(path_, line, "",
                      "TOML syntax error: a non-ASCII character at column " + std::to_string(column) +
                          " outside a string or a comment (bare keys are A-Z a-z 0-9 _ -; quote a key such as \"x°\")");
  }
  try {
    impl_->root = toml::parse(text, path_);
  } catch (const toml::parse_error& e) {
    const int line = int(e.source().begin.line);
    const std::string what(e.description());
    delete impl_;
    throw ConfigError(path_, line, "", "TOML syntax error: " + what);
  }
}

TomlFile::~TomlFile() { delete impl_; }

void TomlFile::fail(int line, const std::string& key, const std::string& message) const {
  throw ConfigError(path_, line, key, message);
}

void TomlFile::allow_tables(std::initializer_list<std::string_view> allowed) const {
  for (const auto& [k, v] : impl_->root) {
    if (!v.is_table()) continue;  // top-level keys are checked by root()
    const std::string_view key = k.str();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      const std::string sug = closest(key, allowed);
      fail(int(v.source().begin.line), "[" + std::string(key) + "]",
           "unknown table" + (sug.empty() ? std::string() : "; did you mean [" + sug + "]?") +
               " Allowed tables: " + join(allowed));
    }
  }
}

int TomlFile::line_of(std::string_view table, std::string_view key) const {
  const toml::node* t = impl_->root.at_path(table).node();
  if (!t || !t->is_table()) return 0;
  if (const toml::node* n = t->as_table()->get(key)) return int(n->source().begin.line);
  return int(t->source().begin.line);
}

TomlSection TomlFile::section(std::string_view name, std::initializer_list<std::string_view> keys,
                              bool required) const {
  // Dotted names reach nested tables: "translational.x" is [translational.x].
  const toml::node* n = nullptr;
  {
    const toml::table* t = &impl_->root;
    std::string_view rest = name;
    while (t) {
      const auto dot = rest.find('.');
      n = t->get(rest.substr(0, dot));
      if (dot == std::string_view::npos || !n) break;
      rest = rest.substr(dot + 1);
      t = n->as_table();
      if (!t) n = nullptr;
    }
  }
  if (!n) {
    if (required) fail(0, "[" + std::string(name) + "]", "missing table; it must be present");
    return TomlSection(this, std::string(name), nullptr);
  }
  if (!n->is_table())
    fail(int(n->source().begin.line), std::string(name), "must be a table, found " + type_name(*n));
  const toml::table* t = n->as_table();
  for (const auto& [k, v] : *t) {
    const std::string_view key = k.str();
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      const std::string sug = closest(key, keys);
      fail(int(v.source().begin.line), "[" + std::string(name) + "] " + std::string(key),
           "unknown key" + unit_hint(key, sug) + ". Allowed keys: " + join(keys));
    }
  }
  return TomlSection(this, std::string(name), t);
}

TomlSection TomlFile::root(std::initializer_list<std::string_view> keys) const {
  for (const auto& [k, v] : impl_->root) {
    if (v.is_table()) continue;
    const std::string_view key = k.str();
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      const std::string sug = closest(key, keys);
      fail(int(v.source().begin.line), std::string(key),
           "unknown key" + unit_hint(key, sug) + ". Allowed top-level keys: " + join(keys));
    }
  }
  return TomlSection(this, "", &impl_->root);
}

// ---- TomlSection -----------------------------------------------------------------

std::string TomlSection::dotted(std::string_view key) const {
  return name_.empty() ? std::string(key) : "[" + name_ + "] " + std::string(key);
}

int TomlSection::line_of(std::string_view key) const {
  if (!table_) return 0;
  if (const toml::node* n = tbl(table_)->get(key)) return int(n->source().begin.line);
  return int(tbl(table_)->source().begin.line);
}

void TomlSection::fail(std::string_view key, const std::string& message) const {
  file_->fail(line_of(key), dotted(key), message);
}

bool TomlSection::has(std::string_view key) const { return table_ && tbl(table_)->get(key); }

const void* TomlSection::get(std::string_view key, bool required) const {
  const std::string k(key);
  if (!pending_field_.empty()) {
    file_->bind(pending_field_, name_, k);
    pending_field_.clear();
  } else {
    // A key is its field's name plus its unit: "[limits] leg_length_min_m" is the field
    // "limits.leg_length_min" (or "leg_length_min" for a stage whose fields have no prefix).
    const std::string field = without_unit(k);
    file_->bind(field, name_, k);
    if (!name_.empty()) file_->bind(name_ + "." + field, name_, k);
    if (!name_.empty()) file_->bind(name_ + "." + k, name_, k);
  }
  const toml::node* n = table_ ? tbl(table_)->get(key) : nullptr;
  if (!n && required) fail(key, "missing key; it must be present");
  return n;
}

namespace {
bool as_double(const toml::node& n, double& out) {
  if (auto i = n.as_integer()) {
    out = double(i->get());
    return true;
  }
  if (auto f = n.as_floating_point()) {
    out = f->get();
    return true;
  }
  return false;
}
}  // namespace

std::optional<double> TomlSection::optional_number(std::string_view key, Range r) const {
  const toml::node* n = nod(get(key, false));
  if (!n) return std::nullopt;
  double v = 0.0;
  if (!as_double(*n, v)) fail(key, "is " + type_name(*n) + " (" + show(*n) + "); must be a number " + r.describe());
  if (!r.contains(v)) fail(key, "is " + num(v) + "; must be " + r.describe());
  return v;
}

double TomlSection::number(std::string_view key, Range r) const {
  get(key, true);
  return *optional_number(key, r);
}

std::optional<int> TomlSection::optional_integer(std::string_view key, long lo, long hi) const {
  const toml::node* n = nod(get(key, false));
  if (!n) return std::nullopt;
  auto i = n->as_integer();
  if (!i) fail(key, "is " + type_name(*n) + " (" + show(*n) + "); must be an integer in [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
  if (i->get() < lo || i->get() > hi)
    fail(key, "is " + std::to_string(i->get()) + "; must be an integer in [" + std::to_string(lo) +
                  ", " + std::to_string(hi) + "]");
  return int(i->get());
}

int TomlSection::integer(std::string_view key, long lo, long hi) const {
  get(key, true);
  return *optional_integer(key, lo, hi);
}

std::optional<bool> TomlSection::optional_boolean(std::string_view key) const {
  const toml::node* n = nod(get(key, false));
  if (!n) return std::nullopt;
  auto b = n->as_boolean();
  if (!b) fail(key, "is " + type_name(*n) + " (" + show(*n) + "); must be true or false");
  return b->get();
}

bool TomlSection::boolean(std::string_view key) const {
  get(key, true);
  return *optional_boolean(key);
}

std::optional<std::string> TomlSection::optional_string(std::string_view key) const {
  const toml::node* n = nod(get(key, false));
  if (!n) return std::nullopt;
  auto s = n->as_string();
  if (!s) fail(key, "is " + type_name(*n) + " (" + show(*n) + "); must be a string");
  return s->get();
}

std::string TomlSection::string(std::string_view key) const {
  get(key, true);
  return *optional_string(key);
}

std::optional<std::string> TomlSection::optional_choice(
    std::string_view key, std::initializer_list<std::string_view> allowed) const {
  auto s = optional_string(key);
  if (!s) return s;
  if (std::find(allowed.begin(), allowed.end(), std::string_view(*s)) == allowed.end())
    fail(key, "is \"" + *s + "\"; must be one of: " + join(allowed));
  return s;
}

std::string TomlSection::choice(std::string_view key, std::initializer_list<std::string_view> allowed) const {
  get(key, true);
  return *optional_choice(key, allowed);
}

std::vector<double> TomlSection::numbers(std::string_view key, std::size_t min_count, Range r) const {
  const toml::node* n = nod(get(key, true));
  auto arr = n->as_array();
  if (!arr) fail(key, "is " + type_name(*n) + " (" + show(*n) + "); must be an array of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    double v = 0.0;
    const toml::node& e = *arr->get(i);
    if (!as_double(e, v))
      fail(key, "element " + std::to_string(i + 1) + " is " + type_name(e) + " (" + show(e) + "); must be a number");
    if (!r.contains(v))
      fail(key, "element " + std::to_string(i + 1) + " is " + num(v) + "; must be " + r.describe());
    out.push_back(v);
  }
  if (out.size() < min_count)
    fail(key, "has " + std::to_string(out.size()) + " elements; needs at least " + std::to_string(min_count));
  return out;
}

std::optional<std::vector<std::string>> TomlSection::optional_strings(std::string_view key) const {
  const toml::node* n = nod(get(key, false));
  if (!n) return std::nullopt;
  auto arr = n->as_array();
  if (!arr) fail(key, "is " + type_name(*n) + " (" + show(*n) + "); must be an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = *arr->get(i);
    auto str = e.as_string();
    if (!str) fail(key, "element " + std::to_string(i + 1) + " is " + type_name(e) + " (" + show(e) + "); must be a string");
    out.push_back(str->get());
  }
  return out;
}

std::optional<std::vector<std::int64_t>> TomlSection::optional_integers(std::string_view key, std::int64_t lo,
                                                                       std::int64_t hi) const {
  const toml::node* n = nod(get(key, false));
  if (!n) return std::nullopt;
  auto arr = n->as_array();
  if (!arr) fail(key, "is " + type_name(*n) + " (" + show(*n) + "); must be an array of integers");
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = *arr->get(i);
    auto v = e.as_integer();
    if (!v) fail(key, "element " + std::to_string(i + 1) + " is " + type_name(e) + " (" + show(e) + "); must be an integer");
    if (v->get() < lo || v->get() > hi)
      fail(key, "element " + std::to_string(i + 1) + " is " + std::to_string(v->get()) + "; must be in [" +
                    std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out.push_back(v->get());
  }
  return out;
}

std::vector<double> TomlSection::pairs(std::string_view key) const {
  const toml::node* n = nod(get(key, true));
  auto arr = n->as_array();
  if (!arr || arr->empty()) fail(key, "is " + show(*n) + "; must be an array of [time_s, value] pairs");
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto p = arr->get(i)->as_array();
    double a = 0.0, b = 0.0;
    if (!p || p->size() != 2 || !as_double(*p->get(0), a) || !as_double(*p->get(1), b) || !std::isfinite(a) ||
        !std::isfinite(b))
      fail(key, "point " + std::to_string(i + 1) + " is " + show(*arr->get(i)) + "; must be [time_s, value]");
    out.push_back(a);
    out.push_back(b);
  }
  return out;
}

namespace {
bool read_vec3(const toml::node& n, Vector3& v) {
  auto a = n.as_array();
  if (!a || a->size() != 3) return false;
  for (std::size_t i = 0; i < 3; ++i)
    if (!as_double(*a->get(i), v[Eigen::Index(i)])) return false;
  return true;
}
}  // namespace

std::optional<Vector3> TomlSection::optional_vec3(std::string_view key, Range r) const {
  const toml::node* n = nod(get(key, false));
  if (!n) return std::nullopt;
  Vector3 v;
  if (!read_vec3(*n, v)) fail(key, "is " + show(*n) + "; must be an array of three numbers [x, y, z]");
  for (int i = 0; i < 3; ++i)
    if (!r.contains(v[i]))
      fail(key, "element " + std::to_string(i + 1) + " is " + num(v[i]) + "; must be " + r.describe());
  return v;
}

Vector3 TomlSection::vec3(std::string_view key, Range r) const {
  get(key, true);
  return *optional_vec3(key, r);
}

std::optional<LegPoints> TomlSection::optional_points6(std::string_view key) const {
  const toml::node* n = nod(get(key, false));
  if (!n) return std::nullopt;
  auto a = n->as_array();
  if (!a || a->size() != kLegs)
    fail(key, "is " + show(*n) + "; must be an array of six [x, y, z] points, one per leg in leg order" +
                  (a ? " (found " + std::to_string(a->size()) + ")" : std::string()));
  LegPoints pts;
  for (std::size_t i = 0; i < kLegs; ++i) {
    const toml::node& e = *a->get(i);
    if (!read_vec3(e, pts[i]))
      fail(key, "point " + std::to_string(i + 1) + " is " + show(e) + "; must be [x, y, z] in metres");
    if (!pts[i].allFinite()) fail(key, "point " + std::to_string(i + 1) + " is not finite");
  }
  return pts;
}

LegPoints TomlSection::points6(std::string_view key) const {
  get(key, true);
  return *optional_points6(key);
}

Matrix3 TomlSection::mat3(std::string_view key) const {
  const toml::node* n = nod(get(key, true));
  auto a = n->as_array();
  Matrix3 m;
  bool ok = a && a->size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    Vector3 row;
    ok = read_vec3(*a->get(i), row);
    if (ok) m.row(Eigen::Index(i)) = row.transpose();
  }
  if (!ok) fail(key, "is " + show(*n) + "; must be a 3×3 array [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]]");
  if (!m.allFinite()) fail(key, "is not finite");
  return m;
}

}  // namespace motioncue::io

namespace motioncue {
long toml_parse_count(const std::filesystem::path& file) { return io::TomlFile::parse_count(file); }
}  // namespace motioncue
