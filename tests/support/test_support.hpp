#pragma once
// Test helpers: the shipped platform, seeded random poses, an analytic smooth trajectory,
// and an energy model written independently of the inverse dynamics.

#include <filesystem>
#include <random>
#include <string>

#include "motioncue/kinematics/pose.hpp"
#include "motioncue/platform_model.hpp"
#include "support/random_count.hpp"

namespace motioncue::test {

/// The source tree's config folder (tests may read the shipped files directly).
std::filesystem::path config_dir();
/// config/platforms/default.toml, loaded once.
const PlatformModel& default_platform();

/// A uniformly random pose within ±(0.5 m, 0.45 m, 0.35 m, 25°, 25°, 32°) that lies in
/// the workspace (rejection sampling).
PlatformPose random_workspace_pose(const PlatformModel& model, std::mt19937_64& rng);

/// Smooth trajectory q(t) = q0 + a·sin(w t + phi) in xyzrpy with analytic twist and
/// acceleration in {B} (angular velocity from the z-y-x Euler rates).
struct SineTrajectory {
  Vector6 q0 = Vector6::Zero(), a = Vector6::Zero(), w = Vector6::Zero(), phi = Vector6::Zero();
  static SineTrajectory random(std::mt19937_64& rng, double scale = 1.0);
  PlatformMotion at(double t) const;
};

/// Total mechanical energy (J) of platform plus the twelve leg parts, kinetic plus
/// potential, at time t of `traj`. Velocities of the leg parts come from central
/// differences of their positions and directions (not from the dynamics' formulas).
double mechanical_energy(const PlatformModel& model, const SineTrajectory& traj, double t);

/// Total potential energy (J) at a pose.
double potential_energy(const PlatformModel& model, const PlatformPose& pose);

/// A temporary folder removed at scope exit.
struct TempDir {
  TempDir();
  ~TempDir();
  std::filesystem::path path;
};

std::string read_file(const std::filesystem::path& p);
void write_file(const std::filesystem::path& p, const std::string& text);

/// A finished command: exit status (−1 when it did not exit normally), stdout, stderr.
struct CommandRun {
  int status = -1;
  std::string out, err;
};
/// Runs `command` through the shell with `input` on stdin; `dir` holds the stdin and
/// stderr files (stdin.txt, stderr.txt). Throws std::runtime_error if it cannot start.
CommandRun run_command(const std::string& command, const std::filesystem::path& dir, const std::string& input = "");

/// config/motioncue.toml with its file paths made absolute, so that a copy of it (with
/// changes) loads from any folder.
std::string shipped_engine_text();
/// 1-based line of the first occurrence of `needle` in `text` (0 if absent).
int line_of(const std::string& text, const std::string& needle);

}  // namespace motioncue::test
