// libFuzzer harness of the recorded-drive reader: the input is a CSV file, read by
// load_vehicle_csv (CsvTable, the column and time checks, the drive limits, the
// interpolation at the engine tick). Bad input must end in a ConfigError.
#include "fuzz_support.hpp"

#include "motioncue/config/scenario_config.hpp"

using namespace motioncue;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 256 * 1024) return -1;
  const auto f = fuzz::write_input("input.csv", data, size);
  VehicleCsvOptions o;
  o.max_sample_gap = 1e3;      // longer than the default 0.25 s: the interpolation of sparse inputs is reached too
  o.limits.max_ticks = 200000;  // 200 s at 1 kHz: enough for any small input's shape, and fast
  std::vector<std::string> warnings;
  fuzz::expect_config_errors_only([&] { (void)load_vehicle_csv(f, 1e-3, o, &warnings); });
  return 0;
}
