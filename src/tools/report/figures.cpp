#include "tools/report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "motioncue/tools/gnuplot.hpp"

namespace motioncue::report {

namespace {

// One curve: a gnuplot `using` expression on named columns, and its title.
struct Curve {
  std::string expr;
  std::string title;
  std::string style = "lw 1.5";
};

// Column by number: gnuplot's column("name") lookup is slow.
std::string col(const std::string& name) {
  const auto& c = timeseries_columns();
  const auto it = std::find(c.begin(), c.end(), name);
  if (it == c.end()) throw std::logic_error("no timeseries column " + name);
  return "$" + std::to_string(1 + (it - c.begin()));
}

std::string plot(const std::vector<Curve>& curves) {
  std::string p = "plot ";
  for (std::size_t i = 0; i < curves.size(); ++i) {
    p += (i ? ", \\\n     " : "") + std::string("'plotdata.csv'") +
         " using 1:(" + curves[i].expr + ") with lines " + curves[i].style + " title " +
         gp_quote(curves[i].title);
  }
  return p + "\n";
}

// `min_range`: the y axis spans at least ±min_range, so rounding noise is not blown up.
std::string panel(const std::string& title, const std::string& ylabel, const std::vector<Curve>& curves,
                  double min_range = 0.0) {
  std::string r = "set yrange [*:*]\n";
  if (min_range > 0.0) {
    char b[96];
    std::snprintf(b, sizeof b, "set yrange [*<%g:%g<*]\n", -min_range, min_range);
    r = b;
  }
  return "set title " + gp_quote(title) + "\nset ylabel " + gp_quote(ylabel) + "\n" + r + plot(curves);
}

std::vector<Curve> legs(int first, const std::string& what, const std::string& unit_expr, const std::string& label) {
  std::vector<Curve> c;
  for (int i = first; i < first + 3; ++i)
    c.push_back({col("leg" + std::to_string(i) + "_" + what) + unit_expr, label + " " + std::to_string(i)});
  return c;
}

std::string fmt_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace

std::string draw_replay_figures(const std::filesystem::path& dir, const ReplaySummary& s, const EngineConfig& config) {
  const std::string name = s.name;
  const bool plant = config.plant_enabled;
  std::string g =
      "set datafile separator ','\nset datafile columnheaders\nset grid\n"
      "set key outside right top\n"
      "set xlabel 'time [s]'\nset terminal pngcairo size 1400,900 font 'Sans,11' noenhanced\n";
  const auto fig = [&](const std::string& file, int rows_, const std::string& title) {
    g += "set output '" + file + "'\nset multiplot layout " + std::to_string(rows_) + ",1 title " +
         gp_quote(title + " — " + name) + "\n";
  };
  const std::string endfig = "unset multiplot\n";

  fig("fig4_03_04_vehicle_motion.png", 2, "Vehicle motion at the CG (thesis Fig. 4-3, 4-4)");
  g += panel("Linear acceleration, vehicle axes, gravity excluded", "acceleration [m/s²]",
             {{col("ax_mps2"), "a_x"}, {col("ay_mps2"), "a_y"}, {col("az_mps2"), "a_z"}}, 0.1);
  g += panel("Angular rate, vehicle axes", "angular rate [rad/s]",
             {{col("wx_radps"), "ω_x (roll)"}, {col("wy_radps"), "ω_y (pitch)"}, {col("wz_radps"), "ω_z (yaw)"}}, 0.01);
  g += endfig;

  fig("fig4_05_06_actuator_forces.png", 2, "Actuator forces from the inverse dynamics (thesis Fig. 4-5, 4-6)");
  g += panel("Legs 1-3 (+ pushes the platform away from the base)", "force [N]", legs(1, "force_N", "", "leg"), 100.0);
  g += panel("Legs 4-6", "force [N]", legs(4, "force_N", "", "leg"), 100.0);
  g += endfig;

  fig("fig4_07_08_actuator_lengths.png", 2,
      std::string("Actuator lengths: commanded (dashed)") + (plant ? " and actual (solid)" : "") +
          " (thesis Fig. 4-7, 4-8)");
  for (int first : {1, 4}) {
    std::vector<Curve> c;
    for (int i = first; i < first + 3; ++i) {
      const std::string l = "leg" + std::to_string(i);
      c.push_back({col(l + "_length_cmd_m"), l + " commanded", "lw 1.5 dt 2 lc " + std::to_string(i - first + 1)});
      if (plant) c.push_back({col(l + "_length_m"), l + " actual", "lw 1.5 lc " + std::to_string(i - first + 1)});
    }
    g += panel(first == 1 ? "Legs 1-3" : "Legs 4-6", "length [m]", c);
  }
  g += endfig;

  if (plant) {
    fig("fig4_09_10_length_errors.png", 2, "Actuator length error, actual − commanded (thesis Fig. 4-9, 4-10)");
    for (int first : {1, 4}) {
      std::vector<Curve> c;
      for (int i = first; i < first + 3; ++i) {
        const std::string l = "leg" + std::to_string(i);
        c.push_back({"(" + col(l + "_length_m") + "-" + col(l + "_length_cmd_m") + ")*1000", l});
      }
      g += panel(first == 1 ? "Legs 1-3" : "Legs 4-6", "error [mm]", c, 0.01);
    }
    g += endfig;
  }

  g += "set terminal pngcairo size 1400,1200 font 'Sans,11' noenhanced\n";
  fig("fig4_11_16_platform_pose.png", 6,
      std::string("Platform pose, displacement from neutral: commanded (dashed)") + (plant ? ", actual (solid)" : "") +
          " (thesis Fig. 4-11 to 4-16)");
  const char* pc[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
  const char* pa[6] = {"x_act_m", "y_act_m", "z_act_m", "roll_act_rad", "pitch_act_rad", "yaw_act_rad"};
  const char* pt[6] = {"x (forward)", "y (left)", "z (up)", "roll", "pitch (− = nose up)", "yaw"};
  for (int k = 0; k < kPoseAxes; ++k) {
    const std::string scale = k < 3 ? "" : "*180/pi";
    std::vector<Curve> c{{col(pc[k]) + scale, "commanded", "lw 1.5 dt 2 lc 1"}};
    if (plant) c.push_back({col(pa[k]) + scale, "actual", "lw 1.5 lc 2"});
    if (k < 3) c.push_back({col(std::string("head_") + "xyz"[k] + "_m"), "driver's head (washout)", "lw 1 dt 3 lc 7"});
    g += panel(pt[k], k < 3 ? "[m]" : "[deg]", c, k < 3 ? 0.005 : 0.1);
  }
  g += endfig;

  if (plant) {
    g += "set terminal pngcairo size 1400,900 font 'Sans,11' noenhanced\n";
    fig("fig4_17_18_pose_errors.png", 2, "Pose error, actual − commanded (thesis Fig. 4-17, 4-18)");
    std::vector<Curve> pe, ae;
    for (int k = 0; k < 3; ++k) pe.push_back({"(" + col(pa[k]) + "-" + col(pc[k]) + ")*1000", pt[k]});
    for (int k = 3; k < kPoseAxes; ++k) ae.push_back({"(" + col(pa[k]) + "-" + col(pc[k]) + ")*180/pi", pt[k]});
    g += panel("Position error", "error [mm]", pe, 0.01);
    g += panel("Rotation angle error", "error [deg]", ae, 0.001);
    g += endfig;

    fig("hydraulics.png", 2, "Hydraulics: load pressure and valve current per actuator");
    std::vector<Curve> p, i;
    for (int l = 1; l <= int(kLegs); ++l) {
      p.push_back({col("leg" + std::to_string(l) + "_pressure_bar"), "leg " + std::to_string(l)});
      i.push_back({col("leg" + std::to_string(l) + "_current_mA"), "leg " + std::to_string(l)});
    }
    g += panel("Load pressure P_L (supply " + std::to_string(int(config.hydraulics.supply_pressure * 1e-5)) + " bar)",
               "pressure [bar]", p);
    g += panel("Valve current (rated ±" + std::to_string(int(config.hydraulics.valve_rated_current * 1e3)) + " mA)",
               "current [mA]", i);
    g += endfig;
  }

  g += "set terminal pngcairo size 1400,1400 font 'Sans,11' noenhanced\n";
  fig("perception.png", 6,
      "Perceived motion, vestibular models (thesis 3.3): vehicle (solid), simulator (dashed), vehicle ± threshold "
      "(grey); error index " + fmt_number(s.perception.error_index));
  const char* ax[3] = {"x", "y", "z"};
  const double rest_z = OtolithParams{}.gain(2) * config.washout.gravity;  // perceived f_z at rest
  for (int k = 0; k < kPerceptionAxes; ++k) {
    const bool f = k < 3;
    const PerceptionAxisScore& a = s.perception.axes[std::size_t(k)];
    const std::string scale = f ? "" : "*180/pi";
    const std::string off = (k == 2) ? "-" + fmt_number(rest_z) : "";
    const std::string veh =
        col(std::string("perceived_") + (f ? "f" : "w") + "_veh_" + ax[k % 3] + (f ? "_mps2" : "_radps"));
    const std::string sim =
        col(std::string("perceived_") + (f ? "f" : "w") + "_sim_" + ax[k % 3] + (f ? "_mps2" : "_radps"));
    const std::string th = fmt_number(f ? a.threshold : a.threshold * 180 / M_PI);
    const std::string unit = f ? " m/s²" : " deg/s";
    const std::string title =
        std::string(f ? "Perceived specific force " : "Perceived angular rate ") + ax[k % 3] +
        (k == 2 ? " (minus K·g at rest)" : "") + ": RMS error " +
        fmt_number(f ? a.rms_error : a.rms_error * 180 / M_PI) + unit + ", peak " +
        fmt_number(f ? a.peak_error : a.peak_error * 180 / M_PI) + unit + ", correlation " +
        (std::isfinite(a.correlation) ? fmt_number(a.correlation) : std::string("n/a")) + ", " +
        fmt_number(a.above_threshold_time) + " s above the threshold " + th + unit + ", " +
        std::to_string(a.false_cues) + " false cue(s) (" + fmt_number(a.false_cue_time) + " s)";
    const std::string band = "lw 0.8 dt 3 lc rgb 'gray50'";
    g += panel(title, f ? "[m/s²]" : "[deg/s]",
               {{veh + scale + off, "vehicle", "lw 1.5 lc 1"},
                {sim + scale + off, "simulator", "lw 1.5 dt 2 lc 2"},
                {veh + scale + off + "+" + th, "± threshold", band},
                {veh + scale + off + "-" + th, "", band}},
               f ? 0.05 : 0.1);
  }
  g += endfig;
  return run_gnuplot(dir / "figures.gp", g);
}

}  // namespace motioncue::report
