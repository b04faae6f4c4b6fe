#pragma once
/// \file
/// The replay's time series: one row per written engine tick, the same columns in every
/// format (timeseries.csv, timeseries.h5, the Python package's arrays). Each column's name
/// carries its unit (docs/replay.md); frames as in docs/notation.md. Offline: the writers
/// allocate and throw std::runtime_error on I/O errors.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "motioncue/engine/engine_output.hpp"

struct libdeflate_compressor;

namespace motioncue::report {

/// How a column is written as text: %.3f (time), an integer (codes, flags), or %.9g.
enum class ColumnKind : std::uint8_t { Time, Integer, Real };

struct TimeseriesColumn {
  std::string name;  ///< e.g. "leg1_force_N"
  std::string unit;  ///< SI or the suffix's unit: "s", "m", "m/s^2", "rad/s", "N", "mA", "bar"; "1" for codes and flags
  ColumnKind kind = ColumnKind::Real;
};

/// The columns, in order (89).
const std::vector<TimeseriesColumn>& timeseries_table();
/// Their names, in order.
const std::vector<std::string>& timeseries_columns();
/// The number of columns.
std::size_t timeseries_width();

/// One tick's row: `row` has timeseries_width() values, in column order. Integer columns
/// hold exact integers. No allocation.
void timeseries_row(const EngineOutput& o, double* row) noexcept;

/// The file formats of the time series (`motioncue replay --format`).
enum class TimeseriesFormat : std::uint8_t { Csv, Hdf5 };
/// "csv", "hdf5".
const char* to_string(TimeseriesFormat f) noexcept;
/// "timeseries.csv", "timeseries.h5".
const char* timeseries_file_name(TimeseriesFormat f) noexcept;

/// Writes rows to a file, streaming (constant memory). close() flushes and reports errors;
/// a writer destroyed without close() leaves an incomplete file (the replay removes it).
class TimeseriesWriter {
 public:
  virtual ~TimeseriesWriter() = default;
  virtual void write(const double* row) = 0;
  virtual void close() = 0;
};

/// timeseries.csv: a header line of the column names, then one line per row.
std::unique_ptr<TimeseriesWriter> make_csv_timeseries_writer(const std::filesystem::path& file);

/// timeseries.h5 (HDF5): one 1-D dataset per column at the file's root, named as the
/// column, with the attribute "units"; float64, or int64 for the integer columns;
/// chunked (`chunk_rows`) and compressed (shuffle + deflate; `deflate_level` 1: zlib_fast_planes,
/// 2..9: libdeflate at that level after stored planes, 0: none).
/// The root's attribute "columns" lists the names in order; `attributes` are added to the
/// root as strings (name, source, config, ...), and "tick_s" / "decimate" as numbers.
struct Hdf5Options {
  std::size_t chunk_rows = 8192;
  int deflate_level = 1;
  double tick_s = 0.001;
  int decimate = 1;
  std::map<std::string, std::string> attributes;
};
std::unique_ptr<TimeseriesWriter> make_hdf5_timeseries_writer(const std::filesystem::path& file,
                                                              const Hdf5Options& options);

/// How timeseries.h5 compresses a chunk at levels 2..9 (its own, outside HDF5's filter pipeline;
/// the result is what HDF5's shuffle + deflate filters read): the zlib stream of `planes` shuffled
/// byte planes of n bytes each (`in`, plane j at j·n). Leading planes with a byte entropy of at
/// least kStoredPlaneEntropy bits go in as stored deflate blocks, the rest is deflated with
/// `compressor` (libdeflate). Returns the stream's size, 0 when `cap` is too small or n or
/// `planes` is 0.
inline constexpr double kStoredPlaneEntropy = 7.5;
std::size_t zlib_with_stored_planes(libdeflate_compressor* compressor, const unsigned char* in, std::size_t n,
                                    int planes, unsigned char* out, std::size_t cap);

/// The level-1 form, what `--format hdf5` writes by default: each of the `planes` byte planes
/// as whichever is smaller of a stored block (copied) and a fixed-Huffman block of literals and
/// runs of equal bytes (matches at distance 1); no match search, no Huffman table built. One
/// zlib stream. Returns its size, 0 when `cap` is below zlib_fast_planes_bound(n, planes) or n
/// or `planes` is 0.
std::size_t zlib_fast_planes(const unsigned char* in, std::size_t n, int planes, unsigned char* out, std::size_t cap);
/// The room zlib_fast_planes needs (its worst case: every byte a 9-bit literal, or stored).
std::size_t zlib_fast_planes_bound(std::size_t n, int planes);

}  // namespace motioncue::report
