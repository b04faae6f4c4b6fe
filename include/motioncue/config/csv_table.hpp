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

/// A CSV stream read row by row in constant memory: the header, then one row per
/// next_row(). Blank lines and '#' comments are skipped; every row must have the header's
/// number of cells (a truncated last line is an error naming its line).
class CsvRowReader {
 public:
  /// Reads the header from `in` (which must outlive the reader). Throws ConfigError on an
  /// empty input, a blank or duplicate column name.
  CsvRowReader(std::istream& in, std::string source);
  const std::vector<std::string>& header() const noexcept { return header_; }
  const std::string& source() const noexcept { return source_; }
  int find(std::string_view name) const noexcept;
  /// Throws ConfigError listing the columns present if `name` is missing.
  int require(std::string_view name) const;
  /// The next data row's cells (trimmed); false at the end of the input.
  bool next_row(std::vector<std::string>& cells);
  /// 1-based line of the row last read; data rows read so far.
  int line() const noexcept { return line_; }
  std::size_t rows() const noexcept { return rows_; }
  /// A cell of the row last read as a finite number; throws ConfigError naming the row,
  /// line and column otherwise.
  double number(const std::vector<std::string>& cells, int column) const;

 private:
  std::istream& in_;
  std::string source_;
  std::vector<std::string> header_;
  std::string text_;
  int line_ = 0;
  std::size_t rows_ = 0;
};

/// Splits one CSV line into trimmed cells.
/// Splits one CSV line into cells as the readers do (quotes, trimming, CRLF); a malformed
/// quote is a ConfigError naming `source` and `lineno`.
std::vector<std::string> split_csv_line(const std::string& line, const std::string& source = "", int lineno = 0);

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
