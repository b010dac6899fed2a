// DShot frames: hand-computed vectors, every one of the 65536 words, and the thrust curve.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>

#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/firmware/esc/esc_commander.hpp"

using namespace airtube::esc;

TEST_CASE("DShot words match hand-computed vectors", "[dshot]") {
  // value 1046, no telemetry: v = 1046 << 1 = 0x82C; crc = (0x82C ^ 0x82 ^ 0x8) & 0xF = 0x6.
  CHECK(encodeDshot(1046, false) == 0x82C6);
  // value 48 (lowest throttle): v = 0x060; crc = (0x060 ^ 0x006 ^ 0x000) & 0xF = 0x6.
  CHECK(encodeDshot(48, false) == 0x0606);
  // value 0 (stop): all zero.
  CHECK(encodeDshot(0, false) == 0x0000);
  // value 2047 with telemetry: v = 0xFFF; crc = (0xFFF ^ 0x0FF ^ 0x00F) & 0xF = 0xF.
  CHECK(encodeDshot(2047, true) == 0xFFFF);
  // value 1 (a command) with telemetry: v = 0x003; crc = 0x3.
  CHECK(encodeDshot(1, true) == 0x0033);
  // Values above 11 bits are clamped, never wrapped into a command.
  CHECK(encodeDshot(5000, false) == encodeDshot(2047, false));
  DshotFrame f;
  REQUIRE(decodeDshot(0x82C6, f));
  CHECK(f.value == 1046);
  CHECK_FALSE(f.telemetry);
  CHECK(f.kind == DshotKind::kThrottle);
  REQUIRE(decodeDshot(0x0033, f));
  CHECK(f.value == 1);
  CHECK(f.telemetry);
  CHECK(f.kind == DshotKind::kCommand);
  REQUIRE(decodeDshot(0x0000, f));
  CHECK(f.kind == DshotKind::kStop);
}

TEST_CASE("every DShot word decodes iff its checksum holds; one flipped bit is always caught",
          "[dshot]") {
  int valid = 0;
  for (unsigned w = 0; w <= 0xFFFF; ++w) {
    DshotFrame f;
    const bool ok = decodeDshot(static_cast<std::uint16_t>(w), f);
    if (ok) {
      ++valid;
      REQUIRE(encodeDshot(f.value, f.telemetry) == w);  // decode and encode are inverse
      for (int bit = 0; bit < 16; ++bit) {
        DshotFrame g;
        REQUIRE_FALSE(decodeDshot(static_cast<std::uint16_t>(w ^ (1u << bit)), g));
      }
    }
  }
  CHECK(valid == 4096);  // 2048 values x telemetry bit
}

TEST_CASE("two flipped bits: the share that passes the checksum, and as what", "[dshot]") {
  // Every throttle word (48..2047, telemetry bit either way) with every pair of bits flipped:
  // the 4-bit XOR checksum misses a pair exactly when both bits sit at the same place in two
  // of the four nibbles (24 of the 120 pairs). Counted here, not assumed: 20 % of two-bit errors
  // pass, 19.7 % as another throttle, and 28.9 % of those move it by more than 256 steps.
  int errors = 0, passed = 0, as_throttle = 0, large = 0;
  for (int v = kDshotMinThrottle; v <= kDshotMaxThrottle; ++v) {
    for (bool t : {false, true}) {
      const std::uint16_t w = encodeDshot(static_cast<std::uint16_t>(v), t);
      for (int i = 0; i < 16; ++i) {
        for (int j = i + 1; j < 16; ++j) {
          ++errors;
          DshotFrame f;
          if (!decodeDshot(static_cast<std::uint16_t>(w ^ (1u << i) ^ (1u << j)), f)) continue;
          ++passed;
          if (f.value < kDshotMinThrottle) continue;
          ++as_throttle;
          if (std::abs(static_cast<int>(f.value) - v) > 256) ++large;
        }
      }
    }
  }
  CHECK(errors == 480000);
  CHECK(passed == 96000);  // exactly 1 in 5
  CHECK(as_throttle == 94528);
  CHECK(large == 27296);
}

TEST_CASE("the thrust curve and its inverse", "[dshot]") {
  const ThrustCurve curve;
  CHECK(curve.forceAt(48) == 0.0);
  CHECK(curve.forceAt(2047) == Approx(9000));
  CHECK(curve.forceAt(0) == 0.0);
  double previous = -1;
  for (int v = 48; v <= 2047; ++v) {
    const auto value = static_cast<std::uint16_t>(v);
    REQUIRE(curve.throttleFor(curve.forceAt(value)) == value);
    REQUIRE(curve.forceAt(value) > previous);
    previous = curve.forceAt(value);
  }
  // Nearest step in force: hover 1962 N lands within half a step of force.
  const std::uint16_t hover = curve.throttleFor(1962.0);
  const double step = curve.forceAt(static_cast<std::uint16_t>(hover + 1)) - curve.forceAt(hover);
  CHECK(std::fabs(curve.forceAt(hover) - 1962.0) <= step);
  CHECK(curve.throttleFor(NAN) == 48);
  CHECK(curve.throttleFor(-5) == 48);
  CHECK(curve.throttleFor(1e9) == 2047);
}

TEST_CASE("the commander sends the arming sequence before any throttle", "[dshot]") {
  EscCommander commander(0.5);
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(1962);
  for (int k = 0; k < 5; ++k) {
    const auto f = commander.command(hover, k * 0.1);
    CHECK_FALSE(f.armed);
    for (auto w : f.word) CHECK(w == encodeDshot(kDshotStop, false));
  }
  const auto f = commander.command(hover, 0.5);
  CHECK(f.armed);
  DshotFrame d;
  REQUIRE(decodeDshot(f.word[0], d));
  CHECK(d.value == ThrustCurve{}.throttleFor(1962));
  const auto stop = commander.stop(true);
  DshotFrame s;
  REQUIRE(decodeDshot(stop.word[2], s));
  CHECK(s.kind == DshotKind::kStop);
  CHECK(s.telemetry);
  CHECK_FALSE(commander.command(hover, 0.6).armed);  // stopped: arms again from scratch
}

TEST_CASE("a re-arm of an ESC that does not exist changes nothing", "[dshot]") {
  EscCommander commander(0.5);
  commander.assumeArmed(1.0);
  // One past the last and one before the first: refused, every ESC stays armed (a write past
  // the arrays would land on the others' state).
  commander.rearm(kNumEscs, 2.0);
  commander.rearm(-1, 2.0);
  for (int i = 0; i < kNumEscs; ++i) CHECK(commander.escArmingDone(i, 2.0));
  CHECK(commander.command(Eigen::Vector4d::Constant(1962), 2.0).armed);
  // A real one re-arms alone.
  commander.rearm(2, 2.0);
  CHECK_FALSE(commander.escArmingDone(2, 2.1));
  CHECK(commander.escArmingDone(1, 2.1));
}

TEST_CASE("the thrust curve's ends: a value past the top is the top, a force just under it too",
          "[dshot]") {
  const ThrustCurve curve;
  // A throttle value past the protocol's largest (11 bits hold up to 2047) is read as the top.
  CHECK(curve.forceAt(kDshotMaxThrottle + 1) == curve.forceAt(kDshotMaxThrottle));
  CHECK(curve.forceAt(4095) == curve.max_force_n);
  // Just under the largest force, the square root rounds to the top step: never a step past it.
  for (double below = 1e-12; below < 1e-5; below *= 10) {
    INFO("a force " << below << " of the largest below it");
    CHECK(curve.throttleFor(curve.max_force_n * (1 - below)) == kDshotMaxThrottle);
  }
  CHECK(curve.throttleFor(std::nextafter(curve.max_force_n, 0.0)) == kDshotMaxThrottle);
}

TEST_CASE("the commander's arming is done only when every ESC has had its arming time", "[dshot]") {
  EscCommander commander(0.5);
  CHECK_FALSE(commander.armingDone(0.0));  // none started
  (void)commander.command(Eigen::Vector4d::Constant(1000), 0.0, false);
  CHECK_FALSE(commander.armingDone(0.49));
  CHECK(commander.armingDone(0.5));
  commander.rearm(2, 1.0);  // one ESC arming again: the whole commander waits for it
  CHECK_FALSE(commander.armingDone(1.2));
  CHECK(commander.armingDone(1.5));
}
