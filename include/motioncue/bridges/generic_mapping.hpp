#pragma once
/// \file
/// The generic bridge: CSV or JSON lines (over UDP or stdin) converted by a TOML mapping, so
/// that a source with no bridge of its own needs only a mapping file (docs/integrations.md,
/// "Generic"; shipped: config/bridges/*.toml). Each `[[field]]` of the mapping maps one
/// source column to one quantity of {V} (x forward, y left, z up):
///
///     [source]
///     format = "csv"            # "csv" or "json" (one object per line)
///     delimiter = ","           # csv
///     header = true             # csv: a line naming the columns comes first
///     gravity_included = true   # true: the accelerations are specific force (an accelerometer)
///     [[field]]
///     quantity = "accel"        # accel, angular_velocity, angular_accel, roll, pitch, speed, time
///     axis = "x"                # accel and angular_*: the vehicle axis it feeds
///     column = "acc_long_g"     # csv: header name or 1-based index; json: key or /json/pointer
///     unit = "g"                # see kUnits in generic_mapping.cpp (m/s^2, g, deg/s, km/h, ms …)
///     sign = 1                  # 1 or -1 (source axis opposite to the vehicle's)
///
/// Value = sign × scale(unit) × column. With `gravity_included = false` the accelerations are
/// the CG's (gravity excluded) and the specific force is f_V = a_V − g_V(roll, pitch).

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "motioncue/bridges/bridge_runner.hpp"
#include "motioncue/bridges/bridge_sample.hpp"

namespace motioncue::bridges {

enum class Quantity : std::uint8_t { Accel, AngularVelocity, AngularAccel, Roll, Pitch, Speed, Time };

/// One `[[field]]`: where the value is, its scale to SI and its sign.
struct FieldMap {
  Quantity quantity = Quantity::Accel;
  int axis = 0;             ///< 0, 1, 2 = x, y, z of {V}
  std::string column;       ///< the header name or JSON key/pointer ("" when by index)
  int index = -1;           ///< 0-based CSV index (-1: by name)
  double scale = 1.0;       ///< SI per source unit (time: µs per unit)
  double offset = 0.0;      ///< added after scaling (none of the shipped units has one)
  double sign = 1.0;
  std::string unit;
  std::string label;        ///< the name in messages: the column ("acc_x_g") or "column 3"
};

struct GenericMapping {
  enum class Format { Csv, Json } format = Format::Csv;
  char delimiter = ',';
  bool header = true;
  bool gravity_included = true;
  /// m/s², the gravity of gravity_included = false (f = a − g_V); [source] gravity_mps2, else
  /// the daemon's (the bridge sets it). The unit "g" is always standard gravity, 9.80665 m/s².
  double gravity = 9.80665;
  bool gravity_set = false;
  std::vector<FieldMap> fields;
  std::string file;          ///< where it was read from (messages)
};

/// Reads and checks a mapping file. Throws ConfigError naming file, line, key, the bad value
/// and what is allowed: unknown keys or units, a unit of the wrong kind, a missing or
/// repeated accel axis, a sign other than ±1, a CSV index below 1.
GenericMapping load_generic_mapping(const std::filesystem::path& file);
/// The same from TOML text (`name` for messages).
GenericMapping parse_generic_mapping(std::string_view toml_text, const std::string& name);

/// Converts lines with one mapping. Keeps the CSV header's column indices. Not real-time
/// (JSON parsing allocates); the bridges' 10 kHz budget is measured in scripts/bench.sh.
class GenericDecoder {
 public:
  explicit GenericDecoder(GenericMapping mapping);
  /// One line (no newline). A CSV header line (every named column present, not numeric) is
  /// taken as the header and returns Parse with field "header" and `header_taken()` true;
  /// blank lines and lines starting with '#' are skipped likewise (`skipped()` true).
  DecodeResult decode(std::string_view line, BridgeSample& out);
  bool header_taken() const noexcept { return header_taken_; }
  bool skipped() const noexcept { return skipped_; }
  const GenericMapping& mapping() const noexcept { return m_; }

 private:
  DecodeResult decode_csv(std::string_view line, double* values);
  DecodeResult decode_json(std::string_view line, double* values);
  DecodeResult finish(const double* values, BridgeSample& out) const;
  GenericMapping m_;
  std::vector<int> csv_index_;       // per field: the column index (header or mapping)
  bool have_header_ = false;
  bool header_taken_ = false;
  bool skipped_ = false;
  std::vector<std::string_view> cells_;
};

/// The runner's line decoder over one GenericDecoder of `mapping`.
LineDecoder generic_line_decoder(GenericMapping mapping);

}  // namespace motioncue::bridges
