// The bridges' conversions on golden packets built from the protocols' public descriptions
// (packet_writer.hpp), checked against physics: at rest f_z = +g; braking f_x < 0; a left
// turn f_y > 0 and w_z > 0; a pitched or rolled car at rest the gravity components of its
// attitude; truncated and oversized packets counted and dropped (docs/integrations.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "motioncue/bridges/beamng_motionsim.hpp"
#include "motioncue/bridges/bridge_runner.hpp"
#include "motioncue/bridges/generic_mapping.hpp"
#include "motioncue/bridges/lfs_outsim.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/vehicle/specific_force.hpp"
#include "motioncue/vehicle_state_t.hpp"
#include "packet_writer.hpp"

using namespace motioncue;
using namespace motioncue::bridges;
using namespace motioncue::test;

namespace {
constexpr double g = 9.81;
// float32 on the wire: 1e-6 relative, plus rounding of the angles' sines.
constexpr double kTol = 2e-5;

BridgeSample beamng(const BeamngFields& f) {
  BridgeSample s;
  const auto p = beamng_packet(f);
  const DecodeResult r = decode_beamng_motionsim(p.data(), p.size(), g, BeamngOptions{}, s);
  REQUIRE(r.ok());
  REQUIRE(check_sample(s, BridgeLimits{}, g).ok());
  return s;
}
BridgeSample lfs(const std::vector<std::uint8_t>& p, unsigned opts = 0) {
  BridgeSample s;
  const OutSimLayout layout(opts);
  const DecodeResult r = layout.decode(p.data(), p.size(), g, s);
  REQUIRE(r.ok());
  REQUIRE(check_sample(s, BridgeLimits{}, g).ok());
  return s;
}
}  // namespace

// ---- BeamNG ----------------------------------------------------------------------------

TEST_CASE("beamng: at rest on level ground the specific force is +g up", "[bridge][beamng]") {
  const BridgeSample s = beamng(BeamngFields{});
  CHECK(s.f_V.x() == Approx(0.0).margin(kTol));
  CHECK(s.f_V.y() == Approx(0.0).margin(kTol));
  CHECK(s.f_V.z() == Approx(g).epsilon(kTol));
  CHECK(s.has_angular_accel);
  CHECK_FALSE(s.has_source_time);  // MotionSim v1 has no time stamp
}

TEST_CASE("beamng: braking (acceleration toward BeamNG's +y, the rear) gives f_x < 0", "[bridge][beamng]") {
  BeamngFields f;
  f.acc[1] = 6.0;   // 6 m/s^2 toward the rear: deceleration
  f.vel[1] = -20.0; // moving forward (-y) at 20 m/s
  const BridgeSample s = beamng(f);
  CHECK(s.f_V.x() == Approx(-6.0).epsilon(kTol));
  CHECK(s.f_V.x() < 0.0);
  CHECK(s.f_V.z() == Approx(g).epsilon(kTol));
  CHECK(s.speed == Approx(20.0).epsilon(kTol));
}

TEST_CASE("beamng: a left turn gives f_y > 0 and w_z > 0", "[bridge][beamng]") {
  BeamngFields f;
  f.acc[0] = 4.0;     // centripetal, toward BeamNG's +x (left)
  f.yawRate = 0.3;    // nose turning left
  const BridgeSample s = beamng(f);
  CHECK(s.f_V.y() == Approx(4.0).epsilon(kTol));
  CHECK(s.f_V.y() > 0.0);
  CHECK(s.w_V.z() == Approx(0.3).epsilon(kTol));
}

TEST_CASE("beamng: pitched nose-up or rolled at rest gives gravity's components", "[bridge][beamng]") {
  const double th = 0.2;
  BeamngFields up;
  up.pitchPos = th;  // nose up (motion-simulator convention)
  const BridgeSample p = beamng(up);
  CHECK(p.pitch == Approx(-th).epsilon(kTol));            // motioncue: + lowers the nose
  CHECK(p.f_V.x() == Approx(g * std::sin(th)).epsilon(kTol));  // pressed into the seat back
  CHECK(p.f_V.z() == Approx(g * std::cos(th)).epsilon(kTol));
  BeamngFields right;
  right.rollPos = th;  // right side down
  const BridgeSample r = beamng(right);
  CHECK(r.roll == Approx(th).epsilon(kTol));
  CHECK(r.f_V.y() == Approx(g * std::sin(th)).epsilon(kTol));  // pushed toward the low (right) side: f_y > 0
  CHECK(r.f_V.z() == Approx(g * std::cos(th)).epsilon(kTol));
  // At rest the acceleration recovered from the specific force is zero, whatever the attitude.
  CHECK(acceleration_from_specific_force(r.f_V, r.roll, r.pitch, g).norm() < 1e-4);
}

TEST_CASE("beamng: truncated, oversized, wrong magic and NaN packets are refused, naming the field", "[bridge][beamng]") {
  BridgeSample s;
  auto p = beamng_packet(BeamngFields{});
  CHECK(decode_beamng_motionsim(p.data(), 87, g, {}, s).status == DecodeStatus::Truncated);
  auto big = p;
  big.push_back(0);
  CHECK(decode_beamng_motionsim(big.data(), big.size(), g, {}, s).status == DecodeStatus::Oversized);
  const auto bad = beamng_packet(BeamngFields{}, "BNG2");
  const DecodeResult m = decode_beamng_motionsim(bad.data(), bad.size(), g, {}, s);
  CHECK(m.status == DecodeStatus::BadMagic);
  CHECK(std::string(m.field) == "magic");
  BeamngFields nan;
  nan.acc[2] = std::numeric_limits<double>::quiet_NaN();
  const auto q = beamng_packet(nan);
  const DecodeResult n = decode_beamng_motionsim(q.data(), q.size(), g, {}, s);
  CHECK(n.status == DecodeStatus::NonFinite);
  CHECK(std::string(n.field) == "accZ");
}

// ---- Live for Speed ----------------------------------------------------------------------

TEST_CASE("lfs: OutSimPack at rest, level, any heading: f = +g up, roll = pitch = 0", "[bridge][lfs]") {
  for (double heading : {0.0, 1.0, -2.5}) {
    OutSimMainFields f;
    f.heading = heading;
    const BridgeSample s = lfs(outsim_pack(123456, f));
    CHECK(s.f_V.x() == Approx(0.0).margin(kTol));
    CHECK(s.f_V.y() == Approx(0.0).margin(kTol));
    CHECK(s.f_V.z() == Approx(g).epsilon(kTol));
    CHECK(s.roll == Approx(0.0).margin(kTol));
    CHECK(s.pitch == Approx(0.0).margin(kTol));
    CHECK(s.has_source_time);
    CHECK(s.source_time_us == 123456000);
  }
}

TEST_CASE("lfs: braking at a heading (world-axes acceleration rotated into the car) gives f_x < 0", "[bridge][lfs]") {
  const double H = 0.7, b = 7.0, v = 25.0;
  // Heading is anticlockwise from above with 0 = facing world +Y: forward = (-sin H, cos H, 0).
  const double fx = -std::sin(H), fy = std::cos(H);
  OutSimMainFields f;
  f.heading = H;
  f.accel[0] = -b * fx;
  f.accel[1] = -b * fy;
  f.vel[0] = v * fx;
  f.vel[1] = v * fy;
  const BridgeSample s = lfs(outsim_pack(1000, f));
  CHECK(s.f_V.x() == Approx(-b).epsilon(kTol));
  CHECK(s.f_V.y() == Approx(0.0).margin(1e-4));
  CHECK(s.f_V.z() == Approx(g).epsilon(kTol));
  CHECK(s.speed == Approx(v).epsilon(kTol));
}

TEST_CASE("lfs: a left turn gives f_y > 0 and w_z > 0, at any heading, both layouts", "[bridge][lfs]") {
  const double H = -1.2, ay = 5.0, r = 0.4;
  // Left of the car in world axes: the forward direction turned anticlockwise by 90 deg.
  const double lx = -std::cos(H), ly = -std::sin(H);
  OutSimMainFields f;
  f.heading = H;
  f.accel[0] = ay * lx;
  f.accel[1] = ay * ly;
  f.angvel[2] = r;  // anticlockwise from above
  for (int layout = 0; layout < 3; ++layout) {
    const BridgeSample s = layout == 0   ? lfs(outsim_pack(5, f))
                           : layout == 1 ? lfs(outsim_pack(5, f, true))
                                         : lfs(outsim_pack2_ff(5, f), 0xff);
    CHECK(s.f_V.y() == Approx(ay).epsilon(kTol));
    CHECK(s.f_V.x() == Approx(0.0).margin(1e-4));
    CHECK(s.w_V.z() == Approx(r).epsilon(kTol));
    CHECK(s.w_V.x() == Approx(0.0).margin(1e-6));
    CHECK(s.source_time_us == 5000);
  }
}

TEST_CASE("lfs: pitched nose-up or rolled at rest gives gravity's components", "[bridge][lfs]") {
  const double th = 0.15;
  OutSimMainFields up;
  up.heading = 2.0;
  up.pitch = th;  // anticlockwise from the right (X): nose up
  const BridgeSample p = lfs(outsim_pack(0, up));
  CHECK(p.pitch == Approx(-th).epsilon(kTol));
  CHECK(p.roll == Approx(0.0).margin(kTol));
  CHECK(p.f_V.x() == Approx(g * std::sin(th)).epsilon(kTol));
  CHECK(p.f_V.y() == Approx(0.0).margin(1e-4));
  CHECK(p.f_V.z() == Approx(g * std::cos(th)).epsilon(kTol));
  OutSimMainFields rolled;
  rolled.heading = -0.4;
  rolled.roll = th;  // anticlockwise from the front (Y): the roof toward the right, right side down
  const BridgeSample r = lfs(outsim_pack(0, rolled));
  CHECK(r.roll == Approx(th).epsilon(kTol));
  CHECK(r.f_V.y() == Approx(g * std::sin(th)).epsilon(kTol));
  CHECK(r.f_V.x() == Approx(0.0).margin(1e-4));
  CHECK(r.f_V.z() == Approx(g * std::cos(th)).epsilon(kTol));
  // Angular velocity about the car's own forward axis, given in world axes, is roll rate.
  OutSimMainFields spin;
  spin.heading = 0.9;
  spin.angvel[0] = -std::sin(0.9) * 0.2;
  spin.angvel[1] = std::cos(0.9) * 0.2;
  const BridgeSample w = lfs(outsim_pack(0, spin));
  CHECK(w.w_V.x() == Approx(0.2).epsilon(kTol));
  CHECK(w.w_V.z() == Approx(0.0).margin(1e-6));
}

TEST_CASE("lfs: sizes other than the layout's, a wrong header, bad Opts are refused", "[bridge][lfs]") {
  BridgeSample s;
  const OutSimLayout pack(0), pack2(0xff);
  const auto p = outsim_pack(1, OutSimMainFields{});
  CHECK(pack.decode(p.data(), 63, g, s).status == DecodeStatus::Truncated);
  CHECK(pack.decode(p.data(), 66, g, s).status == DecodeStatus::Truncated);  // a cut ID
  std::vector<std::uint8_t> big(69, 0);
  CHECK(pack.decode(big.data(), big.size(), g, s).status == DecodeStatus::Oversized);
  CHECK(pack2.size() == 272);
  auto q = outsim_pack2_ff(1, OutSimMainFields{});
  CHECK(pack2.decode(q.data(), 271, g, s).status == DecodeStatus::Truncated);
  q.push_back(0);
  CHECK(pack2.decode(q.data(), q.size(), g, s).status == DecodeStatus::Oversized);
  q.pop_back();
  q[0] = 'X';
  CHECK(pack2.decode(q.data(), q.size(), g, s).status == DecodeStatus::BadMagic);
  CHECK(OutSimLayout(0x08 | 0x04).size() == 64);  // Time + Main
  CHECK(OutSimLayout(0x08).size() == 60);
  CHECK_THROWS_WITH(OutSimLayout(0x04), Catch::Contains("OSO_MAIN"));
  CHECK_THROWS_WITH(OutSimLayout(0x1ff), Catch::Contains("0xff"));
  OutSimMainFields inf;
  inf.accel[1] = std::numeric_limits<double>::infinity();
  const auto r = outsim_pack(1, inf);
  const DecodeResult d = pack.decode(r.data(), r.size(), g, s);
  CHECK(d.status == DecodeStatus::NonFinite);
  CHECK(std::string(d.field) == "Accel.y");
}

TEST_CASE("lfs: an upside-down car or a crash spike is out of range, named, never published", "[bridge][lfs]") {
  OutSimMainFields f;
  f.roll = 2.0;
  BridgeSample s;
  const auto p = outsim_pack(1, f);
  REQUIRE(OutSimLayout(0).decode(p.data(), p.size(), g, s).ok());
  const DecodeResult r = check_sample(s, BridgeLimits{}, g);
  CHECK(r.status == DecodeStatus::OutOfRange);
  CHECK(std::string(r.field) == "roll");
  OutSimMainFields crash;
  crash.accel[1] = 400.0;
  const auto q = outsim_pack(1, crash);
  REQUIRE(OutSimLayout(0).decode(q.data(), q.size(), g, s).ok());
  const DecodeResult c = check_sample(s, BridgeLimits{}, g);
  CHECK(c.status == DecodeStatus::OutOfRange);
  CHECK(std::string(c.field) == "accel_x");
}

// ---- generic ------------------------------------------------------------------------------

TEST_CASE("generic: the shipped IMU-logger mapping: g and deg/s, the logger's axes, gravity included", "[bridge][generic]") {
  GenericDecoder d(load_generic_mapping(std::string(MOTIONCUE_SOURCE_CONFIG_DIR) + "/bridges/imu_logger_csv.toml"));
  BridgeSample s;
  CHECK_FALSE(d.decode("time_ms,acc_x_g,acc_y_g,acc_z_g,gyro_x_dps,gyro_y_dps,gyro_z_dps", s).ok());
  CHECK(d.header_taken());
  // The logger is mounted x forward, y right, z down (a common IMU board orientation, see the
  // file): at rest it reads -1 g on z; braking at 0.5 g reads -0.5 g on x; a left turn
  // (0.3 g toward the left) reads -0.3 g on y; yawing left at 20 deg/s reads -20 on z.
  REQUIRE(d.decode("1500,-0.5,-0.3,-1.0,0,0,-20", s).ok());
  CHECK(s.source_time_us == 1500000);
  CHECK(s.f_V.x() == Approx(-0.5 * 9.80665));
  CHECK(s.f_V.y() == Approx(0.3 * 9.80665));
  CHECK(s.f_V.z() == Approx(9.80665));
  CHECK(s.w_V.z() == Approx(20.0 * M_PI / 180.0));
  const DecodeResult bad = d.decode("1501,-0.5,abc,-1.0,0,0,0", s);
  CHECK(bad.status == DecodeStatus::Parse);
  CHECK(std::string(bad.field) == "acc_y_g");
  const DecodeResult nan = d.decode("1502,nan,0,-1,0,0,0", s);
  CHECK(nan.status == DecodeStatus::NonFinite);
  CHECK(std::string(nan.field) == "acc_x_g");
  CHECK(d.decode("1503,0,0", s).status == DecodeStatus::Parse);  // truncated line
}

TEST_CASE("generic: the shipped vehicle-model mapping: SI JSON, gravity excluded, pitched at rest", "[bridge][generic]") {
  GenericMapping m = load_generic_mapping(std::string(MOTIONCUE_SOURCE_CONFIG_DIR) + "/bridges/vehicle_model_json.toml");
  m.gravity = g;
  GenericDecoder d(m);
  BridgeSample s;
  REQUIRE(d.decode(R"({"t_s": 2.5, "ax": 0, "ay": 0, "az": 0, "wx": 0, "wy": 0, "wz": 0.1, "roll": 0, "pitch": -0.1, "v": 12})", s).ok());
  CHECK(s.source_time_us == 2500000);
  CHECK(s.f_V.x() == Approx(g * std::sin(0.1)));  // nose up (pitch < 0): pressed into the seat back
  CHECK(s.f_V.z() == Approx(g * std::cos(0.1)));
  CHECK(s.speed == Approx(12.0));
  REQUIRE(d.decode(R"({"t_s": 2.6, "ax": -6, "ay": 3, "az": 0, "wx": 0, "wy": 0, "wz": 0.2, "roll": 0, "pitch": 0, "v": 12})", s).ok());
  CHECK(s.f_V.x() == Approx(-6.0));  // braking
  CHECK(s.f_V.y() == Approx(3.0));   // left turn
  CHECK(s.w_V.z() == Approx(0.2));
  const DecodeResult miss = d.decode(R"({"t_s": 2.7, "ax": 1, "az": 0})", s);
  CHECK(miss.status == DecodeStatus::Parse);
  CHECK(std::string(miss.field) == "ay");
  CHECK(d.decode("{not json", s).status == DecodeStatus::Parse);
  CHECK(d.decode(R"({"t_s": 1, "ax": "1", "ay": 0, "az": 0})", s).status == DecodeStatus::Parse);  // a string, not a number
}

TEST_CASE("generic: mapping errors name file, line, key, the value and what is allowed", "[bridge][generic]") {
  const std::string head = "[source]\nformat = \"csv\"\ngravity_included = true\n";
  const std::string ax = "[[field]]\nquantity = \"accel\"\naxis = \"x\"\ncolumn = 1\nunit = \"g\"\n";
  const std::string ay = "[[field]]\nquantity = \"accel\"\naxis = \"y\"\ncolumn = 2\nunit = \"g\"\n";
  const std::string az = "[[field]]\nquantity = \"accel\"\naxis = \"z\"\ncolumn = 3\nunit = \"g\"\n";
  CHECK_NOTHROW(parse_generic_mapping(head + ax + ay + az, "m.toml"));
  CHECK_THROWS_WITH(parse_generic_mapping(head + ax + ay, "m.toml"), Catch::Contains("accel z is not mapped"));
  CHECK_THROWS_WITH(parse_generic_mapping(head + ax + ay + az + ax, "m.toml"), Catch::Contains("mapped twice"));
  std::string bad_unit = az;
  bad_unit.replace(bad_unit.find("\"g\""), 3, "\"deg/s\"");
  CHECK_THROWS_WITH(parse_generic_mapping(head + ax + ay + bad_unit, "m.toml"),
                    Catch::Contains("m.toml:") && Catch::Contains("unit") && Catch::Contains("\"deg/s\"") &&
                        Catch::Contains("\"m/s^2\""));
  std::string bad_sign = az + "sign = 2\n";
  CHECK_THROWS_WITH(parse_generic_mapping(head + ax + ay + bad_sign, "m.toml"), Catch::Contains("must be 1 or -1"));
  CHECK_THROWS_WITH(parse_generic_mapping("[source]\nformat = \"xml\"\ngravity_included = true\n" + ax, "m.toml"),
                    Catch::Contains("m.toml:2: [source] format: is \"xml\""));
  CHECK_THROWS_WITH(parse_generic_mapping("[source]\nformat = \"csv\"\n" + ax + ay + az, "m.toml"),
                    Catch::Contains("gravity_included"));
  CHECK_THROWS_WITH(parse_generic_mapping(head + "colour = 1\n" + ax + ay + az, "m.toml"), Catch::Contains("unknown key"));
}

// ---- the runner: counters, publisher, source time ---------------------------------------

TEST_CASE("runner: malformed packets are counted by kind and dropped, good ones published in sequence", "[bridge][runner]") {
  BridgeRunOptions o;
  o.dry_run = true;
  o.quiet = true;
  o.out = std::tmpfile();
  o.log = std::tmpfile();
  o.port = 0;
  o.gravity = g;
  const OutSimLayout layout(0);
  BridgeRunner runner(o, [&](const std::uint8_t* d, std::size_t n, BridgeSample& s) { return layout.decode(d, n, g, s); });
  runner.open();
  const auto good = outsim_pack(10, OutSimMainFields{});
  for (int i = 0; i < 5; ++i) runner.handle(good.data(), good.size(), 0);
  runner.handle(good.data(), 40, 0);                       // truncated
  std::vector<std::uint8_t> big(100, 0);
  runner.handle(big.data(), big.size(), 0);                // oversized
  OutSimMainFields nan;
  nan.vel[0] = std::numeric_limits<double>::quiet_NaN();
  const auto n = outsim_pack(11, nan);
  for (int i = 0; i < 50; ++i) runner.handle(n.data(), n.size(), 0);  // one message, 49 suppressed
  const auto back = outsim_pack(5, OutSimMainFields{});   // the source clock stepped back
  runner.handle(back.data(), back.size(), 0);
  const BridgeCounters& c = runner.counters();
  CHECK(c.received == 58);
  CHECK(c.published == 6);
  CHECK(c.dropped[int(DecodeStatus::Truncated)] == 1);
  CHECK(c.dropped[int(DecodeStatus::Oversized)] == 1);
  CHECK(c.dropped[int(DecodeStatus::NonFinite)] == 50);
  CHECK(c.messages_suppressed == 49);
  CHECK(c.source_time_backwards == 1);
  CHECK(runner.publisher()->seq() == 6);
  CHECK(runner.publisher()->reset_count() == 1);
  // The last published message decodes as today's vehicle_state_t with the conversion.
  vehicle_state_t m{};
  const auto& enc = runner.publisher()->last_encoded();
  REQUIRE(m.decode(enc.data(), 0, int(enc.size())) == int(enc.size()));
  CHECK(int(m.accel_kind) == int(vehicle_state_t::SPECIFIC_FORCE));
  CHECK(m.seq == 5);
  CHECK(m.utime == 5000);
  CHECK(m.reset_count == 1);
  CHECK(m.specific_force_mps2[2] == Approx(g).epsilon(kTol));
  CHECK(m.accel_mps2[2] == Approx(0.0).margin(1e-4));
  // The one message about the NaN names LFS's field.
  std::rewind(o.log);
  char line[512] = "";
  std::string all;
  while (std::fgets(line, sizeof line, o.log)) all += line;
  CHECK(all.find("Vel.x") != std::string::npos);
  CHECK(all.find("truncated packet: 40 bytes") != std::string::npos);
  std::fclose(o.out);
  std::fclose(o.log);
}
