#pragma once
/// @file
/// The flight computer's application over the serial link, independent of the board: bytes in
/// (route, state, telemetry), bytes out (route acknowledgement, DShot command, status). The
/// Cortex-M7 image runs it on its UART with SysTick as the clock; the host tests run it on
/// buffers. No heap; one object, constructed statically.

#include <cstddef>
#include <cstdint>

#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/esc/esc_commander.hpp"
#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::app {

/// A monotonic tick counter (SysTick on the board) and its frequency.
struct Clock {
  std::uint32_t (*ticks)() = nullptr;  ///< counts up, wraps
  std::uint32_t hz = 1;
};

template <typename Scalar>
class FlightComputer {
 public:
  /// `stack_peak` (may be null) reports the painted-stack high-water mark in bytes.
  void init(const Clock& clock, std::uint32_t (*stack_peak)() = nullptr);

  /// Consumes received bytes; the frames to send are written to `out` (capacity `capacity`).
  /// Returns the number of bytes written. At most one state is answered per call, so a caller
  /// that feeds a byte at a time sees every answer.
  std::size_t onBytes(const std::uint8_t* data, std::size_t size, std::uint8_t* out,
                      std::size_t capacity);

  const link::LinkCounters& linkCounters() const { return decoder_.counters(); }
  std::uint32_t payloadsRejected() const { return payloads_rejected_; }
  bool routeReady() const { return route_ready_; }
  bool landed() const { return landed_; }
  std::uint32_t steps() const { return steps_; }

 private:
  std::size_t handle(const link::Frame& f, std::uint8_t* out, std::size_t capacity);
  std::size_t onState(const link::StateMsg& m, std::uint8_t* out, std::size_t capacity);
  std::size_t onCommit(const link::RouteCommitMsg& m, std::uint8_t* out, std::size_t capacity);
  template <typename Msg>
  std::size_t send(const Msg& m, std::uint8_t* out, std::size_t capacity);

  Clock clock_;
  std::uint32_t (*stack_peak_)() = nullptr;
  link::FrameDecoder decoder_;
  link::Frame frame_;
  route::RouteDescription route_;
  route::RoutePlan plan_;
  control::MpcController<Scalar> controller_;
  esc::EscCommander commander_;
  link::CommandMsg last_command_;
  link::StatusMsg last_status_;
  double landing_tolerance_m_ = 2.0;
  std::int64_t last_utime_ = -1;
  std::uint32_t payloads_rejected_ = 0, steps_ = 0;
  std::uint8_t tx_seq_ = 0;
  bool route_ready_ = false, landed_ = false, rearm_ = false;
};

extern template class FlightComputer<double>;
extern template class FlightComputer<float>;

}  // namespace airtube::app
