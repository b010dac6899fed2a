// The ESC model: arming, signal loss, bad frames, commands, the lag and telemetry.
#include <catch2/catch.hpp>
#include <cmath>

#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/hil/esc_model.hpp"

using namespace airtube;

namespace {
constexpr std::uint16_t kStop = 0x0000;
std::uint16_t throttle(double force_n) {
  return esc::encodeDshot(esc::ThrustCurve{}.throttleFor(force_n), false);
}
}  // namespace

TEST_CASE("an ESC spins only after the arming sequence", "[esc]") {
  hil::Esc e;
  // Throttle at once: ignored and counted.
  CHECK(e.onFrame(throttle(2000), 0.0));
  CHECK(e.advance(0.0, 0.1) == 0.0);
  CHECK(e.counters().throttle_disarmed == 1);
  // Zero frames for 0.2 s: not yet armed (0.3 s needed).
  for (int k = 1; k <= 3; ++k) {
    CHECK(e.onFrame(kStop, 0.1 * k));
    e.advance(0.1 * k, 0.1);
  }
  CHECK_FALSE(e.armed());
  CHECK(e.onFrame(kStop, 0.4));
  CHECK(e.armed());
  CHECK(e.onFrame(throttle(2000), 0.5));
  CHECK(e.advance(0.5, 0.1) > 0);
}

TEST_CASE("an ESC cuts its motor 250 ms after the last valid frame", "[esc]") {
  hil::Esc e;
  for (int k = 0; k <= 4; ++k) CHECK(e.onFrame(kStop, 0.1 * k));
  REQUIRE(e.armed());
  CHECK(e.onFrame(throttle(3000), 0.5));
  for (int k = 0; k < 10; ++k) e.advance(0.5 + 0.01 * k, 0.01);
  CHECK(e.forceN() > 1000);
  // Frames stop at 0.5 s; at 0.7 s the motor still runs, after 0.75 s it is cut.
  e.advance(0.7, 0.05);
  CHECK(e.armed());
  e.advance(0.76, 0.1);
  CHECK_FALSE(e.armed());
  CHECK(e.counters().signal_loss_cuts == 1);
  // A corrupted frame does not count as a signal, and throttle needs re-arming.
  CHECK_FALSE(e.onFrame(throttle(3000) ^ 0x0010, 0.9));
  CHECK(e.counters().bad_checksum == 1);
  CHECK(e.onFrame(throttle(3000), 1.0));
  CHECK(e.counters().throttle_disarmed == 1);
  for (int k = 0; k < 20; ++k) e.advance(1.0 + 0.05 * k, 0.05);
  CHECK(e.forceN() < 1e-6);
}

TEST_CASE("bad checksums and commands are dropped, counted and never applied", "[esc]") {
  hil::EscBridgeModel escs;
  for (int k = 0; k <= 4; ++k) escs.onFrames({kStop, kStop, kStop, kStop}, 0.1 * k);
  for (int k = 0; k < 20; ++k) {
    escs.onFrames({throttle(1962), throttle(1962), throttle(1962), throttle(1962)}, 0.5 + 0.05 * k);
    escs.advance(0.5 + 0.05 * k, 0.05);
  }
  const double before = escs.esc(0).forceN();
  CHECK(before == Approx(1962).epsilon(0.01));
  // A flipped bit in motor 1's word, a command (value 5) for motor 2.
  const int dropped = escs.onFrames({static_cast<std::uint16_t>(throttle(9000) ^ 0x0100),
                                     esc::encodeDshot(5, false), throttle(1962), throttle(1962)},
                                    1.5);
  CHECK(dropped == 1);
  for (int k = 0; k < 4; ++k) escs.advance(1.5 + 0.05 * k, 0.05);
  CHECK(escs.esc(0).forceN() == Approx(before));  // the corrupted word was not applied
  CHECK(escs.esc(1).forceN() == Approx(before));  // nor the command
  CHECK(escs.esc(0).counters().bad_checksum == 1);
  CHECK(escs.esc(1).counters().commands_ignored == 1);
}

TEST_CASE("a corrupted word that passes the checksum lasts one frame, no longer", "[esc]") {
  // Two bits flipped at the same place of two nibbles pass the 4-bit checksum (test_dshot.cpp
  // counts them): the ESC takes that throttle until the next good frame, and then the right one.
  // No plausibility limit is put in front of it (docs/lcm.md "The ESC bridge"): a legitimate
  // command falls by 870 steps in one period at touchdown, which a limit would hold back with the
  // vehicle on the ground.
  hil::EscBridgeModel escs;
  for (int k = 0; k <= 4; ++k) escs.onFrames({kStop, kStop, kStop, kStop}, 0.1 * k);
  for (int k = 0; k < 40; ++k) {
    escs.onFrames({throttle(1962), throttle(1962), throttle(1962), throttle(1962)}, 0.5 + 0.05 * k);
    escs.advance(0.5 + 0.05 * k, 0.05);
  }
  const double before = escs.esc(0).forceN();
  const std::uint16_t good = throttle(1962);
  const auto bad =
      static_cast<std::uint16_t>(good ^ (1u << 14) ^ (1u << 10));  // bit 2 of nibbles 3 and 2
  esc::DshotFrame f;
  REQUIRE(esc::decodeDshot(bad, f));  // passes the checksum, as another throttle
  REQUIRE(f.value >= esc::kDshotMinThrottle);
  CHECK(escs.onFrames({bad, good, good, good}, 2.5) == 0);
  escs.advance(2.5, 0.05);
  CHECK(escs.esc(0).forceN() != Approx(before).epsilon(0.01));  // it was taken
  for (int k = 1; k < 20; ++k) {
    escs.onFrames({good, good, good, good}, 2.5 + 0.05 * k);
    escs.advance(2.5 + 0.05 * k, 0.05);
  }
  CHECK(escs.esc(0).forceN() == Approx(before).epsilon(0.01));  // and only until the next frame
}

TEST_CASE("the rotor follows the throttle with the documented first-order lag", "[esc]") {
  hil::EscConfig cfg;
  hil::Esc e(cfg);
  for (int k = 0; k <= 4; ++k) CHECK(e.onFrame(kStop, 0.1 * k));
  const std::uint16_t value = esc::ThrustCurve{}.throttleFor(4000);
  CHECK(e.onFrame(esc::encodeDshot(value, true), 0.5));
  CHECK(e.takeTelemetryRequest());
  CHECK_FALSE(e.takeTelemetryRequest());
  const double target = esc::ThrustCurve::speedShare(value);
  // Mean force over one period from rest: the exact integral of F_max s(t)^2.
  const double mean = e.advance(0.5, 0.1);
  const double tau = cfg.time_constant_s, dt = 0.1;
  double integral = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * dt / n;
    const double s = target * (1 - std::exp(-t / tau));
    integral += cfg.max_force_n * s * s / n;
  }
  CHECK(mean == Approx(integral).epsilon(1e-6));
  CHECK(e.speedShare() == Approx(target * (1 - std::exp(-dt / tau))).epsilon(1e-12));
  // Telemetry: eRPM from speed, current from the momentum-theory power at the bus voltage.
  for (int k = 1; k < 30; ++k) {
    CHECK(e.onFrame(esc::encodeDshot(value, false), 0.5 + 0.1 * k));
    e.advance(0.5 + 0.1 * k, 0.1);
  }
  const hil::EscTelemetry t = e.telemetry();
  CHECK(t.erpm_hundreds == std::lround(target * cfg.max_rpm * cfg.pole_pairs / 100));
  const double thrust = e.forceN();
  const double power_w = std::pow(thrust, 1.5) /
                         std::sqrt(2 * cfg.air_density_kgpm3 * cfg.rotor_disk_area_m2) /
                         cfg.efficiency;
  CHECK(t.current_ca == std::lround(power_w / cfg.bus_voltage_v * 100));
  CHECK(t.temperature_c >= cfg.ambient_c);
}
