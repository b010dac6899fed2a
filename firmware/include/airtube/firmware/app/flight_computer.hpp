#pragma once
/// @file
/// The flight computer over the serial link (hil/PROTOCOL.md): a thin transport around the
/// FlightCore. Bytes in (route, state, telemetry) become core calls; the core's commands go out
/// as COMMAND and STATUS frames. The board calls onTick() from its own timer so that the
/// failsafe runs when states stop arriving. The Cortex-M7 image runs it on its UART; the host
/// tests run it on buffers. No heap; one object, constructed statically.
///
/// Signed links run in sessions (hil/PROTOCOL.md "Sessions"): the firmware acts on nothing
/// until the bridge has answered its SESSION_CHALLENGE, a fresh number, with a signed
/// SESSION_OPEN of that number. The opening's timestamp anchors the firmware's clock (its own
/// timer from then on, never behind the newest frame accepted), and only later frames, at most
/// kTimestampFutureSkew ahead of that clock and kTimestampPastWindow behind it, are accepted.
/// So nothing recorded before the session (yesterday's frames, a rebooted board's) is taken, a
/// frame dated ahead is refused past the skew and locks the bridge out for no longer, and a
/// bridge locked out (restarted, or its clock moved) is challenged again and opens a new
/// session.

#include <cstddef>
#include <cstdint>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/link/frame_authenticator.hpp"
#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::app {

/// A monotonic 32-bit tick counter (a hardware timer on the board) and its frequency.
struct Clock {
  std::uint32_t (*ticks)() = nullptr;  ///< counts up, wraps
  std::uint32_t hz = 1;
};

template <typename Scalar>
class FlightComputer {
 public:
  /// `stack_peak` (may be null) reports the painted-stack high-water mark in bytes.
  void init(const Clock& clock, std::uint32_t (*stack_peak)() = nullptr);
  /// The link's security, set once at start. kSigned: only frames signed with `key` by the
  /// bridge are acted on, and every frame sent is signed. kInsecure: an explicit unsigned run.
  /// kNoKey: no key was provisioned and no insecure run was asked for: every frame is dropped
  /// (the vehicle cannot be commanded by anyone). Until configured: kInsecure (host tests).
  enum class Security : std::uint8_t { kSigned, kInsecure, kNoKey };
  /// A session whose bridge has had no frame accepted for this long is challenged again (the
  /// core's stale limit: the bridge has been locked out as long as a failsafe takes).
  static constexpr std::uint64_t kLockedOutUs = 300000;
  void configureSecurity(Security security, const std::uint8_t* key = nullptr);
  Security security() const { return security_; }

  /// Consumes received bytes; the frames to send are written to `out` (capacity `capacity`).
  /// Returns the number of bytes written. At most one state is answered per call, so a caller
  /// that feeds a byte at a time sees every answer.
  std::size_t onBytes(const std::uint8_t* data, std::size_t size, std::uint8_t* out,
                      std::size_t capacity);
  /// The board's timer (at least once a control period): when states have stopped, the
  /// failsafe command and status frames are written to `out`. Before that (no new command for
  /// a period, but not yet stale), the last COMMAND again, unchanged, as a DShot driver keeps
  /// the ESCs' signal: they cut on signal loss sooner than the failsafe begins.
  std::size_t onTick(std::uint8_t* out, std::size_t capacity);

  const link::LinkCounters& linkCounters() const { return decoder_.counters(); }
  const link::AuthCounters& authCounters() const { return auth_.counters(); }
  /// Frames dropped because no key was provisioned (Security::kNoKey).
  std::uint32_t framesWithoutKey() const { return no_key_drops_; }
  std::uint32_t payloadsRejected() const { return payloads_rejected_; }
  std::uint32_t routeMessagesRefused() const { return route_refused_; }
  [[nodiscard]] bool routeReady() const { return core_.phase() != Phase::kNoRoute; }
  /// The board was reset in flight (it learnt so at boot, from memory a reset keeps): the next
  /// route accepted rejoins the flight under way (FlightCore::rejoinAfterReset).
  void setResetInFlight(bool reset_in_flight) { reset_in_flight_ = reset_in_flight; }
  /// Airborne or between two legs: a reset now is a reset in flight.
  [[nodiscard]] bool inFlight() const {
    return core_.phase() == Phase::kFlying || core_.phase() == Phase::kGroundIdle;
  }
  [[nodiscard]] bool landed() const { return core_.missionComplete(); }
  std::uint32_t steps() const { return core_.counters().steps; }
  [[nodiscard]] bool sessionOpen() const { return session_open_; }
  /// COMMAND frames sent again on the timer to keep the ESCs' signal (see onTick).
  std::uint32_t commandRefreshes() const { return command_refreshes_; }
  std::uint32_t sessionsOpened() const { return sessions_opened_; }
  /// Signed frames dropped because no session was open, and openings of an old number.
  std::uint32_t framesWithoutSession() const { return no_session_drops_; }
  std::uint32_t staleOpenings() const { return stale_opens_; }
  /// The firmware's clock in timestamp units (0: no session yet).
  std::uint64_t sessionNow10us();
  const FlightCore<Scalar>& core() const { return core_; }
  /// Microseconds of the board's clock (the 32-bit tick counter extended to 64 bits).
  std::uint64_t nowUs();

 private:
  std::size_t handle(const link::Frame& f, std::uint8_t* out, std::size_t capacity);
  std::size_t onCommit(const link::RouteCommitMsg& m, std::uint8_t* out, std::size_t capacity);
  std::size_t answer(const CoreCommand& c, std::uint32_t step_ticks, std::uint8_t* out,
                     std::size_t capacity);
  template <typename Msg>
  std::size_t send(const Msg& m, std::uint8_t* out, std::size_t capacity);
  [[nodiscard]] bool routeMessageAllowed();
  [[nodiscard]] bool authenticate(const link::Frame& f);
  /// A SESSION_OPEN frame: opens the session when it carries the current number.
  void onSessionOpen(const link::Frame& f);
  /// A SESSION_CHALLENGE when one is due (no session, or the bridge locked out), at most one a
  /// control period.
  std::size_t challengeIfDue(std::uint8_t* out, std::size_t capacity);
  /// The timing of received frames, mixed in while a challenge may be needed: the number's
  /// freshness on a board without a random source (its own arrival-time jitter).
  void mixArrival();
  void newNonce();

  Clock clock_;
  std::uint32_t (*stack_peak_)() = nullptr;
  std::uint32_t last_ticks_ = 0;
  std::uint64_t elapsed_ticks_ = 0;
  link::FrameDecoder decoder_;
  Security security_ = Security::kInsecure;
  link::SigningKey key_;
  link::FrameAuthenticator auth_;
  link::TimestampSource tx_time_;
  std::uint32_t no_key_drops_ = 0;
  std::uint32_t sign_ticks_ = 0;  ///< ticks checking the last state frame and signing the answer
  link::Frame frame_;
  route::RouteDescription staged_;  ///< the route being received
  FlightCore<Scalar> core_;
  std::uint32_t payloads_rejected_ = 0, route_refused_ = 0;
  std::uint8_t tx_seq_ = 0;
  // Sessions (signed links only).
  bool session_open_ = false, challenge_due_ = false;
  std::uint64_t nonce_ = 0;
  std::uint8_t entropy_[crypto::kSha256DigestBytes] = {};
  std::uint32_t sessions_opened_ = 0, no_session_drops_ = 0, stale_opens_ = 0;
  std::uint64_t clock_anchor_10us_ = 0, clock_anchor_us_ = 0;
  std::uint64_t last_accept_us_ = 0, last_challenge_us_ = 0;
  bool challenged_ = false;  ///< a challenge has been sent at least once
  bool reset_in_flight_ = false;
  link::CommandMsg last_command_;
  bool have_command_ = false;
  std::uint64_t last_command_us_ = 0;
  std::uint32_t command_refreshes_ = 0;
};

extern template class FlightComputer<double>;
extern template class FlightComputer<float>;

}  // namespace airtube::app
