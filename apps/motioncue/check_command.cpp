// motioncue check: loads engine configurations and the files they name, builds each
// engine, and reports every refusal, without running anything. The sweep and the tuner
// (python/motioncue) validate their overridden files with it before a run starts.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "motioncue/engine/engine.hpp"

namespace motioncue::app {

void add_check_command(CLI::App& app, int& exit_code) {
  struct CheckArgs {
    std::vector<std::string> configs;
    bool quiet = false;
  };
  auto a = std::make_shared<CheckArgs>();
  auto* r = app.add_subcommand("check",
                               "Load engine configurations (and the platform, cueing, vehicle and servo files they name), "
                               "build their engines and report every error; runs nothing");
  r->add_option("--config", a->configs, "Engine configuration (repeatable)")->required();
  r->add_flag("--quiet", a->quiet, "Print only the errors");
  r->callback([a, &exit_code] {
    std::size_t refused = 0;
    for (const auto& file : a->configs) {
      try {
        const EngineConfig c = motioncue::load_engine_config(file);
        const Engine engine(c);  // the stages' own checks (they throw ConfigError too)
      } catch (const std::exception& e) {
        std::fprintf(stderr, "motioncue: error: %s\n", e.what());
        ++refused;
      }
    }
    if (!a->quiet) std::printf("%zu configurations checked, %zu refused\n", a->configs.size(), refused);
    exit_code = refused ? 2 : 0;
  });
}

}  // namespace motioncue::app
