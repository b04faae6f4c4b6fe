// libFuzzer harness of one TOML loader (MOTIONCUE_FUZZ_LOADER selects it; one binary each,
// tests/fuzz/CMakeLists.txt): the input is the file's text. Bad input must end in a
// ConfigError; anything else -- another exception, a crash, undefined behaviour (the build
// is ASan+UBSan), a leak -- is a finding.
#include "fuzz_support.hpp"

#include "motioncue/config/cueing_config.hpp"
#include "motioncue/config/engine_config.hpp"
#include "motioncue/config/hydraulic_config.hpp"
#include "motioncue/config/platform_config.hpp"
#include "motioncue/config/scenario_config.hpp"
#include "motioncue/config/servo_config.hpp"
#include "motioncue/config/vehicle_config.hpp"
#include "motioncue/daemon/daemon_config.hpp"

using namespace motioncue;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return -1;  // config files are a few kB; larger inputs only slow the search
  const auto f = fuzz::write_input("input.toml", data, size);
  fuzz::expect_config_errors_only([&] {
#if MOTIONCUE_FUZZ_LOADER == 1
    (void)load_platform(f);
#elif MOTIONCUE_FUZZ_LOADER == 2
    (void)load_hydraulic_params(f);
#elif MOTIONCUE_FUZZ_LOADER == 3
    (void)load_washout_params(f);
#elif MOTIONCUE_FUZZ_LOADER == 4
    (void)load_vehicle_params(f);
#elif MOTIONCUE_FUZZ_LOADER == 5
    (void)load_servo_config(f);
#elif MOTIONCUE_FUZZ_LOADER == 6
    (void)load_scenario(f);
#elif MOTIONCUE_FUZZ_LOADER == 7
    (void)load_engine_config(f);
#elif MOTIONCUE_FUZZ_LOADER == 8
    (void)load_daemon_config(f);
#else
#error "MOTIONCUE_FUZZ_LOADER: 1-8"
#endif
  });
  return 0;
}
