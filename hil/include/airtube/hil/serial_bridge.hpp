#pragma once
// Processor in the loop: the bridge's side of the serial link to the firmware image (QEMU's
// UART as a TCP server). It sends the route, forwards each LCM state down the wire, runs the
// firmware's DShot commands through the ESC model, and speaks for the flight computer on LCM
// (its heartbeat and controller status, with the step's instruction count).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <utility>

#include "airtube/esc_command_t.hpp"
#include "airtube/firmware/link/frame_authenticator.hpp"
#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/firmware/route/route_plan.hpp"
#include "airtube/hil/board_link.hpp"
#include "airtube/hil/esc_bridge_node.hpp"
#include "airtube/hil/frame_translate.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/route_handover.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission_t.hpp"

namespace airtube::hil {

struct SerialOptions {
  BoardLinkOptions link;  ///< the board's endpoint and its timeouts (board_link.hpp)
  /// The mission handed over to the firmware: the route as the flight computer holds it (read
  /// from its file and speed-planned by the program that starts the bridge), and the mission's
  /// record (tools/mission), whose profile, tube, controller and limits go into the route's
  /// commit and which the bridge publishes, as the flight computer does, for the flight record.
  route::RouteDescription route;
  airtube::mission_t mission{};
  double ack_timeout_s = 20;   ///< the whole route hand-over (all resends), absolute
  int route_attempts = 5;      ///< route transfers until the CRCs match
  double link_timeout_s = 30;  ///< no byte from the firmware for this long: the link is dead
  /// Instructions to time on a 480 MHz Cortex-M7 (or, with cpu_hz 168e6, the STM32F405's
  /// M4F): the M7 is dual-issue, but double-precision FP (3-cycle multiply-add latency) and
  /// flash wait states make 1.5 cycles per instruction a conservative figure; the M4F is
  /// single-issue with 1-cycle single-precision FP, and its flash accelerator hides most wait
  /// states, so 1.5 holds there too (frame_translate.hpp).
  InstructionClock clock;
  std::string step_log;  ///< CSV of every step's timing (optional)
  /// Test only: during the flight, forged frames (unsigned, signed with another key, and a
  /// replay of a frame sent earlier) of route and state messages go down the wire among the
  /// real ones, once a second from this many seconds after the route's acceptance (0: none).
  double forge_frames_after_s = 0;
  /// For tests: every frame sent to the firmware is also appended to this file (another run's
  /// --replay-frames), and the frames of this file (at most kMaxReplayBytes of them) are sent
  /// to the firmware before anything else: what a recorder of the wire could play back to a
  /// board that has just started.
  std::string capture_frames;
  std::string replay_frames;
  /// For tests: from this many seconds after the route (0: never), unsigned and badly signed
  /// STATE frames at flood_frames_rate a second, to the end of the flight.
  double flood_frames_after_s = 0;
  double flood_frames_rate = 500;
  /// Fault injection: at the first state at or after this simulated time the board's emulator
  /// (process board_pid) is killed (SIGKILL), as a flight computer that dies (-1: never).
  double kill_board_at_s = -1;
  int board_pid = 0;
  /// Fault injection: at the first state at or after this simulated time the emulator resets
  /// the board (QEMU's `system_reset`, sent to its monitor socket board_monitor), before the
  /// board answers that state (-1: never).
  double reset_board_at_s = -1;
  std::string board_monitor;
};

class SerialBridge {
 public:
  /// `key` null: an explicit insecure run (frames unsigned, the firmware provisioned "AINS").
  /// On LCM the bridge speaks for the flight computer (signs as SenderId::kFlightComputer).
  SerialBridge(const SerialOptions& options, lcm::LCM& lcm, const Channels& channels,
               const KeyRing* keys);
  ~SerialBridge();
  /// Connects, sends the route, waits for the firmware's acknowledgement. Prints why on failure.
  [[nodiscard]] bool start();
  /// Reads what the firmware sent; false when the link is broken or silent too long.
  [[nodiscard]] bool poll();
  /// A descriptor that becomes readable when the firmware has sent something (for poll(2)).
  int waitDescriptor() const { return link_.waitDescriptor(); }
  void sendTelemetry(std::int64_t utime, std::uint8_t armed_mask);
  void printSummary() const;

  /// Called with each command the board sends.
  void setOnCommand(std::function<void(const airtube::esc_command_t&)> hook) {
    on_command_ = std::move(hook);
  }

 private:
  std::function<void(const airtube::esc_command_t&)> on_command_;
  void send(link::MessageId id, const std::uint8_t* payload, std::size_t size);
  void sendRoute();  ///< one transfer of the route (handover_)
  template <typename Msg>
  void sendMsg(const Msg& m) {
    std::uint8_t payload[link::kMaxPayload];
    const std::size_t n = m.encode(payload, sizeof payload);
    send(Msg::kId, payload, n);
  }
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string&);
  void handleFrame(const link::Frame& f);
  /// A write to the step log failed: said once, and the log is closed (never a partial row).
  void stopStepLog();
  // One a message the board sends; false when its payload does not decode (counted).
  [[nodiscard]] bool onSessionChallenge(const link::Frame& f);
  [[nodiscard]] bool onRouteAck(const link::Frame& f);
  [[nodiscard]] bool onCommandFrame(const link::Frame& f);
  [[nodiscard]] bool onStatusFrame(const link::Frame& f);
  void heartbeat(ProcessState state, std::int64_t utime);
  void sendForgedFrames();
  std::size_t encode(link::MessageId id, const std::uint8_t* payload, std::size_t size,
                     std::uint8_t* frame, std::size_t capacity);
  void write(const std::uint8_t* frame, std::size_t n);

  SerialOptions o_;
  BoardLink
      link_;  ///< the bytes, and their counts for the frame budget (docs/bench-rig.md "Bench rig")
  RouteHandover handover_;  ///< the route and its commit, as handed over (again after a reconnect)
  lcm::LCM& lcm_;
  SignedBus bus_;
  Channels ch_;
  const link::SigningKey* key_;
  link::FrameAuthenticator auth_;  ///< the firmware's frames
  link::TimestampSource tx_time_;
  std::uint8_t firmware_security_ = 255;  ///< from the first STATUS
  std::uint32_t firmware_auth_dropped_ = 0;
  double accepted_s_ = 0, last_forge_s_ = 0;
  std::int64_t forged_sent_ = 0;
  /// Sessions (signed links): the firmware's challenges answered with an opening, the first
  /// one awaited before the route goes out.
  std::int64_t sessions_opened_ = 0;
  std::uint8_t first_opening_[link::kMaxFrame] = {};  ///< the first SESSION_OPEN as sent
  std::size_t first_opening_size_ = 0;
  bool session_answered_ = false;
  /// Waits (polling the link) for the firmware's first challenge and answers it, sending a
  /// hello until it comes; false after `timeout_s`.
  [[nodiscard]] bool openSession(double timeout_s);
  /// --replay-frames: the recorded bytes to the firmware; false, said why, when unreadable.
  [[nodiscard]] bool replayRecordedFrames();
  static constexpr std::size_t kMaxReplayBytes = 16384;
  std::FILE* capture_ = nullptr;
  std::int64_t replayed_bytes_ = 0;
  /// --flood-frames-after: the frames due by now, sent.
  void floodFrames();
  std::int64_t flood_sent_ = 0;
  std::int64_t forged_before_state_ = 0;  ///< forged frames written before the last state
  std::int64_t forged_covered_ = 0;       ///< ... before the state the last status answered
  std::int64_t last_state_utime_sent_ = -1;
  std::uint8_t captured_[link::kMaxFrame] = {};  ///< a real signed frame, replayed as a forgery
  std::size_t captured_size_ = 0;
  // After a serial device came back: the route handed over again.
  bool handover_after_reconnect_ = false;
  int handover_attempts_ = 0;
  double handover_sent_s_ = 0;
  void handOverAgain();
  /// After a reconnect, states wait until the board has sent a status or a command (it is up,
  /// and says what it flies), at most kAwaitBoardS: a state written into a board still booting
  /// would be lost, and one sent before a stale board's failsafe report would hide it.
  bool awaiting_board_ = false;
  double reconnected_s_ = 0;
  std::int64_t states_held_ = 0;
  std::int64_t board_resets_ = 0;  ///< fresh sessions of a board that had been running
  double reset_sent_s_ = 0;        ///< --reset-board-at: when the reset was asked (wall clock)
  static constexpr double kAwaitBoardS = 1.0;
  link::FrameDecoder decoder_;
  link::Frame frame_;
  std::uint8_t tx_seq_ = 0;
  std::int64_t status_seq_ = 0, heartbeat_seq_ = 0, boot_id_ = 0;
  std::int64_t states_sent_ = 0, commands_ = 0, bad_payloads_ = 0, last_utime_ = -1;
  double last_rx_s_ = 0;
  bool landed_ = false, ack_ok_ = false, have_ack_ = false, ack_refused_ = false;
  std::int64_t route_resends_ = 0, tick_statuses_ = 0;
  std::int8_t max_rung_ = 0;
  airtube::esc_command_t pending_command_{};
  bool have_pending_command_ = false;
  double last_state_sent_s_ = 0;
  std::uint32_t max_states_refused_ = 0;
  bool in_firmware_failsafe_ = false;
  std::FILE* step_log_ = nullptr;
  std::int64_t max_instructions_ = 0, max_sign_instructions_ = 0, max_step_with_signing_ = 0;
  std::uint32_t max_stack_ = 0;
};

/// Asks QEMU, through its monitor socket, to reset the machine (its `system_reset`).
[[nodiscard]] bool resetBoard(const std::string& monitor_path);

/// The ESC bridge flown by a board over the serial link: the link started (a session, the route
/// handed over), the board's commands into the ESCs, their arming back to it as telemetry, until
/// the bridge ends; then the link's summary. The bridge's exit code, 3 when the link does not
/// start.
[[nodiscard]] int flyBoard(EscBridgeNode& bridge, SerialBridge& link);

}  // namespace airtube::hil
