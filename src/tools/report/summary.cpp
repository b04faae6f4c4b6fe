#include <fstream>
#include <stdexcept>

#include "motioncue/hydraulics/capacity_monitor.hpp"
#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/version.hpp"
#include "tools/report/json_writer.hpp"

namespace motioncue::report {

void write_summary_json(const std::filesystem::path& file, const ReplaySummary& s, const EngineConfig& config,
                        const ReplayInput& input, const Engine& engine) {
  Json j;
  j.begin();
  j.key("name").value(s.name);
  // What made this report (tests/regression/baseline.py leaves both out of the comparison).
  j.key("motioncue_version").value(motioncue::version());
  j.key("git_revision").value(motioncue::git_revision());
  j.key("input").value(input.source);
  j.key("config").value(config.file.string());
  j.key("plant").value(s.plant_enabled ? (std::string("on (") + to_string(config.servo.plant.integrator) + ", " +
                                            to_string(config.servo.plant.load_model) + " load" +
                                            (config.twin_hydraulics ? ", twin differs from the servo's model ([twin])" : "") + ")")
                                         : std::string("off"));
  j.key("duration_s").value(s.duration_s);
  j.key("ticks").value(s.ticks);
  j.key("tick_s").value(config.dt);
  j.key("max_leg_length_error_m").value(s.max_leg_length_error_m);
  j.key("max_position_error_m").value(s.max_position_error_m);
  j.key("max_angle_error_rad").value(s.max_angle_error_rad);
  j.key("min_stroke_margin_m").value(s.min_stroke_margin_m);
  j.key("max_leg_force_N").value(s.max_leg_force_N);
  j.key("peak_hydraulic_power_W").value(s.peak_hydraulic_power_W);
  j.key("guard_active_s").value(s.guard_active_s);
  j.key("command_from_legs_ticks").value(s.command_from_legs_ticks);
  j.key("guard_first_active_s").value(s.first_guard_active_s);  // −1: never
  j.key("input_spike_ticks").value(s.input_spike_ticks);
  j.key("real_time_factor").value(s.real_time_factor);
  j.key("engine_wall_time_s").value(s.wall_time_s);
  j.key("run_real_time_factor").value(s.run_real_time_factor);
  j.key("run_wall_time_s").value(s.run_wall_time_s);
  j.key("stroke_use_per_leg").array({s.stroke_use.data(), s.stroke_use.data() + 6});
  j.key("peak_stroke_use_per_leg").array({s.peak_stroke_use.data(), s.peak_stroke_use.data() + 6});
  j.key("ticks_by_status").object();
  for (int c = 0; c <= int(EngineCode::PlantFailed); ++c) j.key(to_string(EngineCode(c))).value(s.status_counts[c]);
  j.end();
  {
    // Perceived vehicle vs simulator motion (evaluation/perception_error.hpp, docs/evaluation.md).
    const PerceptionScores& p = s.perception;
    j.key("perception").object();
    j.key("simulator_motion").value(s.plant_enabled ? "actual" : "commanded");
    j.key("error_index").value(p.error_index);
    j.key("axes").object();
    for (int k = 0; k < kPerceptionAxes; ++k) {
      const PerceptionAxisScore& a = p.axes[std::size_t(k)];
      const std::string u = std::string("_") + perception_axis_unit(k);
      j.key(perception_axis_name(k)).object();
      j.key("threshold" + u).value(a.threshold);
      j.key("rms_error" + u).value(a.rms_error);
      j.key("peak_error" + u).value(a.peak_error);
      j.key("correlation").value(a.correlation);
      j.key("above_threshold_s").value(a.above_threshold_time);
      j.key("false_cues").value(a.false_cues);
      j.key("false_cue_s").value(a.false_cue_time);
      j.key("rms_vehicle" + u).value(a.rms_vehicle);
      j.key("rms_simulator" + u).value(a.rms_simulator);
      j.end();
    }
    j.end();
    j.end();
  }
  if (config.plant_enabled) {
    const CapacityReport& r = engine.capacity();
    j.key("hydraulic_capacity").object();
    j.key("peak_flow_per_leg_m3ps").array({r.peak_flow.data(), r.peak_flow.data() + 6});
    j.key("mean_flow_per_leg_m3ps").array({r.mean_flow.data(), r.mean_flow.data() + 6});
    j.key("peak_total_flow_m3ps").value(r.peak_total_flow);
    j.key("mean_total_flow_m3ps").value(r.mean_total_flow);
    j.key("peak_supply_power_W").value(r.peak_supply_power);
    j.key("peak_load_power_W").value(r.peak_load_power);
    j.key("peak_load_pressure_per_leg_Pa").array({r.peak_load_pressure.data(), r.peak_load_pressure.data() + 6});
    j.key("peak_pressure_ratio").value(r.peak_pressure_ratio);
    j.key("force_saturated_ticks").value(r.force_saturated_periods);
    j.key("current_saturated_ticks").value(r.current_saturated_periods);
    j.key("pump_flow_exceeded_ticks").value(r.flow_exceeded_periods);
    j.key("pump_power_exceeded_ticks").value(r.power_exceeded_periods);
    j.key("pump_exceeded_first_s").value(s.first_pump_exceeded_s);  // −1: never
    j.key("pump_flow_max_m3ps").value(config.hydraulics.pump_flow_max);
    j.key("pump_power_max_W").value(config.hydraulics.pump_power_max);
    j.key("within_capacity").value(r.within_capacity());
    j.end();
  }
  j.key("cueing").value(config.cueing == CueingAlgorithm::Mpc ? "mpc" : "classical");
  if (const MpcCueing* mpc = engine.mpc()) {
    // The MPC's solves (docs/cueing.md): how many, late, failed, and their time on this machine.
    const MpcStats st = mpc->stats();
    j.key("mpc").object();
    j.key("prediction").value(config.mpc.prediction == MpcPrediction::Hold    ? "hold"
                              : config.mpc.prediction == MpcPrediction::Decay ? "decay"
                                                                              : "preview");
    j.key("trend").value(config.mpc.has_trend());  // the held sample's trend ([mpc] trend_time_s)
    j.key("qp_variables").value(long(mpc->qp_variables()));
    j.key("qp_rows").value(long(mpc->qp_rows()));
    j.key("solves").value(st.solves);
    j.key("late").value(st.late);
    j.key("failed").value(st.failed);
    j.key("fallback_ticks").value(st.fallback_ticks);
    j.key("solve_us_p50").value(st.solve_us_p50);
    j.key("solve_us_p99").value(st.solve_us_p99);
    j.key("solve_us_max").value(st.solve_us_max);
    j.key("iterations_max").value(st.iterations_max);
    j.end();
  }
  j.end();
  std::ofstream f(file);
  f << j.str();
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace motioncue::report
