// motioncue platform {ik, fk, id, workspace}: point-by-point commissioning of a platform.
// Each reads CSV on stdin (header row, any column order, extra columns ignored) and
// writes CSV on stdout.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "motioncue/dynamics/inverse_dynamics.hpp"
#include "motioncue/config/config_paths.hpp"
#include "motioncue/config/csv_table.hpp"
#include "motioncue/config/hydraulic_config.hpp"
#include "motioncue/config/platform_config.hpp"
#include "motioncue/kinematics/forward_kinematics.hpp"
#include "motioncue/kinematics/workspace.hpp"
#include "motioncue/tools/gnuplot.hpp"

namespace motioncue::app {
namespace fs = std::filesystem;

std::string platform_path(const std::string& given) {
  return given.empty() ? default_config_file("platforms/default.toml").string() : given;
}

namespace {

constexpr const char* kPoseCols[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
constexpr const char* kTwistCols[6] = {"xdot_mps", "ydot_mps", "zdot_mps", "wx_radps", "wy_radps", "wz_radps"};
constexpr const char* kAccCols[6] = {"xddot_mps2", "yddot_mps2", "zddot_mps2",
                                     "wxdot_radps2", "wydot_radps2", "wzdot_radps2"};

// The platform of a platform file, after validating the whole file (its [hydraulics] too,
// when present: a bad value anywhere in it is refused, even by a command that does not use it).
PlatformModel load_checked_platform(const std::string& file) {
  (void)load_hydraulic_params_if_present(file);
  return load_platform(file);
}

std::string leg_col(int i, const char* what) { return "leg" + std::to_string(i + 1) + "_" + what; }

CsvTable read_stdin() { return CsvTable::read(std::cin, "stdin"); }

Vector6 row6(const CsvTable& t, std::size_t r, const std::array<int, 6>& c) {
  Vector6 v;
  for (int k = 0; k < kPoseAxes; ++k) v(k) = t.number(r, c[std::size_t(k)]);
  return v;
}

// A pose row: translations within ±10 m and angles within ±2π, else the row is refused
// (a pose far outside any platform's reach has no meaningful legs, forces or numbers).
Vector6 pose_row(const CsvTable& t, std::size_t r, const std::array<int, 6>& c) {
  const Vector6 q = row6(t, r, c);
  for (int k = 0; k < kPoseAxes; ++k) {
    const double lim = k < 3 ? 10.0 : 2 * M_PI;
    if (!(std::abs(q(k)) <= lim)) {
      char b[160];
      std::snprintf(b, sizeof b, "row %zu: %s is %g; must be within ±%g %s", r + 1, kPoseCols[k], q(k), lim,
                    k < 3 ? "m" : "rad");
      throw ConfigError("stdin", t.line_of(r), kPoseCols[k], b);
    }
  }
  return q;
}

std::array<int, 6> cols(const CsvTable& t, const char* const names[6]) {
  std::array<int, 6> c{};
  for (int k = 0; k < kPoseAxes; ++k) c[std::size_t(k)] = t.require(names[k]);
  return c;
}

void ik(const std::string& platform) {
  const PlatformModel model = load_checked_platform(platform);
  const CsvTable t = read_stdin();
  const auto pc = cols(t, kPoseCols);
  std::ostringstream out;  // written only when every row parsed: no half output
  for (int i = 0; i < int(kLegs); ++i) out << leg_col(i, "length_m") << ",";
  out << "in_workspace,stroke_margin_m,limiting,jacobian_condition\n";
  const double scale = characteristic_length(model);
  char buf[64];
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const PlatformPose pose = PlatformPose::from_xyzrpy(pose_row(t, r, pc));
    LegGeometry geo;
    leg_geometry(model, pose, geo);
    const WorkspaceCheck w = check_workspace(model, pose);
    const JacobianConditioning jc = conditioning(jacobian(geo), scale);
    for (int i = 0; i < int(kLegs); ++i) {
      std::snprintf(buf, sizeof buf, "%.15g,", geo.length[i]);
      out << buf;
    }
    std::snprintf(buf, sizeof buf, "%d,%.9g,", w.inside ? 1 : 0, w.stroke_margin);
    out << buf << to_string(w.limiting) << "_leg" << w.leg << ",";
    std::snprintf(buf, sizeof buf, "%.9g\n", jc.condition);
    out << buf;
  }
  std::cout << out.str();
}

int fk(const std::string& platform) {
  const PlatformModel model = load_checked_platform(platform);
  const CsvTable t = read_stdin();
  std::array<int, 6> lc{};
  for (int i = 0; i < int(kLegs); ++i) lc[std::size_t(i)] = t.require(leg_col(i, "length_m"));
  std::ostringstream out;
  out << "x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,status,iterations,residual_m,in_workspace,stroke_margin_m,limiting\n";
  FkSettings s;
  s.max_iterations = 50;
  int failed = 0, outside = 0;
  char buf[256];
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const LegVector L = row6(t, r, lc);
    // Rows of a CSV are not a trajectory: each is solved on its own from the neutral pose
    // (a warm start from an unrelated row can land on another assembly branch and converge
    // there, silently wrong). The workspace check of the result flags a pose the platform
    // cannot be in (legs beyond the stroke, joints beyond their cones, a mirrored branch).
    PlatformPose pose;
    const FkResult res = forward_kinematics(model, L, PlatformPose{}, pose, s);
    if (res.status == FkStatus::Converged || res.status == FkStatus::NearSingular) {
      const Vector6 q = pose.xyzrpy();
      const WorkspaceCheck w = check_workspace(model, pose);
      std::snprintf(buf, sizeof buf, "%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%s,%d,%.3g,%d,%.9g,", q(0), q(1), q(2), q(3),
                    q(4), q(5), to_string(res.status), res.iterations, res.residual, w.inside ? 1 : 0, w.stroke_margin);
      out << buf << to_string(w.limiting) << "_leg" << w.leg << "\n";
      if (!w.inside) ++outside;
    } else {
      std::snprintf(buf, sizeof buf, "nan,nan,nan,nan,nan,nan,%s,%d,%.3g,0,nan,none\n", to_string(res.status),
                    res.iterations, res.residual);
      out << buf;
      ++failed;
    }
  }
  std::cout << out.str();
  if (failed)
    std::fprintf(stderr, "motioncue: warning: %d of %zu rows have no pose (status column says why)\n", failed,
                 t.rows());
  if (outside)
    std::fprintf(stderr, "motioncue: warning: %d of %zu rows give a pose outside the workspace (in_workspace = 0)\n",
                 outside, t.rows());
  return 0;
}

void id(const std::string& platform) {
  const PlatformModel model = load_checked_platform(platform);
  const CsvTable t = read_stdin();
  const auto pc = cols(t, kPoseCols), vc = cols(t, kTwistCols), ac = cols(t, kAccCols);
  std::ostringstream out;
  for (int i = 0; i < int(kLegs); ++i) out << leg_col(i, "force_N") << ",";
  out << "in_workspace,stroke_margin_m,limiting\n";
  int outside = 0;
  InverseDynamicsData data;
  InverseDynamicsResult res;
  char buf[64];
  for (std::size_t r = 0; r < t.rows(); ++r) {
    PlatformMotion m;
    m.pose = PlatformPose::from_xyzrpy(pose_row(t, r, pc));
    m.twist = row6(t, r, vc);
    m.acceleration = row6(t, r, ac);
    if (!inverse_dynamics(model, m, ExternalWrench{}, data, res))
      throw ConfigError("stdin", t.line_of(r), "", "row " + std::to_string(r + 1) +
                                                       ": the pose is singular; no finite leg forces exist");
    for (int i = 0; i < int(kLegs); ++i) {
      std::snprintf(buf, sizeof buf, "%.10g,", res.force[i]);
      out << buf;
    }
    const WorkspaceCheck w = check_workspace(model, m.pose);
    std::snprintf(buf, sizeof buf, "%d,%.9g,", w.inside ? 1 : 0, w.stroke_margin);
    out << buf << to_string(w.limiting) << "_leg" << w.leg << "\n";
    if (!w.inside) ++outside;
  }
  std::cout << out.str();
  if (outside)
    std::fprintf(stderr, "motioncue: warning: %d of %zu poses are outside the workspace (in_workspace = 0)\n", outside,
                 t.rows());
}

void write_csv(const fs::path& file, const std::string& header, const std::vector<std::array<double, 2>>& pts) {
  std::ofstream f(file);
  f << header << "\n";
  char buf[64];
  for (const auto& p : pts) {
    std::snprintf(buf, sizeof buf, "%.6f,%.6f\n", p[0], p[1]);
    f << buf;
  }
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

void workspace(const std::string& platform, const std::string& out_dir) {
  const PlatformModel model = load_checked_platform(platform);
  const auto& lim = model.limits();
  const auto ex = axis_excursions(model);
  const double L0 = model.neutral_lengths().mean();
  LegGeometry geo;
  leg_geometry(model, PlatformPose{}, geo);
  const JacobianConditioning jc = conditioning(jacobian(geo), characteristic_length(model));
  InverseDynamicsData data;
  InverseDynamicsResult res;
  inverse_dynamics(model, PlatformMotion{}, ExternalWrench{}, data, res);

  std::printf("platform: %s\n", platform.c_str());
  std::printf("  neutral height %.4f m; neutral leg lengths %.4f .. %.4f m\n", model.neutral_height(),
              model.neutral_lengths().minCoeff(), model.neutral_lengths().maxCoeff());
  std::printf("  leg length %.3f .. %.3f m (stroke %.3f m, %+.3f / %+.3f m about neutral)\n", lim.leg_length_min,
              lim.leg_length_max, lim.leg_length_max - lim.leg_length_min, lim.leg_length_min - L0,
              lim.leg_length_max - L0);
  std::printf("  leg velocity <= %.3f m/s, acceleration <= %.2f m/s^2; joint cones <= %.1f deg (base), %.1f deg (platform)\n",
              lim.leg_velocity_max, lim.leg_acceleration_max, lim.base_joint_cone_max * 180 / M_PI,
              lim.platform_joint_cone_max * 180 / M_PI);
  std::printf("  moving mass %.1f kg (payload %.1f kg + 6 legs x %.1f kg)\n", model.moving_mass(),
              model.params().payload.mass, model.params().lower.mass + model.params().upper.mass);
  std::printf("  Jacobian at neutral: condition %.3f (angular columns scaled by %.3f m)\n", jc.condition,
              characteristic_length(model));
  std::printf("  static actuator forces at neutral: %.1f .. %.1f N\n", res.force.minCoeff(), res.force.maxCoeff());
  std::printf("excursions from neutral along each axis (the other five at neutral):\n");
  std::printf("  %-10s %12s %12s   %s\n", "axis", "negative", "positive", "limited by (negative | positive)");
  const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int k = 0; k < kPoseAxes; ++k) {
    const bool lin = k < 3;
    const double f = lin ? 1.0 : 180.0 / M_PI;
    std::printf("  %-10s %+10.4f %-1s %+10.4f %-1s  %s leg %d | %s leg %d\n",
                (std::string(names[k]) + (lin ? " [m]" : " [deg]")).c_str(), ex[std::size_t(k)].negative * f, "",
                ex[std::size_t(k)].positive * f, "", to_string(ex[std::size_t(k)].negative_limit),
                ex[std::size_t(k)].negative_leg, to_string(ex[std::size_t(k)].positive_limit),
                ex[std::size_t(k)].positive_leg);
  }
  if (out_dir.empty()) return;

  const fs::path dir(out_dir);
  fs::create_directories(dir);
  const int rays = 180;
  struct Slice {
    std::string file;
    int a, b;
    Vector6 base;
    std::string header;
  };
  std::vector<Slice> slices;
  for (double z : {-0.15, -0.10, -0.05, 0.0, 0.05, 0.10, 0.15}) {
    Vector6 base = Vector6::Zero();
    base(2) = z;
    char name[64];
    std::snprintf(name, sizeof name, "slice_xy_z%+04.0fmm.csv", z * 1000);
    slices.push_back({name, 0, 1, base, "x_m,y_m"});
  }
  slices.push_back({"slice_xz_y0.csv", 0, 2, Vector6::Zero(), "x_m,z_m"});
  slices.push_back({"slice_yz_x0.csv", 1, 2, Vector6::Zero(), "y_m,z_m"});
  slices.push_back({"slice_roll_pitch.csv", 3, 4, Vector6::Zero(), "roll_rad,pitch_rad"});
  slices.push_back({"slice_x_pitch.csv", 0, 4, Vector6::Zero(), "x_m,pitch_rad"});
  slices.push_back({"slice_y_roll.csv", 1, 3, Vector6::Zero(), "y_m,roll_rad"});
  for (const auto& s : slices) write_csv(dir / s.file, s.header, slice_boundary(model, s.a, s.b, s.base, rays));

  std::string gp = "set terminal pngcairo size 1400,1000 font 'Sans,11'\nset grid\nset size ratio -1\n"
                   "set output 'workspace_xy.png'\n"
                   "set title 'Translational workspace, top view: x-y slices at fixed heights z (cf. thesis Fig. 2-5)'\n"
                   "set xlabel 'x (forward) [m]'\nset ylabel 'y (left) [m]'\nset key outside right\n"
                   "set datafile separator ','\nplot ";
  for (std::size_t i = 0; i < 7; ++i) {
    const std::string z = slices[i].file.substr(10, 5);
    gp += (i ? ", " : "") + report::gp_quote(slices[i].file) + " every ::1 using 1:2 with lines lw 2 title 'z = " +
          std::to_string(int(slices[i].base(2) * 1000)) + " mm'";
  }
  gp += "\nset output 'workspace_vertical.png'\n"
        "set title 'Translational workspace, vertical slices through neutral (cf. thesis Fig. 2-4)'\n"
        "set xlabel 'x or y [m]'\nset ylabel 'z (up, from neutral) [m]'\n"
        "plot 'slice_xz_y0.csv' every ::1 using 1:2 with lines lw 2 title 'x-z plane (y = 0)', "
        "'slice_yz_x0.csv' every ::1 using 1:2 with lines lw 2 title 'y-z plane (x = 0)'\n"
        "set output 'workspace_rotation.png'\nset size noratio\n"
        "set title 'Rotational workspace at the neutral position: roll-pitch slice (yaw = 0)'\n"
        "set xlabel 'roll [deg]'\nset ylabel 'pitch [deg]'\n"
        "plot 'slice_roll_pitch.csv' every ::1 using ($1*180/pi):($2*180/pi) with lines lw 2 title 'roll-pitch'\n"
        "set output 'workspace_tilt_coordination.png'\nset multiplot layout 1,2 title "
        "'Surge with pitch and sway with roll (the combinations tilt coordination uses)'\n"
        "set xlabel 'x [m]'\nset ylabel 'pitch [deg]'\nset title 'x-pitch'\n"
        "plot 'slice_x_pitch.csv' every ::1 using 1:($2*180/pi) with lines lw 2 notitle\n"
        "set xlabel 'y [m]'\nset ylabel 'roll [deg]'\nset title 'y-roll'\n"
        "plot 'slice_y_roll.csv' every ::1 using 1:($2*180/pi) with lines lw 2 notitle\nunset multiplot\n";
  const std::string err = report::run_gnuplot(dir / "workspace.gp", gp);
  if (!err.empty()) std::fprintf(stderr, "motioncue: warning: figures not drawn: %s\n", err.c_str());
  std::printf("slices (CSV) and figures (PNG) written to %s\n", dir.string().c_str());
}

}  // namespace

void add_platform_commands(CLI::App& app) {
  auto* plat = app.add_subcommand("platform", "Commissioning: kinematics, dynamics and workspace of one platform");
  plat->require_subcommand(1);
  auto path = std::make_shared<std::string>();
  plat->add_option("--platform", *path, "Platform file (default: the shipped platforms/default.toml)");

  // --platform may also follow the sub-command (platform ik --platform FILE).
  plat->add_subcommand("ik", "Pose (x_m..yaw_rad) on stdin -> leg lengths, in_workspace, Jacobian condition")
      ->fallthrough()
      ->callback([path] { ik(platform_path(*path)); });
  plat->add_subcommand("fk", "Leg lengths (leg1_length_m..leg6_length_m) on stdin -> pose, status, iterations")
      ->fallthrough()
      ->callback([path] { fk(platform_path(*path)); });
  plat->add_subcommand("id", "Pose, twist and acceleration on stdin -> actuator forces (N, + pushes the platform away)")
      ->fallthrough()
      ->callback([path] { id(platform_path(*path)); });
  auto* ws = plat->add_subcommand("workspace", "Workspace summary on stdout; slices as CSV and PNG in --out");
  auto out = std::make_shared<std::string>();
  ws->add_option("--out", *out, "Folder for the slices (CSV) and figures (PNG)");
  ws->fallthrough();
  ws->callback([path, out] { workspace(platform_path(*path), *out); });
}

}  // namespace motioncue::app
