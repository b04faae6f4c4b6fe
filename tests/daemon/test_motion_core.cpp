// What the platform does in each state: the engage and park ramps, the fades, determinism.
#include <catch2/catch.hpp>

#include <algorithm>

#include "motioncue/config/parse_count.hpp"
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/daemon/input_conditioner.hpp"
#include "motioncue/daemon/message_auth.hpp"
#include "motioncue/daemon/motion_core.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

namespace {
struct Setup {
  DaemonConfig dc = load_daemon_config(test::config_dir() / "motioncue.toml");
  EngineConfig ec = dc.engine;
  DaemonParams dp = dc.daemon;
};
}  // namespace

TEST_CASE("motion core: the engage ramp is minimum-jerk from park to neutral, inside the limits", "[daemon][core]") {
  Setup s;
  MotionCore core(s.ec, s.dp);
  CHECK(core.at_park());
  const auto& lim = core.engine().platform().limits();
  VehicleState none;
  double vmax = 0, amax = 0;
  LegVector prev_v = LegVector::Zero();
  int ticks = 0;
  while (!core.ramp_done() || ticks == 0) {
    core.step(BaseState::Engaging, 0.0, none, false);
    const LegState& c = core.engine().output().legs_command;
    vmax = std::max(vmax, c.velocity.cwiseAbs().maxCoeff());
    amax = std::max(amax, c.acceleration.cwiseAbs().maxCoeff());
    CHECK((c.velocity - prev_v).cwiseAbs().maxCoeff() <= lim.leg_acceleration_max * s.ec.dt);
    prev_v = c.velocity;
    REQUIRE(++ticks < 10000);
  }
  const LegState& c = core.engine().output().legs_command;
  CHECK((c.length - core.engine().platform().neutral_lengths()).cwiseAbs().maxCoeff() < 1e-4);
  // Minimum jerk over T: peak velocity 1.875 ΔL/T, peak acceleration 5.77 ΔL/T².
  const double dL = (core.engine().platform().neutral_lengths().array() - s.dp.park_length).abs().maxCoeff();
  CHECK(vmax == Approx(1.875 * dL / s.dp.engage_time).epsilon(0.02));
  CHECK(amax == Approx(5.7735 * dL / (s.dp.engage_time * s.dp.engage_time)).epsilon(0.05));
  CHECK(ticks * s.ec.dt == Approx(s.dp.engage_time).margin(0.05));
  CHECK_FALSE(core.engine().guard_active_ticks() > 0);  // the guard had nothing to do
}

TEST_CASE("motion core: parking from hard cueing is smooth and inside the limits", "[daemon][core]") {
  Setup s;
  MotionCore core(s.ec, s.dp);
  VehicleState none;
  while (!core.ramp_done() || core.at_park()) core.step(BaseState::Engaging, 0.0, none, false);
  // Cue a hard manoeuvre, then park in the middle of it.
  const auto tc = test::thesis_case(2);
  HalfCar car(s.ec.vehicle.half_car, s.ec.dt);
  car.reset(tc.initial_speed);
  for (int i = 1; i <= 2500; ++i) core.step(BaseState::Engaged, 1.0, car.step(tc.a_x.value(i * 1e-3), tc.yaw_rate.value(i * 1e-3)), true);
  const auto& lim = core.engine().platform().limits();
  LegVector prev_v = core.engine().output().legs_command.velocity;
  CHECK(prev_v.cwiseAbs().maxCoeff() > 0.01);  // it is moving when the park starts
  int ticks = 0;
  do {
    core.step(BaseState::Parking, 1.0, none, false);
    const LegState& c = core.engine().output().legs_command;
    REQUIRE(c.length.minCoeff() >= lim.leg_length_min);
    REQUIRE(c.length.maxCoeff() <= lim.leg_length_max);
    REQUIRE(c.velocity.cwiseAbs().maxCoeff() <= lim.leg_velocity_max);
    REQUIRE((c.velocity - prev_v).cwiseAbs().maxCoeff() <= lim.leg_acceleration_max * s.ec.dt * (1 + 1e-9));
    prev_v = c.velocity;
    REQUIRE(++ticks < 20000);
  } while (!core.ramp_done());
  CHECK(core.at_park());
}

TEST_CASE("input conditioner: fades out on silence, back in on resumption, holds across a vehicle reset", "[daemon][core]") {
  const double dt = 1e-3;
  InputConditioner c(0.1, 1.0, dt);
  ReceivedSample s;
  s.state.a_IVo_V.x() = 3.0;
  s.seq = 1;
  double t = 0.0;
  // Samples at 100 Hz for 2 s: the gain rises smoothly to 1 in 1 s.
  for (int i = 0; i < 2000; ++i, t += dt) {
    if (i % 10 == 0) {
      s.receive_time = t;
      s.seq = i;
      c.receive(s);
    }
    c.tick(t);
  }
  CHECK(c.gain() == 1.0);
  CHECK(c.fresh());
  // Silence: after 0.1 s the gain falls, smoothly, to 0 within the fade time.
  double prev = c.gain(), max_step = 0.0;
  for (int i = 0; i < 1500; ++i, t += dt) {
    c.tick(t);
    max_step = std::max(max_step, std::abs(c.gain() - prev));
    prev = c.gain();
  }
  CHECK(c.gain() == 0.0);
  CHECK_FALSE(c.fresh());
  CHECK(max_step <= 1.5 * dt / 1.0 + 1e-12);  // smoothstep: slope at most 1.5/T
  // A vehicle reset while cueing: the pre-reset sample stays in use until the gain is 0.
  for (int i = 0; i < 1500; ++i, t += dt) {
    if (i % 10 == 0) {
      s.receive_time = t;
      c.receive(s);
    }
    c.tick(t);
  }
  REQUIRE(c.gain() == 1.0);
  ReceivedSample teleported = s;
  teleported.reset_count = 1;
  teleported.state.a_IVo_V.x() = -9.0;
  teleported.receive_time = t;
  c.receive(teleported);
  bool used_new_before_zero = false;
  for (int i = 0; i < 3000; ++i, t += dt) {
    if (i % 10 == 0) {
      teleported.receive_time = t;
      c.receive(teleported);
    }
    c.tick(t);
    if (c.sample().reset_count == 1 && c.gain() > 0.0 && i < 1000) used_new_before_zero |= c.gain() > 0.5;
  }
  CHECK_FALSE(used_new_before_zero);
  CHECK(c.sample().reset_count == 1);
  CHECK(c.gain() == 1.0);
  CHECK(c.resets() == 1);
}

TEST_CASE("input conditioner: the fade runs on time, not on ticks (late ticks do not slow it)", "[daemon][core]") {
  // The same fade with ticks 1 ms apart and with ticks 5 ms apart (missed deadlines): the
  // gain reaches 1 after the same time, input_fade_time, in both.
  for (const double tick : {1e-3, 5e-3}) {
    INFO("tick " << tick);
    InputConditioner c(0.1, 0.5, 1e-3);
    ReceivedSample s;
    s.seq = 1;
    double t = 0.0, full_at = -1.0;
    for (int i = 0; t < 2.0; ++i, t += tick) {
      s.receive_time = t;
      s.seq = i;
      c.receive(s);
      c.tick(t);
      if (full_at < 0.0 && c.gain() == 1.0) full_at = t;
    }
    CHECK(full_at == Approx(0.5).margin(tick + 1e-9));
  }
}

TEST_CASE("input conditioner: a sender restart (new session) holds the old sample while the gain fades out", "[daemon][core]") {
  InputConditioner c(0.1, 0.2, 1e-3);
  ReceivedSample s;
  s.session_id = 1;
  s.state.a_IVo_V.x() = 2.0;
  double t = 0.0;
  for (int i = 0; i < 500; ++i, t += 1e-3) {
    s.receive_time = t;
    c.receive(s);
    c.tick(t);
  }
  REQUIRE(c.gain() == 1.0);
  ReceivedSample r = s;
  r.session_id = 2;
  r.state.a_IVo_V.x() = -5.0;
  bool new_before_zero = false, reached_zero = false;
  for (int i = 0; i < 1000; ++i, t += 1e-3) {
    r.receive_time = t;
    c.receive(r);
    c.tick(t);
    reached_zero |= c.gain() == 0.0;
    if (c.sample().session_id == 2 && !reached_zero) new_before_zero = true;
  }
  CHECK_FALSE(new_before_zero);
  CHECK(c.sample().session_id == 2);
  CHECK(c.gain() == 1.0);
}

TEST_CASE("motion core: deterministic to the bit for the same states, gains and samples", "[daemon][core]") {
  Setup s;
  MotionCore a(s.ec, s.dp), b(s.ec, s.dp);
  VehicleState v;
  for (int i = 0; i < 6000; ++i) {
    const BaseState st = i < 3200 ? BaseState::Engaging : (i < 5000 ? BaseState::Engaged : BaseState::Parking);
    v.time = (i / 10) * 0.01;
    v.a_IVo_V.y() = 2.0 * std::sin(0.001 * i);
    v.w_IV_V.z() = 0.1 * std::sin(0.0013 * i);
    a.step(st, 0.5 + 0.5 * std::sin(0.002 * i), v, true);
    b.step(st, 0.5 + 0.5 * std::sin(0.002 * i), v, true);
    REQUIRE((a.engine().output().legs_command.length - b.engine().output().legs_command.length).norm() == 0.0);
  }
}

TEST_CASE("daemon params: each check names its key, the five channels must differ", "[daemon][config]") {
  const DaemonConfig dc = load_daemon_config(test::config_dir() / "motioncue.toml");
  const EngineConfig& ec = dc.engine;
  const DaemonParams& ok = dc.daemon;
  CHECK(!DaemonParams::validate(ok, ec));
  DaemonParams d = ok;
  d.status_channel = d.vehicle_channel;
  auto e = DaemonParams::validate(d, ec);
  REQUIRE(e);
  CHECK(e->field == "status_channel");
  CHECK_THAT(e->message, Catch::Contains("MOTIONCUE_VEHICLE_STATE") && Catch::Contains("vehicle_channel"));
  d = ok;
  d.command_channel = d.actuator_channel;
  e = DaemonParams::validate(d, ec);
  REQUIRE(e);
  CHECK(e->field == "command_channel");
  d = ok;
  d.engage_time = 0.1;  // park to neutral in 0.1 s would exceed the leg velocity limit
  e = DaemonParams::validate(d, ec);
  REQUIRE(e);
  CHECK(e->field == "engage_time");
  d = ok;
  d.park_length = ec.platform.limits.leg_length_min;  // inside the stroke, but in the guard's margin
  e = DaemonParams::validate(d, ec);
  REQUIRE(e);
  CHECK(e->field == "park_length");
}

TEST_CASE("daemon config: the engine file and its [daemon] table come from one parse of each file", "[daemon][config]") {
  const DaemonConfig first = load_daemon_config(test::config_dir() / "motioncue.toml");
  const EngineConfig& c = first.engine;
  const std::vector<std::filesystem::path> files{c.file, c.platform_file, c.cueing_file, c.vehicle_file, c.servo_file};
  std::vector<long> before;
  for (const auto& f : files) before.push_back(toml_parse_count(f));
  (void)load_daemon_config(test::config_dir() / "motioncue.toml");
  for (std::size_t i = 0; i < files.size(); ++i) {
    INFO(files[i]);
    CHECK(toml_parse_count(files[i]) - before[i] == 1);
  }
}

namespace {
// The shipped engine file with its [files] made absolute and one line of [daemon] replaced;
// loading it must throw a ConfigError at that line and key.
ConfigError daemon_config_error(const std::string& from, const std::string& to, test::TempDir& dir) {
  std::string text = test::read_file(test::config_dir() / "motioncue.toml");
  for (const char* k : {"platform", "cueing", "vehicle", "servo"}) {
    const std::string key = std::string(k) + " = \"";
    text.replace(text.find(key), key.size(), key + (test::config_dir() / "").string());
  }
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  text.replace(pos, from.size(), to);
  const auto file = dir.path / "motioncue.toml";
  test::write_file(file, text);
  try {
    (void)load_daemon_config(file);
  } catch (const ConfigError& e) {
    CHECK(e.file() == file.string());
    const int line = int(std::count(text.begin(), text.begin() + std::ptrdiff_t(pos), '\n')) + 1;
    CHECK(e.line() == line);
    return e;
  }
  FAIL("no ConfigError for: " << to);
  throw;
}
}  // namespace

TEST_CASE("daemon config: every new [daemon] key is checked, the error naming file, line, key, value and range", "[daemon][config]") {
  test::TempDir dir;
  struct Case {
    std::string from, to, key, says;
  };
  const Case cases[] = {
      {"startup = \"feedback\"", "startup = \"hope\"", "startup", "feedback"},
      {"seq_window = 1000", "seq_window = 0", "seq_window", "0"},
      {"seq_relock_samples = 5", "seq_relock_samples = 1", "seq_relock_samples", "1"},
      {"allowed_senders = [\"local\"]", "allowed_senders = [\"300.1.2.3\"]", "allowed_senders", "300.1.2.3"},
      {"allowed_senders = [\"local\"]", "allowed_senders = [\"10.0.0.0/33\"]", "allowed_senders", "10.0.0.0/33"},
      {"allowed_source_ids = []", "allowed_source_ids = [\"car\"]", "allowed_source_ids", "integer"},
      {"interface = \"lo\"", "interface = \"\"", "interface", "interface name"},
      {"command_max_age_s = 10.0", "command_max_age_s = -1.0", "command_max_age_s", "-1"},
      {"receive_buffer_bytes = 8388608", "receive_buffer_bytes = 100", "receive_buffer_bytes", "100"},
      {"feedback_channel = \"MOTIONCUE_ACTUATOR_FEEDBACK\"", "feedback_channel = \"MOTIONCUE_STATUS\"", "feedback_channel", "must differ"},
      {"auth_key_file = \"\"", "auth_key_file = \"no_such_key.hex\"", "auth_key_file", "no_such_key.hex"},
  };
  for (const Case& c : cases) {
    INFO(c.to);
    const ConfigError e = daemon_config_error(c.from, c.to, dir);
    CHECK_THAT(std::string(e.what()), Catch::Contains(c.key) && Catch::Contains(c.says));
  }
}

TEST_CASE("daemon config: a key file readable by others, or not hex, or too short is refused, a good one is read", "[daemon][config]") {
  test::TempDir dir;
  const auto key = dir.path / "key.hex";
  test::write_file(key, "# the simulator's key\n" + std::string(64, 'a') + "\n");
  std::filesystem::permissions(key, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                        std::filesystem::perms::group_read);
  ConfigError e = daemon_config_error("auth_key_file = \"\"", "auth_key_file = \"" + key.string() + "\"", dir);
  CHECK_THAT(std::string(e.what()), Catch::Contains("chmod 600"));
  std::filesystem::permissions(key, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  test::write_file(key, "not hex at all, not hex at all, not hex at all, not hex at all, !!\n");
  std::filesystem::permissions(key, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  e = daemon_config_error("auth_key_file = \"\"", "auth_key_file = \"" + key.string() + "\"", dir);
  CHECK_THAT(std::string(e.what()), Catch::Contains("hexadecimal"));
  test::write_file(key, std::string(40, 'b') + "\n");  // 20 bytes
  e = daemon_config_error("auth_key_file = \"\"", "auth_key_file = \"" + key.string() + "\"", dir);
  CHECK_THAT(std::string(e.what()), Catch::Contains("32 to 64 bytes"));
  // A good key: read, 32 bytes.
  test::write_file(key, "# ok\n" + std::string(64, 'c') + "\n");
  const std::string k = read_auth_key_file(key);
  CHECK(k.size() == 32);
  CHECK(static_cast<unsigned char>(k[0]) == 0xcc);
}

TEST_CASE("motion core: the sender's clock stepping back does not freeze the derived angular acceleration", "[daemon][core]") {
  Setup s;
  MotionCore core(s.ec, s.dp);
  VehicleState none;
  while (!core.ramp_done() || core.at_park()) core.step(BaseState::Engaging, 0.0, none, false);
  // Samples at 100 Hz, the yaw rate rising at 2 rad/s² (no angular acceleration sent).
  VehicleState v;
  v.has_angular_acceleration = false;
  double t = 500.0;
  for (int i = 0; i < 100; ++i) {
    v.time = t + 0.01 * i;
    v.w_IV_V.z() = 0.02 * i;
    for (int k = 0; k < 10; ++k) core.step(BaseState::Engaged, 1.0, v, true);
  }
  CHECK(core.engine().output().vehicle.dw_IV_V.z() == Approx(2.0).epsilon(1e-6));
  // The sender restarts its clock at 0; the rate is held constant from now on: the angular
  // acceleration is 0 and the engine must be told so (it used to keep 2 rad/s² for good).
  const double w = v.w_IV_V.z();
  for (int i = 0; i < 20; ++i) {
    v.time = 0.01 * i;
    v.w_IV_V.z() = w;
    for (int k = 0; k < 10; ++k) core.step(BaseState::Engaged, 1.0, v, true);
  }
  CHECK(core.engine().output().vehicle.dw_IV_V.z() == Approx(0.0).margin(1e-9));
}

TEST_CASE("motion core: a fade goes towards rest f = (0, 0, g), whatever the vehicle's attitude", "[daemon][core]") {
  Setup s;
  MotionCore core(s.ec, s.dp);
  VehicleState none;
  while (!core.ramp_done() || core.at_park()) core.step(BaseState::Engaging, 0.0, none, false);
  // A car standing on a 10 % slope (nose up) and accelerating: its sensor reads a forward
  // push plus gravity's share; at gain 0 the driver must feel level rest, not 1 g down or a tilt.
  VehicleState v;
  v.pitch = -0.1;
  v.a_IVo_V = Vector3(1.0, 0.0, 0.0);
  const double g = s.ec.washout.gravity;
  for (int i = 1; i <= 3000; ++i) {
    v.time = i * 1e-3;
    const double gain = std::clamp(1.0 - i / 1000.0, 0.0, 1.0);  // fading out over 1 s
    core.step(BaseState::Engaged, gain, v, true);
    const Vector3 f = core.engine().output().cue_input.f_H;
    REQUIRE(f.z() > g - 0.1);  // never a drop towards f = 0
    if (i >= 1000) {
      REQUIRE((f - Vector3(0.0, 0.0, g)).norm() < 1e-9);
      REQUIRE(core.engine().output().cue_input.w_H.norm() < 1e-12);
    }
  }
  // The engine's own fade-in started at ENGAGED (from rest too).
  CHECK(core.engine().output().status.code != EngineCode::InputRejected);
}
