#pragma once
/// \file
/// A CSV table with a header row: columns by name in any order, extra columns ignored,
/// every numeric cell checked. Errors are ConfigError naming the source, the line, the
/// column and the bad cell. Accepts what spreadsheets write: a UTF-8 byte-order mark
/// (Excel's "CSV UTF-8"), CRLF line ends and RFC 4180 quoted cells ("a,b"; "" inside is a
/// quote) within a line. Configuration-time / offline only.

#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "motioncue/param_error.hpp"

namespace motioncue {

class CsvTable {
 public:
  /// Reads the whole stream. `source` names it in messages (a path or "stdin").
  /// Throws ConfigError on an empty input, a blank or duplicate header, or a row whose
  /// number of cells differs from the header's.
  static CsvTable read(std::istream& in, std::string source);

  std::size_t rows() const noexcept { return line_.size(); }
  const std::vector<std::string>& header() const noexcept { return header_; }
  const std::string& source() const noexcept { return source_; }
  /// Index of `name`, or -1.
  int find(std::string_view name) const noexcept;
  /// Index of `name`; throws ConfigError listing the columns present if it is missing.
  int require(std::string_view name) const;
  /// Cell as a finite number; throws ConfigError naming row, line and column otherwise.
  double number(std::size_t row, int column) const;
  /// Raw cell text.
  std::string_view cell(std::size_t row, int column) const;
  /// 1-based line of a data row in the source.
  int line_of(std::size_t row) const noexcept { return line_[row]; }
  /// The whole column as finite numbers.
  std::vector<double> numbers(std::string_view name) const;

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::string> cells_;  // row-major, rows() × header_.size()
  std::vector<int> line_;
};

}  // namespace motioncue
