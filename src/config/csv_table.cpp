#include "motioncue/config/csv_table.hpp"

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <unordered_set>

namespace motioncue {
namespace {

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

// One line into cells, RFC 4180 within the line: a cell may be quoted ("a,b"; "" is a
// quote inside it), spaces and tabs around a cell are trimmed, the '\r' of a CRLF line end
// is dropped. A quoted cell must end on its line.
std::vector<std::string> split(std::string_view line, const std::string& source, int lineno) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::vector<std::string> out;
  std::size_t i = 0;
  for (;;) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < line.size() && line[i] == '"') {
      const std::size_t open = i++;
      std::string cell;
      for (;;) {
        if (i >= line.size())
          throw ConfigError(source, lineno, "",
                            "column " + std::to_string(out.size() + 1) + ": the quote opened at character " +
                                std::to_string(open + 1) + " is not closed on this line (a cell cannot span lines)");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        cell += line[i++];
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',')
        throw ConfigError(source, lineno, "",
                          "column " + std::to_string(out.size() + 1) + ": text after the closing quote at character " +
                              std::to_string(i + 1) + " (a quote inside a quoted cell is written \"\")");
      out.push_back(std::move(cell));
    } else {
      const std::size_t c = line.find(',', i);
      out.push_back(trim(line.substr(i, c == std::string_view::npos ? std::string_view::npos : c - i)));
      i = c == std::string_view::npos ? line.size() : c;
    }
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return out;
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r") == std::string::npos; }

}  // namespace

CsvTable CsvTable::read(std::istream& in, std::string source) {
  CsvTable t;
  t.source_ = std::move(source);
  std::string line;
  int lineno = 0;
  // Header: the first non-blank line that is not a '#' comment. A UTF-8 byte-order mark
  // (Excel's "CSV UTF-8") is skipped; UTF-16 is refused by name.
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (lineno == 1 && (line.rfind("\xFF\xFE", 0) == 0 || line.rfind("\xFE\xFF", 0) == 0))
      throw ConfigError(t.source_, 1, "", "is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8 CSV");
    if (blank(line) || line[0] == '#') continue;
    t.header_ = split(line, t.source_, lineno);
    break;
  }
  if (t.header_.empty())
    throw ConfigError(t.source_, 0, "", "empty input: expected a header row of column names");
  // Linear in the header's length (a header of 10^6 columns took 40 min pairwise).
  std::unordered_set<std::string_view> seen;
  seen.reserve(t.header_.size());
  for (std::size_t i = 0; i < t.header_.size(); ++i) {
    if (t.header_[i].empty())
      throw ConfigError(t.source_, lineno, "", "header column " + std::to_string(i + 1) + " has no name");
    if (!seen.insert(t.header_[i]).second)
      throw ConfigError(t.source_, lineno, t.header_[i], "column name appears twice in the header");
  }
  while (std::getline(in, line)) {
    ++lineno;
    if (blank(line) || line[0] == '#') continue;
    auto cells = split(line, t.source_, lineno);
    if (cells.size() != t.header_.size())
      throw ConfigError(t.source_, lineno, "",
                        "row " + std::to_string(t.line_.size() + 1) + " has " + std::to_string(cells.size()) +
                            " cells; the header has " + std::to_string(t.header_.size()));
    for (auto& c : cells) t.cells_.push_back(std::move(c));
    t.line_.push_back(lineno);
  }
  return t;
}

int CsvTable::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return int(i);
  return -1;
}

int CsvTable::require(std::string_view name) const {
  const int c = find(name);
  if (c >= 0) return c;
  std::string have;
  for (const auto& h : header_) have += (have.empty() ? "" : ", ") + h;
  throw ConfigError(source_, 1, std::string(name), "missing column; the header has: " + have);
}

std::string_view CsvTable::cell(std::size_t row, int column) const {
  return cells_[row * header_.size() + std::size_t(column)];
}

double CsvTable::number(std::size_t row, int column) const {
  const std::string& s = cells_[row * header_.size() + std::size_t(column)];
  const auto bad = [&](const std::string& why) {
    return ConfigError(source_, line_[row], header_[std::size_t(column)],
                       "row " + std::to_string(row + 1) + ": '" + s + "' " + why);
  };
  if (s.empty()) throw bad("is empty; expected a number");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) throw bad("is not a number");
  // ERANGE: an overflow (±HUGE_VAL) is refused; an underflow (a subnormal such as 1e-310, or
  // below the smallest one: 0) is the nearest double, as any other rounding.
  if (errno == ERANGE && std::abs(v) > DBL_MIN) throw bad("is out of the range of a double (|x| < 1.8e308)");
  if (!std::isfinite(v)) throw bad("is not finite; expected a finite number");
  return v;
}

std::vector<double> CsvTable::numbers(std::string_view name) const {
  const int c = require(name);
  std::vector<double> v(rows());
  for (std::size_t r = 0; r < rows(); ++r) v[r] = number(r, c);
  return v;
}

}  // namespace motioncue
