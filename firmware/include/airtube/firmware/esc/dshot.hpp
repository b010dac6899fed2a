#pragma once
/// @file
/// DShot frames (the digital protocol between a flight controller and its ESCs), shared by the
/// flight computer (encoder) and the ESC bridge (decoder).
///
/// A frame is 16 bits, most significant first: an 11-bit value, a telemetry-request bit and a
/// 4-bit checksum, crc = (v ^ (v >> 4) ^ (v >> 8)) & 0xF over v = value << 1 | telemetry.
/// Value 0 is "disarmed / motor stop", 1..47 are commands (beeps, settings, ...), 48..2047 are
/// 2000 throttle steps. DShot600 sends 600 kbit/s: a frame takes 26.7 us on the wire.

#include <cstdint>

namespace airtube::esc {

inline constexpr std::uint16_t kDshotStop = 0;
inline constexpr std::uint16_t kDshotMaxCommand = 47;
inline constexpr std::uint16_t kDshotMinThrottle = 48;
inline constexpr std::uint16_t kDshotMaxThrottle = 2047;
inline constexpr int kDshotThrottleSteps = kDshotMaxThrottle - kDshotMinThrottle;  ///< 1999

/// Checksum of the 12 bits value << 1 | telemetry.
constexpr std::uint16_t dshotChecksum(std::uint16_t value_and_telemetry) {
  return static_cast<std::uint16_t>(
      (value_and_telemetry ^ (value_and_telemetry >> 4) ^ (value_and_telemetry >> 8)) & 0xF);
}

/// The frame for an 11-bit value (values above 2047 are clamped to 2047).
constexpr std::uint16_t encodeDshot(std::uint16_t value, bool telemetry) {
  const std::uint16_t v11 = value > kDshotMaxThrottle ? kDshotMaxThrottle : value;
  const auto packet = static_cast<std::uint16_t>((v11 << 1) | (telemetry ? 1 : 0));
  return static_cast<std::uint16_t>((packet << 4) | dshotChecksum(packet));
}

enum class DshotKind : std::uint8_t { kStop, kCommand, kThrottle };

struct DshotFrame {
  std::uint16_t value = 0;  ///< 0..2047
  bool telemetry = false;
  DshotKind kind = DshotKind::kStop;
};

/// Decodes a frame; false (and `out` untouched) when the checksum does not match.
[[nodiscard]] constexpr bool decodeDshot(std::uint16_t frame, DshotFrame& out) {
  const auto packet = static_cast<std::uint16_t>(frame >> 4);
  if (dshotChecksum(packet) != (frame & 0xF)) return false;
  out.value = static_cast<std::uint16_t>(packet >> 1);
  out.telemetry = (packet & 1) != 0;
  out.kind = out.value == kDshotStop         ? DshotKind::kStop
             : out.value <= kDshotMaxCommand ? DshotKind::kCommand
                                             : DshotKind::kThrottle;
  return true;
}

/// The motors' thrust curve, shared by the flight computer and the ESC model: the ESC holds the
/// rotor speed proportional to the throttle share x = (value - 48) / 1999, and thrust grows with
/// the square of speed, so force = max_force x^2 (0 N at the lowest throttle step).
struct ThrustCurve {
  double max_force_n = 9000;

  /// Throttle value (48..2047) whose force is closest to force_n (clamped to 0..max).
  std::uint16_t throttleFor(double force_n) const;
  /// Force of a throttle value (48..2047; below 48: 0).
  double forceAt(std::uint16_t throttle_value) const;
  /// Rotor-speed share (0..1) of a throttle value.
  static double speedShare(std::uint16_t throttle_value);
};

}  // namespace airtube::esc
