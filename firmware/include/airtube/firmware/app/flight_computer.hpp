#pragma once
/// @file
/// The flight computer over the serial link (hil/PROTOCOL.md): a thin transport around the
/// FlightCore. Bytes in (route, state, telemetry) become core calls; the core's commands go out
/// as COMMAND and STATUS frames. The board calls onTick() from its own timer so that the
/// failsafe runs when states stop arriving. The Cortex-M7 image runs it on its UART; the host
/// tests run it on buffers. No heap; one object, constructed statically.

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
  void configureSecurity(Security security, const std::uint8_t* key = nullptr);
  Security security() const { return security_; }

  /// Consumes received bytes; the frames to send are written to `out` (capacity `capacity`).
  /// Returns the number of bytes written. At most one state is answered per call, so a caller
  /// that feeds a byte at a time sees every answer.
  std::size_t onBytes(const std::uint8_t* data, std::size_t size, std::uint8_t* out,
                      std::size_t capacity);
  /// The board's timer (at least once a control period): when states have stopped, the
  /// failsafe command and status frames are written to `out`.
  std::size_t onTick(std::uint8_t* out, std::size_t capacity);

  const link::LinkCounters& linkCounters() const { return decoder_.counters(); }
  const link::AuthCounters& authCounters() const { return auth_.counters(); }
  /// Frames dropped because no key was provisioned (Security::kNoKey).
  std::uint32_t framesWithoutKey() const { return no_key_drops_; }
  std::uint32_t payloadsRejected() const { return payloads_rejected_; }
  std::uint32_t routeMessagesRefused() const { return route_refused_; }
  bool routeReady() const { return core_.phase() != Phase::kNoRoute; }
  bool landed() const { return core_.missionComplete(); }
  std::uint32_t steps() const { return core_.counters().steps; }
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
  bool routeMessageAllowed();
  bool authenticate(const link::Frame& f);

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
};

extern template class FlightComputer<double>;
extern template class FlightComputer<float>;

}  // namespace airtube::app
