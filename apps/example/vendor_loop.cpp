// A simulator vendor's loop: their vehicle model feeds motioncue every millisecond and
// the actuator commands go to their motion base. Build against an installed motioncue
// with find_package(motioncue) and target_link_libraries(... motioncue::motioncue).
#include <cstdio>

#include <motioncue/config/engine_config.hpp>
#include <motioncue/engine/engine.hpp>

int main(int argc, char** argv) {
  // Configuration time: load and validate everything, allocate everything (may throw).
  const motioncue::EngineConfig config = motioncue::load_engine_config(
      argc > 1 ? argv[1] : motioncue::default_engine_config_path());
  motioncue::Engine engine(config);

  motioncue::VehicleState vehicle;                  // from the vendor's vehicle dynamics
  for (int tick = 1; tick <= 3000; ++tick) {        // in a real program: a 1 kHz timer
    vehicle.time = tick * config.dt;
    vehicle.a_IVo_V.x() = vehicle.time > 1.0 ? 3.0 : 0.0;  // m/s², CG, vehicle axes, no gravity
    vehicle.speed = 15.0;                           // m/s

    // Real-time: noexcept, no allocation, no I/O.
    const motioncue::EngineStatus status = engine.step(vehicle);
    const motioncue::EngineOutput& out = engine.output();

    // Send out.legs_command.length (m) and out.force (N, feedforward) to the actuators.
    if (status.error() || tick % 1000 == 0)
      std::printf("t = %.3f s  leg 1 = %.4f m  F1 = %.0f N  status %s\n", out.time,
                  out.legs_command.length[0], out.force[0], motioncue::to_string(status.code));
  }
  return 0;
}
