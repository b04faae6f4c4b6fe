// The engine options shared by `motioncue replay` and `motioncue omct`.
#include "commands.hpp"
#include "motioncue/config/config_paths.hpp"

namespace motioncue::app {

std::string engine_config_path(const std::string& given) {
  return given.empty() ? default_engine_config_path().string() : given;
}

void add_engine_options(CLI::App& r, EngineOptions& o, bool several) {
  auto* c = r.add_option("--config", o.configs,
                         several ? "Engine configuration (default: the shipped motioncue.toml); repeat it to compare "
                                   "configurations on the same drives, a report folder per configuration"
                                 : "Engine configuration (default: the shipped motioncue.toml)");
  if (!several) c->expected(1);
  r.add_option("--plant", o.plant, "Override the configuration: hydraulic plant on or off")->check(CLI::IsMember({"on", "off"}));
  r.add_option("--integrator", o.integrator, "Override the plant integrator")
      ->check(CLI::IsMember({"cvode", "rk4", "trapezoidal"}));
  r.add_option("--load-model", o.load_model, "Override the plant's load model")->check(CLI::IsMember({"reference", "coupled"}));
}

EngineConfig load_engine_config(const EngineOptions& o, std::size_t index) {
  EngineConfig c = motioncue::load_engine_config(engine_config_path(index < o.configs.size() ? o.configs[index] : ""));
  if (o.plant == "on") c.plant_enabled = true;
  if (o.plant == "off") c.plant_enabled = false;
  if (o.integrator == "cvode") c.servo.plant.integrator = PlantIntegrator::Cvode;
  if (o.integrator == "rk4") c.servo.plant.integrator = PlantIntegrator::Rk4;
  if (o.integrator == "trapezoidal") c.servo.plant.integrator = PlantIntegrator::Trapezoidal;
  if (o.load_model == "reference") c.servo.plant.load_model = LoadModel::Reference;
  if (o.load_model == "coupled") c.servo.plant.load_model = LoadModel::Coupled;
  return c;
}

}  // namespace motioncue::app
