// The engine options shared by `motioncue replay` and `motioncue omct`.
#include "commands.hpp"
#include "motioncue/io/config_paths.hpp"

namespace motioncue::app {

std::string engine_config_path(const std::string& given) {
  return given.empty() ? default_engine_config_path().string() : given;
}

void add_engine_options(CLI::App& r, EngineOptions& o) {
  r.add_option("--config", o.config, "Engine configuration (default: the shipped motioncue.toml)");
  r.add_option("--plant", o.plant, "Override the configuration: hydraulic plant on or off")->check(CLI::IsMember({"on", "off"}));
  r.add_option("--integrator", o.integrator, "Override the plant integrator")
      ->check(CLI::IsMember({"cvode", "rk4", "trapezoidal"}));
  r.add_option("--load-model", o.load_model, "Override the plant's load model")->check(CLI::IsMember({"reference", "coupled"}));
}

EngineConfig load_engine_config(const EngineOptions& o) {
  EngineConfig c = motioncue::load_engine_config(engine_config_path(o.config));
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
