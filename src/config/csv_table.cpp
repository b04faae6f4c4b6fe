#include "motioncue/config/csv_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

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
  if (end != s.c_str() + s.size() || errno == ERANGE) throw bad("is not a number");
  if (!std::isfinite(v)) throw bad("is not finite; expected a finite number");
  return v;
}

}  // namespace

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    out.push_back(trim(std::string_view(line).substr(start, c == std::string::npos ? std::string::npos : c - start)));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

CsvRowReader::CsvRowReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {
  // Header: the first non-blank line that is not a '#' comment.
  while (std::getline(in_, text_)) {
    ++line_;
    if (blank(text_) || text_[0] == '#') continue;
    header_ = split_csv_line(text_);
    break;
  }
  if (header_.empty()) throw ConfigError(source_, 0, "", "empty input: expected a header row of column names");
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i].empty()) throw ConfigError(source_, line_, "", "header column " + std::to_string(i + 1) + " has no name");
    for (std::size_t j = 0; j < i; ++j)
      if (header_[j] == header_[i]) throw ConfigError(source_, line_, header_[i], "column name appears twice in the header");
  }
}

int CsvRowReader::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return int(i);
  return -1;
}

int CsvRowReader::require(std::string_view name) const {
  const int c = find(name);
  if (c >= 0) return c;
  std::string have;
  for (const auto& h : header_) have += (have.empty() ? "" : ", ") + h;
  throw ConfigError(source_, 1, std::string(name), "missing column; the header has: " + have);
}

bool CsvRowReader::next_row(std::vector<std::string>& cells) {
  while (std::getline(in_, text_)) {
    ++line_;
    if (blank(text_) || text_[0] == '#') continue;
    cells = split_csv_line(text_);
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
