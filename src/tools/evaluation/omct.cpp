#include "motioncue/tools/omct.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include <unsupported/Eigen/MatrixFunctions>

#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/cueing/simulator_cue.hpp"
#include "motioncue/smoothstep.hpp"
#include "motioncue/vehicle/input_conditioning.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

namespace {

using cd = std::complex<double>;
constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Input amplitudes (docs/evaluation.md): rotations 2° up to 2.86 rad/s, then a constant
// rate amplitude of 0.1 rad/s (5.7°/s); accelerations constant.
const std::vector<OmctTest> kTests = {
    {"pitch", OmctAxis::Pitch, OmctAxis::Pitch, 2.0 * kDeg, 0.1},
    {"roll", OmctAxis::Roll, OmctAxis::Roll, 2.0 * kDeg, 0.1},
    {"yaw", OmctAxis::Yaw, OmctAxis::Yaw, 2.0 * kDeg, 0.1},
    {"surge", OmctAxis::Surge, OmctAxis::Surge, 0.3, kInf},
    {"sway", OmctAxis::Sway, OmctAxis::Sway, 0.3, kInf},
    {"heave", OmctAxis::Heave, OmctAxis::Heave, 0.5, kInf},
    {"pitch_to_surge", OmctAxis::Pitch, OmctAxis::Surge, 2.0 * kDeg, 0.1},
    {"roll_to_sway", OmctAxis::Roll, OmctAxis::Sway, 2.0 * kDeg, 0.1},
    {"surge_to_pitch", OmctAxis::Surge, OmctAxis::Pitch, 0.3, kInf},
    {"sway_to_roll", OmctAxis::Sway, OmctAxis::Roll, 0.3, kInf},
};

int axis_index(OmctAxis a) noexcept {
  switch (a) {
    case OmctAxis::Roll: case OmctAxis::Surge: return 0;
    case OmctAxis::Pitch: case OmctAxis::Sway: return 1;
    case OmctAxis::Yaw: case OmctAxis::Heave: return 2;
  }
  return 0;
}

// The vehicle state of input `a` at amplitude A, frequency w, time t; `u` receives the
// input value (angle or acceleration). The sinusoid fades in over `ramp` seconds with a
// quintic smoothstep h(t), so that the input, its rate and its acceleration all start at
// zero (a bare sine's rate would jump at t = 0 and its impulse send the guard into action):
//   x = A h sin ωt,  ẋ = A (ḣ sin ωt + h ω cos ωt),  ẍ = A (ḧ sin ωt + 2 ḣ ω cos ωt − h ω² sin ωt).
VehicleState excite(OmctAxis a, double A, double w, double t, double ramp, bool tilt_gravity, double& u) noexcept {
  SmoothstepPoint fade{1.0, 0.0, 0.0};
  if (t < ramp) fade = quintic_smoothstep(t, ramp);
  const double h = fade.value, hd = fade.rate, hdd = fade.acceleration;
  const double sn = std::sin(w * t), cs = std::cos(w * t);
  const double x = A * h * sn, xd = A * (hd * sn + h * w * cs), xdd = A * (hdd * sn + 2.0 * hd * w * cs - h * w * w * sn);
  VehicleState v;
  v.time = t;
  v.has_angular_acceleration = true;
  const int k = axis_index(a);
  if (is_rotation(a)) {
    v.w_IV_V(k) = xd;  // single-axis rotation: the body rate is the Euler rate
    v.dw_IV_V(k) = xdd;
    if (tilt_gravity && a == OmctAxis::Roll) v.roll = x;
    if (tilt_gravity && a == OmctAxis::Pitch) v.pitch = x;
  } else {
    v.a_IVo_V(k) = x;
  }
  u = x;
  return v;
}

double output_of(OmctAxis a, const PlatformMotion& m, const HeadMotion& h) noexcept {
  if (is_rotation(a)) return rpy_from_rotation(m.pose.R_BP)(axis_index(a));
  return h.f_H(axis_index(a));
}

// What acted this tick on the commanded motion (cueing) and in total (whole).
void tick_limits(const Engine& e, std::uint32_t& cueing, std::uint32_t& whole) noexcept {
  const EngineOutput& o = e.output();
  const WashoutParams& p = e.params().washout;
  std::uint32_t c = 0, w = 0;
  const std::uint32_t f = o.status.flags;
  if (f & kEngineInputLimited) c |= kOmctInputLimited;
  if (f & kEngineInputSpike) c |= kOmctInputSpike;
  if (f & kEngineGuardActive) c |= kOmctGuard;
  if (f & (kEngineFkFailed | kEngineDynamicsSingular)) c |= kOmctEngineError;
  if (f & kEnginePlantFailed) w |= kOmctEngineError;
  if (f & (kEngineCurrentSaturated | kEnginePressureSaturated | kEngineSupplyLow | kEngineEndStop)) w |= kOmctSaturated;
  if (const MpcCueing* mpc = e.mpc()) {  // the MPC: its own limits instead of the washout's blocks
    if (mpc->constrained_this_tick()) c |= kOmctMpcConstraint;
    if (f & (kEngineMpcLate | kEngineMpcFailed)) c |= kOmctMpcSolve;
    cueing |= c;
    whole |= c | w;
    return;
  }
  const Vector3 f_dev = o.cue_input.f_H - Vector3(0.0, 0.0, p.gravity);
  for (int k = 0; k < 3; ++k) {
    const double lin_f = p.translational[std::size_t(k)].scaling.gain * f_dev(k);
    const double lin_w = p.rotational[std::size_t(k)].scaling.gain * o.cue_input.w_H(k);
    if (std::abs(o.washout.f_scaled(k) - lin_f) > 1e-9 * std::abs(lin_f) + 1e-12 ||
        std::abs(o.washout.w_scaled(k) - lin_w) > 1e-9 * std::abs(lin_w) + 1e-12)
      c |= kOmctScaling;
  }
  if (o.washout.tilt_rate_limited) c |= kOmctTiltRate;
  if (std::abs(o.washout.rpy_tilt.y()) >= 0.95 * p.tilt[0].max_angle ||
      std::abs(o.washout.rpy_tilt.x()) >= 0.95 * p.tilt[1].max_angle)
    c |= kOmctTiltAngle;
  cueing |= c;
  whole |= c | w;
}

// Single-bin DFT at ω over one block with the block mean removed:
// X = Σ x e^{−jωt} − (Σx / n) Σ e^{−jωt}.
struct Bin {
  cd sum_xe{0.0, 0.0}, sum_e{0.0, 0.0};
  double sum_x = 0.0;
  long n = 0;
  void add(double x, cd e) noexcept {
    sum_xe += x * e;
    sum_e += e;
    sum_x += x;
    ++n;
  }
  cd value() const noexcept { return sum_xe - (sum_x / double(n)) * sum_e; }
};

bool close(cd a, cd b, double tol) noexcept { return std::abs(a - b) <= tol * std::abs(a) + 1e-300; }

}  // namespace

double omct_frequency(int k) { return std::pow(10.0, -1.0 + 0.2 * k); }

const char* omct_input_name(OmctAxis a) noexcept {
  switch (a) {
    case OmctAxis::Roll: return "vehicle_roll_rad";
    case OmctAxis::Pitch: return "vehicle_pitch_rad";
    case OmctAxis::Yaw: return "vehicle_yaw_rad";
    case OmctAxis::Surge: return "vehicle_ax_mps2";
    case OmctAxis::Sway: return "vehicle_ay_mps2";
    case OmctAxis::Heave: return "vehicle_az_mps2";
  }
  return "unknown";
}

const char* omct_output_name(OmctAxis a) noexcept {
  switch (a) {
    case OmctAxis::Roll: return "head_roll_rad";
    case OmctAxis::Pitch: return "head_pitch_rad";
    case OmctAxis::Yaw: return "head_yaw_rad";
    case OmctAxis::Surge: return "head_fx_mps2";
    case OmctAxis::Sway: return "head_fy_mps2";
    case OmctAxis::Heave: return "head_fz_mps2";
  }
  return "unknown";
}

double OmctTest::amplitude_at(double omega) const noexcept { return std::min(amplitude, rate_amplitude / omega); }

const std::vector<OmctTest>& omct_tests() { return kTests; }

const OmctTest& omct_test(const std::string& name) {
  std::string all;
  for (const OmctTest& t : kTests) {
    if (name == t.name) return t;
    all += (all.empty() ? "" : ", ") + std::string(t.name);
  }
  throw ConfigError("", 0, "--tests", "'" + name + "' is not an OMCT test; the tests are " + all);
}

std::string omct_limit_names(std::uint32_t flags) {
  static const std::pair<std::uint32_t, const char*> kNames[] = {
      {kOmctInputLimited, "input_limit"}, {kOmctScaling, "scaling"},     {kOmctTiltRate, "tilt_rate"},
      {kOmctTiltAngle, "tilt_angle"},     {kOmctGuard, "guard"},         {kOmctSaturated, "saturated"},
      {kOmctEngineError, "engine_error"}, {kOmctUnsteady, "unsteady"},  {kOmctMpcConstraint, "mpc_constraint"},
      {kOmctMpcSolve, "mpc_solve"},      {kOmctInputSpike, "input_spike"}};
  std::string s;
  for (const auto& [bit, name] : kNames)
    if (flags & bit) s += (s.empty() ? "" : "+") + std::string(name);
  return s.empty() ? "none" : s;
}

OmctOptions OmctOptions::short_run() {
  OmctOptions o;
  o.settle = 10.0;
  o.ramp = 3.0;
  o.cycles = 1;
  o.min_block = 1.0;
  o.tolerance = 1e-3;
  o.whole_tolerance = 1e-3;
  o.max_blocks = 10;  // the whole chain at 15.85 rad/s with the input low-pass settles in 5-9 blocks (to 0.1 %)
  return o;
}

void OmctOptions::validate() const {
  const auto fail = [](const char* flag, double v, const char* allowed) {
    char b[64];
    std::snprintf(b, sizeof b, "%g", v);
    throw ConfigError("", 0, flag, std::string("is ") + b + "; must be " + allowed);
  };
  if (!(settle >= 0.0 && settle <= 3600.0)) fail("--settle-s", settle, "in [0, 3600] s");
  if (!(cycles >= 1 && cycles <= 1000)) fail("--cycles", cycles, "in [1, 1000]");
  if (!(min_block >= 0.0 && min_block <= 3600.0)) fail("--min-block-s", min_block, "in [0, 3600] s");
  if (!(tolerance > 0.0 && tolerance < 1.0)) fail("--tolerance", tolerance, "in (0, 1)");
  if (!(whole_tolerance > 0.0 && whole_tolerance < 1.0)) fail("--whole-tolerance", whole_tolerance, "in (0, 1)");
  if (!(max_blocks >= 2 && max_blocks <= 1000)) fail("--max-blocks", max_blocks, "in [2, 1000]");
  if (!(input_delay >= 0.0 && input_delay <= 10.0)) fail("--input-delay-ms", input_delay * 1e3, "in [0, 10000] ms");
  if (!(ramp >= 0.0 && ramp <= settle)) fail("--ramp-s", ramp, "in [0, settle] s (the fade-in ends before the measurement)");
}

EngineConfig omct_engine_config(const EngineConfig& config) {
  EngineConfig c = config;
  c.vehicle.p_VoH_V.setZero();  // the OMCT's input is defined at the driver's head
  c.leg_forces = false;          // it measures motion; the plant, when on, still gets its forces
  return c;
}

OmctPoint run_omct_point(const EngineConfig& config, const OmctTest& test, double omega, const OmctOptions& opt) {
  opt.validate();
  if (!(omega > 0.0 && std::isfinite(omega))) throw ConfigError("", 0, "frequency_radps", "must be > 0");
  const EngineConfig c = omct_engine_config(config);
  Engine engine(c);
  const double dt = c.dt, g = c.washout.gravity;
  const long delay = std::lround(opt.input_delay / dt);
  std::vector<VehicleState> ring(std::size_t(delay + 1));  // ring[i % (delay + 1)]: the sample of tick i
  OmctPoint r;
  r.test = &test;
  r.omega = omega;
  r.amplitude = test.amplitude_at(omega);
  r.has_whole = c.plant_enabled;
  const double period = 2.0 * M_PI / omega;
  const double block_periods = std::max(double(opt.cycles), std::ceil(opt.min_block / period - 1e-9));
  const long n_block = std::max(2L, std::lround(block_periods * period / dt));
  const long n_settle = std::lround(opt.settle / dt);
  Bin u_bin, c_bin, w_bin;
  cd prev_c, prev_w;
  bool steady_c = false, steady_w = !r.has_whole;
  long i = 0;
  for (int block = 0; block < opt.max_blocks && !(steady_c && steady_w); ++block) {
    const long end = n_settle + long(block + 1) * n_block;
    u_bin = Bin{};
    c_bin = Bin{};
    w_bin = Bin{};
    while (i < end) {
      ++i;
      const double t = double(i) * dt;
      double u = 0.0;
      ring[std::size_t(i % (delay + 1))] = excite(test.input, r.amplitude, omega, t, opt.ramp, opt.rotation_tilts_gravity, u);
      // With a delay of d ticks the engine gets the sample of tick i − d (rest before the start).
      VehicleState in = i > delay ? ring[std::size_t((i - delay) % (delay + 1))] : VehicleState{};
      in.time = t;
      engine.step(in);
      engine.solve_cueing();  // MPC: inline, its plan applies `delay` ticks later
      tick_limits(engine, r.cueing_limits, r.whole_limits);
      if (i <= n_settle) continue;
      const EngineOutput& o = engine.output();
      const cd e = std::polar(1.0, -omega * t);
      u_bin.add(u, e);
      c_bin.add(output_of(test.output, o.command, simulator_head_motion(o.command, c.washout.p_PoH_P, g)), e);
      w_bin.add(output_of(test.output, o.actual, o.simulator_head), e);
    }
    const cd U = u_bin.value();
    const cd Hc = c_bin.value() / U, Hw = w_bin.value() / U;
    if (block > 0) {
      steady_c = close(Hc, prev_c, opt.tolerance);
      if (r.has_whole) steady_w = close(Hw, prev_w, opt.whole_tolerance);
    }
    prev_c = Hc;
    prev_w = Hw;
    r.blocks = block + 1;
  }
  r.cueing = prev_c;
  r.whole = r.has_whole ? prev_w : prev_c;
  if (!steady_c) r.cueing_limits |= kOmctUnsteady;
  if (!steady_c || !steady_w) r.whole_limits |= kOmctUnsteady;
  r.simulated = double(i) * dt;
  return r;
}

std::vector<OmctPoint> run_omct(const EngineConfig& config, const std::vector<OmctTest>& tests,
                                const OmctOptions& options, int jobs) {
  options.validate();
  Engine probe(omct_engine_config(config));  // configuration errors surface here, once
  (void)probe;
  std::vector<std::pair<const OmctTest*, int>> work;
  for (const OmctTest& t : tests)
    for (int k = 0; k < kOmctFrequencies; ++k) work.push_back({&t, k});
  std::vector<OmctPoint> results(work.size());
  std::vector<std::string> errors(work.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t n; (n = next.fetch_add(1)) < work.size();) {
      try {
        results[n] = run_omct_point(config, *work[n].first, omct_frequency(work[n].second), options);
      } catch (const std::exception& e) {
        errors[n] = e.what();
      }
    }
  };
  const unsigned n_threads = std::min<unsigned>(
      unsigned(work.size()), jobs > 0 ? unsigned(jobs) : std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < n_threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (std::size_t n = 0; n < work.size(); ++n)
    if (!errors[n].empty()) throw std::runtime_error(std::string("OMCT ") + work[n].first->name + ": " + errors[n]);
  return results;
}

std::complex<double> omct_linear_response(const ClassicalWashout& w, const OmctTest& test, double omega,
                                          const OmctOptions& options, const InputConditioning* input) {
  const WashoutParams& p = w.params();
  const double g = p.gravity, G = options.rotation_tilts_gravity ? g : 0.0;
  const cd jw(0.0, omega);
  // The translational channel's acceleration output (2) per unit input, and per unit
  // specific-force deviation (with the scaling gain).
  const auto Tf = [&](int a) { return w.translational_filter(a).response(2, omega); };
  const auto T = [&](int a) { return p.translational[std::size_t(a)].scaling.gain * Tf(a); };
  // Simulator Euler angle per unit vehicle angle: the channel integrates the Euler rate,
  // whose samples are jω times the angle's.
  const auto R = [&](int a) { return p.rotational[std::size_t(a)].scaling.gain * w.rotational_filter(a).response(0, omega) * jw; };
  // Tilt-coordination angle per unit (m/s²) specific-force deviation, before the sign and
  // the 1/g: scaling gain × tilt gain × low-pass × smoothing.
  const auto LS = [&](int a) {
    return p.translational[std::size_t(a)].scaling.gain * p.tilt[std::size_t(a)].gain *
           w.tilt_lowpass(a).response(0, omega) * w.tilt_smoothing(a).response(0, omega);
  };
  // The vehicle at the head, per unit input: specific-force deviation and rotation angle.
  cd df[3] = {0.0, 0.0, 0.0}, ang[3] = {0.0, 0.0, 0.0};
  switch (test.input) {
    case OmctAxis::Roll: df[1] = G; ang[0] = 1.0; break;     // f_y = g sin φ
    case OmctAxis::Pitch: df[0] = -G; ang[1] = 1.0; break;   // f_x = −g sin θ
    case OmctAxis::Yaw: ang[2] = 1.0; break;
    case OmctAxis::Surge: df[0] = 1.0; break;
    case OmctAxis::Sway: df[1] = 1.0; break;
    case OmctAxis::Heave: df[2] = 1.0; break;
  }
  if (input)  // the input conditioning's low-passes, per axis
    for (int k = 0; k < 3; ++k) df[k] *= input->force_response(k, omega), ang[k] *= input->rate_response(k, omega);
  // The simulator, linearised about neutral: attitude (HP + tilt), head acceleration,
  // specific force f = Rᵀ(a + g ẑ) ≈ (a_x − g θ, a_y + g φ, a_z + g).
  const cd roll = R(0) * ang[0] + LS(1) * df[1] / g;
  const cd pitch = R(1) * ang[1] - LS(0) * df[0] / g;
  const cd yaw = R(2) * ang[2];
  // The translational channel's input is R_IS·f₁, plus R_IS·g ẑ − g ẑ ≈ g (θ, −φ, 0) in
  // Reid & Nahon's frame (with this step's attitude, so no delay between the channels).
  cd a[3] = {T(0) * df[0], T(1) * df[1], T(2) * df[2]};
  if (p.translational_frame == TranslationalFrame::ReidNahon) {
    a[0] += Tf(0) * g * pitch;
    a[1] -= Tf(1) * g * roll;
  }
  cd H = 0.0;
  switch (test.output) {
    case OmctAxis::Roll: H = roll; break;
    case OmctAxis::Pitch: H = pitch; break;
    case OmctAxis::Yaw: H = yaw; break;
    case OmctAxis::Surge: H = a[0] - g * pitch; break;
    case OmctAxis::Sway: H = a[1] + g * roll; break;
    case OmctAxis::Heave: H = a[2]; break;
  }
  const long delay = std::lround(options.input_delay / w.dt());
  return H * std::polar(1.0, -omega * double(delay) * w.dt());
}

// ---- the linear model of either algorithm ----------------------------------------------------

struct OmctLinearModel::Mpc {
  using Mat = Eigen::MatrixXd;
  using CMat = Eigen::MatrixXcd;
  MpcCueing::LinearLaw law;
  Mat AD, BD, Arest_step, Brest_step;  // ZOH over the delay and over the rest of the step
  std::vector<Mat> Atau, Btau;         // ZOH over τ = 1..m ticks
  Mat Phiv1, Gav1, Gbv1, PhivD, GavD;  // vehicle vestibular: FOH at one tick; held input over the delay
  double g;

  static void zoh(const Mat& A, const Mat& B, double T, Mat& Phi, Mat& Gam) {
    const Eigen::Index n = A.rows(), m = B.cols();
    Mat M = Mat::Zero(n + m, n + m);
    M.topLeftCorner(n, n) = A * T;
    M.topRightCorner(n, m) = B * T;
    const Mat X = M.exp();
    Phi = X.topLeftCorner(n, n);
    Gam = X.topRightCorner(n, m);
  }
  // MIMO first-order hold: exp([[A T, B T, 0], [0, 0, I], [0, 0, 0]]).
  static void foh(const Mat& A, const Mat& B, double T, Mat& Phi, Mat& Ga, Mat& Gb) {
    const Eigen::Index n = A.rows(), m = B.cols();
    Mat G = Mat::Zero(n + 2 * m, n + 2 * m);
    G.topLeftCorner(n, n) = A * T;
    G.block(0, n, n, m) = B * T;
    G.block(n, n + m, m, m) = Mat::Identity(m, m);
    const Mat X = G.exp();
    Phi = X.topLeftCorner(n, n);
    Ga = X.block(0, n, n, m);
    Gb = X.block(0, n + m, n, m);
  }

  Mpc(const MpcCueing& mpc, double gravity) : law(mpc.linear_law()), g(gravity) {
    const int m = law.step_ticks, D = law.delay_ticks;
    const double dt = law.dt;
    zoh(law.A, law.B, D * dt, AD, BD);
    zoh(law.A, law.B, (m - D) * dt, Arest_step, Brest_step);
    for (int t = 1; t <= m; ++t) {
      Mat P, G;
      zoh(law.A, law.B, t * dt, P, G);
      Atau.push_back(P);
      Btau.push_back(G);
    }
    foh(law.Av, law.Bv, dt, Phiv1, Gav1, Gbv1);
    Mat Gb_unused;
    foh(law.Av, law.Bv, D * dt, PhivD, GavD, Gb_unused);
  }

  // Output phasor per unit input: `input` (6: f_x, f_y, f_z deviations, ω) and `out` (1 × 33).
  std::complex<double> response(const Eigen::Matrix<std::complex<double>, 6, 1>& U, const Eigen::RowVectorXd& out,
                                double omega) const {
    using cd = std::complex<double>;
    const int m = law.step_ticks, D = law.delay_ticks;
    const double dt = law.dt, Ts = law.step;
    const cd z = std::polar(1.0, omega * Ts), z1 = std::polar(1.0, omega * dt);
    const Eigen::Index nx = law.A.rows(), nv = law.Av.rows();
    // The vehicle's vestibular state at the step instants (1 kHz FOH, steady state).
    const CMat Xv = (z1 * CMat::Identity(nv, nv) - Phiv1.cast<cd>())
                        .partialPivLu()
                        .solve((Gav1 - Gbv1).cast<cd>() * U + z1 * Gbv1.cast<cd>() * U);
    const Eigen::Matrix<cd, Eigen::Dynamic, 1> Xv_hat = PhivD.cast<cd>() * Xv + GavD.cast<cd>() * U;
    // Unknowns [X (nx); J (6)]:
    //   (z I − A_r A_D) X − (A_r B_D / z + B_r) J = 0
    //   −K_x A_D X + (I − K_x B_D / z) J = K_v X̂_v + K_u U
    const Eigen::Index n = nx + 6;
    CMat S = CMat::Zero(n, n);
    Eigen::Matrix<cd, Eigen::Dynamic, 1> rhs = Eigen::Matrix<cd, Eigen::Dynamic, 1>::Zero(n);
    const Mat ArAD = Arest_step * AD;
    S.topLeftCorner(nx, nx) = z * CMat::Identity(nx, nx) - ArAD.cast<cd>();
    S.topRightCorner(nx, 6) = -((Arest_step * BD).cast<cd>() / z + Brest_step.cast<cd>());
    S.bottomLeftCorner(6, nx) = -(law.Kx * AD).cast<cd>();
    S.bottomRightCorner(6, 6) = CMat::Identity(6, 6) - (law.Kx * BD).cast<cd>() / z;
    rhs.tail(6) = law.Kv.cast<cd>() * Xv_hat + law.Ku.cast<cd>() * U;
    if (law.trend_a > 0.0) {
      // The trend of the request's sample: the difference over a step, twice low-passed.
      const double a = law.trend_a;
      const cd lp = a / (1.0 - (1.0 - a) / z);
      rhs.tail(6) += law.Kr.cast<cd>() * (lp * lp * (1.0 - 1.0 / z) / Ts * U);
    }
    const Eigen::Matrix<cd, Eigen::Dynamic, 1> sol = S.partialPivLu().solve(rhs);
    const auto X = sol.head(nx);
    const auto J = sol.tail(6);
    // The output at the step's ticks: the previous plan's jerk up to the delay, then this one's.
    cd sum = 0.0;
    const Eigen::Matrix<cd, Eigen::Dynamic, 1> xD = AD.cast<cd>() * X + BD.cast<cd>() * J / z;
    for (int t = 1; t <= m; ++t) {
      Eigen::Matrix<cd, Eigen::Dynamic, 1> xt;
      if (t <= D)
        xt = Atau[std::size_t(t - 1)].cast<cd>() * X + Btau[std::size_t(t - 1)].cast<cd>() * J / z;
      else
        xt = Atau[std::size_t(t - D - 1)].cast<cd>() * xD + Btau[std::size_t(t - D - 1)].cast<cd>() * J;
      sum += (out.cast<cd>() * xt)(0) * std::polar(1.0, -omega * t * dt);
    }
    return sum / double(m);
  }
};

OmctLinearModel::OmctLinearModel(const EngineParams& config) : dt_(config.dt) {
  EngineConfig from_params;
  static_cast<EngineParams&>(from_params) = config;  // no files: built in code
  const EngineConfig c = omct_engine_config(from_params);
  if (c.cueing == CueingAlgorithm::Mpc) {
    const MpcCueing mpc(c.mpc, c.washout, c.platform, c.guard, c.dt, c.cueing_delay_ticks);
    mpc_ = std::make_unique<Mpc>(mpc, c.washout.gravity);
  } else {
    washout_ = std::make_unique<ClassicalWashout>(c.washout, c.dt);
  }
  input_ = std::make_unique<InputConditioning>(c.input, c.dt, c.washout.gravity);
}

OmctLinearModel::~OmctLinearModel() = default;

std::complex<double> OmctLinearModel::response(const OmctTest& test, double omega, const OmctOptions& options) const {
  if (washout_) return omct_linear_response(*washout_, test, omega, options, input_.get());
  const double g = mpc_->g, G = options.rotation_tilts_gravity ? g : 0.0;
  using cd = std::complex<double>;
  const cd jw(0.0, omega);
  // The vehicle input per unit test input: specific-force deviation and body rate.
  Eigen::Matrix<cd, 6, 1> U = Eigen::Matrix<cd, 6, 1>::Zero();
  switch (test.input) {
    case OmctAxis::Roll: U[1] = G, U[3] = jw; break;    // f_y = g φ, ω_x = φ̇
    case OmctAxis::Pitch: U[0] = -G, U[4] = jw; break;  // f_x = −g θ, ω_y = θ̇
    case OmctAxis::Yaw: U[5] = jw; break;
    case OmctAxis::Surge: U[0] = 1.0; break;
    case OmctAxis::Sway: U[1] = 1.0; break;
    case OmctAxis::Heave: U[2] = 1.0; break;
  }
  for (int k = 0; k < 3; ++k) U[k] *= input_->force_response(k, omega), U[k + 3] *= input_->rate_response(k, omega);
  // The output: an attitude angle of the model state, or its linearised specific force.
  Eigen::RowVectorXd out = Eigen::RowVectorXd::Zero(mpc_->law.A.rows());
  switch (test.output) {
    case OmctAxis::Roll: out[9] = 1.0; break;
    case OmctAxis::Pitch: out[12] = 1.0; break;
    case OmctAxis::Yaw: out[15] = 1.0; break;
    case OmctAxis::Surge: out = mpc_->law.C_in.row(0); break;
    case OmctAxis::Sway: out = mpc_->law.C_in.row(1); break;
    case OmctAxis::Heave: out = mpc_->law.C_in.row(2); break;
  }
  const cd H = mpc_->response(U, out, omega);
  const long delay = std::lround(options.input_delay / dt_);
  return H * std::polar(1.0, -omega * double(delay) * dt_);
}

}  // namespace motioncue
