// The public loaders: each parses its file once and reads it with its reader (readers.hpp).
#include "motioncue/config/cueing_config.hpp"
#include "motioncue/config/engine_config.hpp"
#include "motioncue/config/platform_config.hpp"
#include "motioncue/config/servo_config.hpp"
#include "motioncue/config/vehicle_config.hpp"
#include "readers.hpp"

namespace motioncue {

namespace fs = std::filesystem;

WashoutParams load_washout_params(const fs::path& file) { return io::read_washout(io::TomlFile(file)); }
VehicleParams load_vehicle_params(const fs::path& file) { return io::read_vehicle(io::TomlFile(file)); }
ServoConfig load_servo_config(const fs::path& file) { return io::read_servo(io::TomlFile(file)); }
PlatformParams load_platform_params(const fs::path& file) { return io::read_platform(io::TomlFile(file)); }
EngineConfig load_engine_config(const fs::path& file) { return io::read_engine(io::TomlFile(file)); }

}  // namespace motioncue
