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

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r") == std::string::npos; }

double parse_number(const std::string& s, const std::string& source, int line, std::size_t row, const std::string& column) {
  const auto bad = [&](const std::string& why) {
    return ConfigError(source, line, column, "row " + std::to_string(row) + ": '" + s + "' " + why);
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

// A header's column by name (-1 if absent), and the same as an error listing the header:
// shared by the streaming reader and the table.
int column_index(const std::vector<std::string>& header, std::string_view name) noexcept {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return int(i);
  return -1;
}

int require_column(const std::vector<std::string>& header, const std::string& source, std::string_view name) {
  const int c = column_index(header, name);
  if (c >= 0) return c;
  std::string have;
  for (const auto& h : header) have += (have.empty() ? "" : ", ") + h;
  throw ConfigError(source, 1, std::string(name), "missing column; the header has: " + have);
}

}  // namespace

std::vector<std::string> split_csv_line(const std::string& line, const std::string& source, int lineno) {
  return split(line, source, lineno);
}

CsvRowReader::CsvRowReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {
  // Header: the first non-blank line that is not a '#' comment. A UTF-8 byte-order mark
  // (Excel's "CSV UTF-8") is skipped; UTF-16 is refused by name.
  while (std::getline(in_, text_)) {
    ++line_;
    if (line_ == 1 && text_.rfind("\xEF\xBB\xBF", 0) == 0) text_.erase(0, 3);
    if (line_ == 1 && (text_.rfind("\xFF\xFE", 0) == 0 || text_.rfind("\xFE\xFF", 0) == 0))
      throw ConfigError(source_, 1, "", "is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8 CSV");
    if (blank(text_) || text_[0] == '#') continue;
    header_ = split(text_, source_, line_);
    break;
  }
  if (header_.empty()) throw ConfigError(source_, 0, "", "empty input: expected a header row of column names");
  // Linear in the header's length (a header of 10^6 columns took 40 min pairwise).
  std::unordered_set<std::string_view> seen;
  seen.reserve(header_.size());
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i].empty()) throw ConfigError(source_, line_, "", "header column " + std::to_string(i + 1) + " has no name");
    if (!seen.insert(header_[i]).second)
      throw ConfigError(source_, line_, header_[i], "column name appears twice in the header");
  }
}

int CsvRowReader::find(std::string_view name) const noexcept {
  return column_index(header_, name);
}

int CsvRowReader::require(std::string_view name) const {
  return require_column(header_, source_, name);
}

bool CsvRowReader::next_row(std::vector<std::string>& cells) {
  while (std::getline(in_, text_)) {
    ++line_;
    if (blank(text_) || text_[0] == '#') continue;
    cells = split(text_, source_, line_);
    ++rows_;
    if (cells.size() != header_.size())
      throw ConfigError(source_, line_, "",
                        "row " + std::to_string(rows_) + " has " + std::to_string(cells.size()) +
                            " cells; the header has " + std::to_string(header_.size()) +
                            (in_.eof() ? " (the file ends inside this row: truncated?)" : ""));
    return true;
  }
  if (in_.bad()) throw ConfigError(source_, line_, "", "read error after this line");
  return false;
}

double CsvRowReader::number(const std::vector<std::string>& cells, int column) const {
  return parse_number(cells[std::size_t(column)], source_, line_, rows_, header_[std::size_t(column)]);
}

CsvTable CsvTable::read(std::istream& in, std::string source) {
  CsvTable t;
  CsvRowReader r(in, std::move(source));
  t.source_ = r.source();
  t.header_ = r.header();
  for (std::vector<std::string> cells; r.next_row(cells);) {
    for (auto& c : cells) t.cells_.push_back(std::move(c));
    t.line_.push_back(r.line());
  }
  return t;
}

int CsvTable::find(std::string_view name) const noexcept {
  return column_index(header_, name);
}

int CsvTable::require(std::string_view name) const {
  return require_column(header_, source_, name);
}

std::string_view CsvTable::cell(std::size_t row, int column) const {
  return cells_[row * header_.size() + std::size_t(column)];
}

double CsvTable::number(std::size_t row, int column) const {
  return parse_number(cells_[row * header_.size() + std::size_t(column)], source_, line_[row], row + 1,
                      header_[std::size_t(column)]);
}

std::vector<double> CsvTable::numbers(std::string_view name) const {
  const int c = require(name);
  std::vector<double> v(rows());
  for (std::size_t r = 0; r < rows(); ++r) v[r] = number(r, c);
  return v;
}

}  // namespace motioncue
