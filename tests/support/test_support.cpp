#include "support/test_support.hpp"

#include <unistd.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "motioncue/config/platform_config.hpp"
#include "motioncue/kinematics/workspace.hpp"

namespace motioncue::test {

namespace {
int g_random_count = 2000;
}

int random_count() { return g_random_count; }
void set_random_count(int n) { g_random_count = n; }

std::filesystem::path config_dir() { return MOTIONCUE_SOURCE_CONFIG_DIR; }

const PlatformModel& default_platform() {
  static const PlatformModel m = load_platform(config_dir() / "platforms" / "default.toml");
  return m;
}

PlatformPose random_workspace_pose(const PlatformModel& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double d = M_PI / 180.0;
  for (;;) {
    Vector6 q;
    // A box beyond the default platform's axis excursions (x ±0.45, y ±0.41, z −0.31/+0.29 m,
    // roll ±19.8°, pitch −20.1/+21.8°, yaw ±27.8°), so the samples reach every edge of the
    // workspace; rejection keeps the ones inside.
    q << 0.5 * u(rng), 0.45 * u(rng), 0.35 * u(rng), 25 * d * u(rng), 25 * d * u(rng), 32 * d * u(rng);
    const PlatformPose p = PlatformPose::from_xyzrpy(q);
    if (in_workspace(model, p)) return p;
  }
}

SineTrajectory SineTrajectory::random(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SineTrajectory s;
  const Vector6 amp = (Vector6() << 0.08, 0.08, 0.05, 0.08, 0.08, 0.1).finished() * scale;
  for (int k = 0; k < 6; ++k) {
    s.q0(k) = 0.3 * amp(k) * (2 * u(rng) - 1);
    s.a(k) = amp(k) * (0.3 + 0.7 * u(rng));
    s.w(k) = 0.5 + 5.0 * u(rng);
    s.phi(k) = 2 * M_PI * u(rng);
  }
  return s;
}

PlatformMotion SineTrajectory::at(double t) const {
  Vector6 q, qd, qdd;
  for (int k = 0; k < 6; ++k) {
    q(k) = q0(k) + a(k) * std::sin(w(k) * t + phi(k));
    qd(k) = a(k) * w(k) * std::cos(w(k) * t + phi(k));
    qdd(k) = -a(k) * w(k) * w(k) * std::sin(w(k) * t + phi(k));
  }
  PlatformMotion m;
  m.pose = PlatformPose::from_xyzrpy(q);
  const double th = q(4), ps = q(5);
  const Vector3 ez = Vector3::UnitZ();
  const Matrix3 Rz = rot_z(ps), Rzy = rot_z(ps) * rot_y(th);
  const Vector3 ey1 = Rz * Vector3::UnitY(), ex2 = Rzy * Vector3::UnitX();
  const Vector3 w_zy = qd(5) * ez + qd(4) * ey1;  // angular velocity of the frame Rz·Ry
  const Vector3 omega = w_zy + qd(3) * ex2;
  const Vector3 al = qdd(5) * ez + qdd(4) * ey1 + qd(4) * (qd(5) * ez).cross(ey1) + qdd(3) * ex2 +
                     qd(3) * w_zy.cross(ex2);
  m.twist << qd.head<3>(), omega;
  m.acceleration << qdd.head<3>(), al;
  return m;
}

namespace {
// Positions (in {B}) of the lower and upper CG of each leg, and the leg directions.
struct LegPositions {
  LegPoints lower, upper, dir;
};
LegPositions leg_positions(const PlatformModel& model, const PlatformPose& pose) {
  LegPositions lp;
  const auto& p = model.params();
  for (std::size_t i = 0; i < kLegs; ++i) {
    const Vector3 P = pose.R_BP * model.platform_joint(i) + pose.p_NoPo_B + model.p_BoNo_B();
    const Vector3 S = P - model.base_joint(i);
    const Vector3 s = S.normalized();
    lp.dir[i] = s;
    lp.lower[i] = model.base_joint(i) + p.lower.cg_distance * s;
    lp.upper[i] = P - p.upper.cg_distance * s;
  }
  return lp;
}
}  // namespace

double potential_energy(const PlatformModel& model, const PlatformPose& pose) {
  const auto& p = model.params();
  const double g = p.gravity;
  const Vector3 cg = pose.p_NoPo_B + model.p_BoNo_B() + pose.R_BP * p.payload.p_PoPcm_P;
  double V = p.payload.mass * g * cg.z();
  const LegPositions lp = leg_positions(model, pose);
  for (std::size_t i = 0; i < kLegs; ++i)
    V += p.lower.mass * g * lp.lower[i].z() + p.upper.mass * g * lp.upper[i].z();
  return V;
}

double mechanical_energy(const PlatformModel& model, const SineTrajectory& traj, double t) {
  const auto& p = model.params();
  const PlatformMotion m = traj.at(t);
  // Payload: analytic twist.
  const Vector3 c = m.pose.R_BP * p.payload.p_PoPcm_P;
  const Vector3 w = m.twist.tail<3>();
  const Vector3 vcg = m.twist.head<3>() + w.cross(c);
  const Matrix3 I = m.pose.R_BP * p.payload.I_Pcm_P * m.pose.R_BP.transpose();
  double T = 0.5 * p.payload.mass * vcg.squaredNorm() + 0.5 * w.dot(I * w);
  // Legs: 4th-order central differences of positions and directions.
  const double h = 1e-4;
  const LegPositions a2 = leg_positions(model, traj.at(t - 2 * h).pose);
  const LegPositions a1 = leg_positions(model, traj.at(t - h).pose);
  const LegPositions b1 = leg_positions(model, traj.at(t + h).pose);
  const LegPositions b2 = leg_positions(model, traj.at(t + 2 * h).pose);
  const LegPositions c0 = leg_positions(model, m.pose);
  const auto d = [&](const Vector3& m2, const Vector3& m1, const Vector3& p1, const Vector3& p2) {
    return Vector3((m2 - 8 * m1 + 8 * p1 - p2) / (12 * h));
  };
  for (std::size_t i = 0; i < kLegs; ++i) {
    const Vector3 vl = d(a2.lower[i], a1.lower[i], b1.lower[i], b2.lower[i]);
    const Vector3 vu = d(a2.upper[i], a1.upper[i], b1.upper[i], b2.upper[i]);
    const Vector3 sd = d(a2.dir[i], a1.dir[i], b1.dir[i], b2.dir[i]);
    const Vector3 W = c0.dir[i].cross(sd);  // angular velocity of a non-spinning leg
    T += 0.5 * p.lower.mass * vl.squaredNorm() + 0.5 * p.lower.inertia_tta(0) * W.squaredNorm();
    T += 0.5 * p.upper.mass * vu.squaredNorm() + 0.5 * p.upper.inertia_tta(0) * W.squaredNorm();
  }
  return T + potential_energy(model, m.pose);
}

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "motioncue_test_XXXXXX").string();
  const char* p = ::mkdtemp(tmpl.data());
  path = p ? p : "";
}
TempDir::~TempDir() {
  std::error_code ec;
  if (!path.empty()) std::filesystem::remove_all(path, ec);
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

CommandRun run_command(const std::string& command, const std::filesystem::path& dir, const std::string& input) {
  write_file(dir / "stdin.txt", input);
  const std::string cmd = command + " < '" + (dir / "stdin.txt").string() + "' 2> '" + (dir / "stderr.txt").string() + "'";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run: " + cmd);
  CommandRun r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = read_file(dir / "stderr.txt");
  return r;
}

std::string shipped_engine_text() {
  std::string text = read_file(config_dir() / "motioncue.toml");
  for (const char* f : {"platforms/default.toml", "cueing/default.toml", "vehicles/passenger_car.toml",
                        "servo/default.toml"}) {
    const std::string q = std::string("\"") + f + "\"";
    const auto pos = text.find(q);
    if (pos == std::string::npos) throw std::runtime_error(std::string("motioncue.toml does not name ") + f);
    text.replace(pos, q.size(), "\"" + (config_dir() / f).string() + "\"");
  }
  return text;
}

int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  if (pos == std::string::npos) return 0;
  return 1 + int(std::count(text.begin(), text.begin() + long(pos), '\n'));
}

}  // namespace motioncue::test
