#pragma once
/// @file
/// The payloads of the serial link (hil/PROTOCOL.md), little-endian, fixed size. decode()
/// checks the id, the exact size and that every number is finite; a payload that fails is
/// dropped by the caller and counted.

#include <cstddef>
#include <cstdint>

#include "airtube/firmware/link/serial_frame.hpp"
#include "airtube/firmware/model/state_layout.hpp"
#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::link {

/// Bridge -> firmware: the vehicle state (109 bytes).
struct StateMsg {
  static constexpr MessageId kId = MessageId::kState;
  std::int64_t utime = 0;  ///< simulated time, us
  std::uint32_t boot_id =
      0;  ///< the state source's run id (changes at each start of the simulator)
  double x[model::kNumStates] = {};  ///< position, velocity, Euler angles, body rates (SI)
  std::uint8_t on_ground = 0;
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Firmware -> bridge: the four DShot words (17 bytes).
struct CommandMsg {
  static constexpr MessageId kId = MessageId::kCommand;
  std::int64_t state_utime = 0;
  std::uint16_t dshot[4] = {};
  std::uint8_t armed = 0;
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Firmware -> bridge: what the step cost and did (49 bytes).
struct StatusMsg {
  static constexpr MessageId kId = MessageId::kStatus;
  enum Flags : std::uint8_t {
    kFallback = 1,
    kHolding = 2,
    kLanded = 4,  ///< disarmed after landing at the route's last stop: the flight is over
    kInputRejected = 8,
    kFromTick = 16,  ///< sent on the firmware's own timer: no fresh state arrived (failsafe)
    kFinished = 32,  ///< disarmed, whether the route was completed or not
  };
  std::int64_t state_utime = 0;
  std::uint32_t step_ticks = 0;  ///< SysTick ticks of the control step (QP build + solve)
  std::uint32_t tick_hz = 0;     ///< SysTick clock
  std::uint16_t iterations = 0;
  std::uint8_t solver_status = 0;
  std::uint8_t flags = 0;
  std::uint32_t stack_peak_bytes = 0;  ///< painted-stack high-water mark
  std::uint32_t rx_dropped = 0;        ///< bad frames and payloads seen by the firmware
  std::uint16_t active_state_bounds = 0;
  std::uint8_t leg = 0;
  std::uint8_t precision_bytes = 8;  ///< 8: double controller, 4: float
  std::uint8_t rung = 0;             ///< app::Rung of the failsafe ladder
  std::uint8_t phase = 0;            ///< app::Phase
  std::uint16_t states_refused = 0;  ///< states refused by time, sequence or run (saturates)
  std::uint32_t rx_frames_ok = 0;
  std::uint32_t auth_dropped = 0;  ///< frames dropped by the signature check (or for no key)
  std::uint32_t sign_ticks = 0;    ///< ticks checking the state's tag and signing the answer
  std::uint8_t security = 0;       ///< FlightComputer::Security: 0 signed, 1 insecure, 2 no key
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Bridge -> firmware: the ESCs' arming, as telemetry reports it (9 bytes).
struct TelemetryMsg {
  static constexpr MessageId kId = MessageId::kTelemetry;
  std::int64_t utime = 0;
  std::uint8_t armed_mask = 0;  ///< bit i: ESC i+1 armed
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Firmware -> bridge: the number a session must be opened with (12 bytes). Sent (signed) while
/// the firmware has no session, and when the bridge's frames have been refused for a while
/// (a bridge restarted, or one whose clock jumped); a new number after every opening, so no
/// opening can be used twice (hil/PROTOCOL.md "Sessions").
struct SessionChallengeMsg {
  static constexpr MessageId kId = MessageId::kSessionChallenge;
  std::uint64_t nonce = 0;
  std::uint32_t sessions_opened = 0;  ///< sessions opened since the firmware started
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Bridge -> firmware: opens the session of `nonce` (8 bytes). Its signed timestamp is the
/// session's start: the firmware's clock is anchored on it, and only frames newer than it are
/// accepted in the session.
struct SessionOpenMsg {
  static constexpr MessageId kId = MessageId::kSessionOpen;
  std::uint64_t nonce = 0;
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Bridge -> firmware: the route's limits and its speed plan's drag, forecast wind and tilt
/// limit (80 bytes; route_plan.hpp, PlanLimits).
struct RouteLimitsMsg {
  static constexpr MessageId kId = MessageId::kRouteLimits;
  double cruise_altitude_m = 100, cruise_speed_mps = 50, max_accel_mps2 = 2, max_climb_mps = 5,
         dwell_s = 30;
  double drag_per_mass_1pm = 0, forecast_wind_east_mps = 0, forecast_wind_north_mps = 0,
         tilt_limit_deg = 0, tilt_margin_deg = 5;
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Bridge -> firmware: one stop (66 bytes: index, x, y, name length, 48 name bytes).
struct RouteStopMsg {
  static constexpr MessageId kId = MessageId::kRouteStop;
  std::uint8_t index = 0;
  double x_m = 0, y_m = 0;
  /// The name's bytes on the wire: the longest name and its terminating zero.
  static constexpr int kNameBytes = route::kMaxStopNameLength + 1;
  char name[kNameBytes] = {};  ///< zero-terminated
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

static_assert(
    RouteStopMsg::kNameBytes == 48,
    "hil/PROTOCOL.md: ROUTE_STOP carries 48 name bytes (another length: another protocol)");

/// Bridge -> firmware: via point `via` on the way to stop `stop` (26 bytes).
struct RouteViaMsg {
  static constexpr MessageId kId = MessageId::kRouteVia;
  std::uint8_t stop = 0, via = 0;
  double x_m = 0, y_m = 0, z_m = 0;
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Bridge -> firmware: build the plan of the stops sent and set up the controller (30 bytes).
struct RouteCommitMsg {
  static constexpr MessageId kId = MessageId::kRouteCommit;
  std::uint8_t num_stops = 0;
  /// Sent in one byte, the controller options: bit 0 the profile, bit 1 the tube frame, bit 2
  /// the controller.
  std::uint8_t profile = 0;     ///< 0 default, 1 seed
  std::uint8_t tube_frame = 0;  ///< 0 world box, 1 path frame (control::TubeFrame)
  /// 0 tracking, 1 contouring (control::ControllerKind), with the firmware's default progress
  /// settings (minimum time, the comfort limits of ProgressLimits).
  std::uint8_t controller = 0;
  double tube_radius_m = 50, attitude_limit_deg = 30, landing_tolerance_m = 2;
  std::uint32_t route_crc = 0;  ///< routeCrc32() of everything sent, this message included
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

/// Firmware -> bridge: the plan and controller set-up result (16 bytes).
struct RouteAckMsg {
  static constexpr MessageId kId = MessageId::kRouteAck;
  enum Result : std::uint8_t {
    kAccepted = 0,
    kLocked = 1,       ///< refused: armed or airborne (routes are locked in flight)
    kCrcMismatch = 2,  ///< the route received differs from the one sent: send it again
    kPlanError = 3,    ///< see plan_error
    kSetupError = 4,   ///< see setup_error
  };
  std::uint8_t result = kAccepted;
  std::uint8_t plan_error = 0, setup_error = 0;  ///< route::PlanError, control::SetupError
  double plan_duration_s = 0;
  std::uint8_t precision_bytes = 8;
  std::uint32_t route_crc = 0;  ///< routeCrc32() of what the firmware received
  [[nodiscard]] std::size_t encode(std::uint8_t* buf, std::size_t capacity) const;
  [[nodiscard]] bool decode(const Frame& f);
};

}  // namespace airtube::link
