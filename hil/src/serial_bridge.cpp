#include "airtube/hil/serial_bridge.hpp"
#include "airtube/hil/diagnostic.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <iostream>
#include <limits>
#include <thread>

#include "airtube/controller_status_t.hpp"
#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/link/route_transfer.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/frame_translate.hpp"
#include "airtube/hil/lcm_translate.hpp"
#include "airtube/vehicle_state_t.hpp"

namespace airtube::hil {
namespace {

double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

SerialBridge::SerialBridge(const SerialOptions& options, lcm::LCM& lcm, const Channels& channels,
                           const KeyRing* keys)
    : o_(options),
      link_(options.link),
      handover_(options.route, options.mission),
      lcm_(lcm),
      bus_(lcm, keys, link::SenderId::kFlightComputer),
      ch_(channels),
      key_(keys != nullptr ? keys->serialKey() : nullptr) {
  boot_id_ = wallUtime();
  auth_.configure(key_, link::SenderId::kFlightComputer);
  decoder_.setSequenceCheck(key_ == nullptr);
}

SerialBridge::~SerialBridge() {
  if (step_log_ != nullptr && std::fclose(step_log_) != 0) {
    printDiagnostic("airtube-hil: %s: the last steps could not be written\n", o_.step_log.c_str());
  }
  if (capture_ != nullptr && std::fclose(capture_) != 0) {
    printDiagnostic("airtube-hil: %s: the last frames could not be written\n",
                    o_.capture_frames.c_str());
  }
}

std::size_t SerialBridge::encode(link::MessageId id, const std::uint8_t* payload, std::size_t size,
                                 std::uint8_t* frame, std::size_t capacity) {
  if (key_ == nullptr) return link::encodeFrame(id, tx_seq_++, payload, size, frame, capacity);
  const std::uint64_t t = tx_time_.next(link::timestampFromUnixUs(wallUtime()));
  return link::encodeSignedFrame(id, tx_seq_++, payload, size, *key_, link::SenderId::kBridge, t,
                                 frame, capacity);
}

void SerialBridge::send(link::MessageId id, const std::uint8_t* payload, std::size_t size) {
  std::uint8_t frame[link::kMaxFrame];
  const std::size_t n = encode(id, payload, size, frame, sizeof frame);
  if (id == link::MessageId::kState && captured_size_ == 0 && o_.forge_frames_after_s > 0 &&
      n <= sizeof captured_) {
    for (std::size_t i = 0; i < n; ++i) captured_[i] = frame[i];  // the replay's original
    captured_size_ = n;
  }
  write(frame, n);
}

bool SerialBridge::replayRecordedFrames() {
  std::FILE* in = std::fopen(o_.replay_frames.c_str(), "rb");
  if (in == nullptr) {
    std::cerr << "airtube-hil: --replay-frames " << o_.replay_frames << ": cannot be read\n";
    return false;
  }
  std::uint8_t bytes[kMaxReplayBytes];
  const std::size_t n = std::fread(bytes, 1, sizeof bytes, in);
  static_cast<void>(std::fclose(in));  // read only: what was read is all that is needed
  write(bytes, n);
  replayed_bytes_ = static_cast<std::int64_t>(n);
  printDiagnostic(
      "airtube-hil: played back %zu bytes of frames recorded earlier (%s) to the "
      "firmware before anything else\n",
      n, o_.replay_frames.c_str());
  return true;
}

void SerialBridge::write(const std::uint8_t* frame, std::size_t n) {
  if (capture_ != nullptr && std::fwrite(frame, 1, n, capture_) != n) {
    printDiagnostic("airtube-hil: --capture-frames %s: a write failed; the capture stops here\n",
                    o_.capture_frames.c_str());
    static_cast<void>(std::fclose(capture_));
    capture_ = nullptr;
  }
  link_.write(frame, n);
}

void SerialBridge::sendRoute() {
  handover_.transfer([this](const auto& message) { sendMsg(message); });
}

bool resetBoard(const std::string& monitor_path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (monitor_path.size() >= sizeof address.sun_path) {
    ::close(fd);
    return false;
  }
  std::strcpy(address.sun_path, monitor_path.c_str());
  bool ok = ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  const char command[] = "system_reset\n";
  ok = ok && ::write(fd, command, sizeof command - 1) == static_cast<ssize_t>(sizeof command - 1);
  // Give the monitor the line before the socket closes.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::close(fd);
  return ok;
}

void SerialBridge::handOverAgain() {
  handover_after_reconnect_ = true;
  ++handover_attempts_;
  handover_sent_s_ = nowS();
  sendRoute();
}

void SerialBridge::stopStepLog() {
  printDiagnostic("airtube-hil: --step-log %s: a write failed; the step log stops here\n",
                  o_.step_log.c_str());
  static_cast<void>(std::fclose(step_log_));
  step_log_ = nullptr;
}

bool SerialBridge::start() {
  if (!link_.open()) return false;
  if (!o_.step_log.empty()) {
    step_log_ = std::fopen(o_.step_log.c_str(), "w");
    if (step_log_ == nullptr) {
      std::cerr << "airtube-hil: cannot write " << o_.step_log << "\n";
      return false;
    }
    if (std::fprintf(step_log_,
                     "state_utime,ticks,tick_hz,instructions,estimated_us,iterations,"
                     "solver_status,flags,stack_peak_bytes,precision_bytes,sign_instructions,"
                     "step_with_signing_instructions\n") < 0) {
      stopStepLog();
    }
  }
  if (!std::isfinite(o_.mission.tube_radius_m) || o_.mission.tube_radius_m <= 0 ||
      o_.route.num_stops < 2) {
    std::cerr << "airtube-hil: the mission handed to the bridge has no route or no tube radius\n";
    return false;
  }
  if (!o_.replay_frames.empty() && !replayRecordedFrames()) return false;
  if (!o_.capture_frames.empty()) {
    capture_ = std::fopen(o_.capture_frames.c_str(), "wb");
    if (capture_ == nullptr) {
      std::cerr << "airtube-hil: --capture-frames " << o_.capture_frames << ": cannot be written\n";
      return false;
    }
  }
  if (key_ != nullptr && !openSession(o_.ack_timeout_s)) return false;
  // Send the route until the firmware's CRC of what it received matches ours; the whole
  // hand-over has one deadline (a stream of unrelated bytes does not extend it).
  const double deadline = nowS() + o_.ack_timeout_s;
  for (int attempt = 1; !ack_ok_; ++attempt) {
    if (attempt > o_.route_attempts) {
      std::cerr << "airtube-hil: the firmware's route CRC did not match ours after "
                << o_.route_attempts << " transfers\n";
      return false;
    }
    have_ack_ = false;
    sendRoute();
    const double attempt_deadline =
        std::min(deadline, nowS() + o_.ack_timeout_s / o_.route_attempts);
    while (!have_ack_ && nowS() < attempt_deadline) {
      if (!poll()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (nowS() >= deadline && !have_ack_) {
      std::cerr << "airtube-hil: the firmware did not acknowledge the route within "
                << o_.ack_timeout_s << " s\n";
      return false;
    }
    if (have_ack_ && ack_refused_) return false;  // a refusal that another transfer cannot fix
    if (have_ack_ && !ack_ok_) ++route_resends_;
  }
  if (!ack_ok_) return false;
  accepted_s_ = nowS();
  lcm_.subscribe(ch_.state(), &SerialBridge::onState, this);
  heartbeat(ProcessState::kRunning, 0);
  return true;
}

bool SerialBridge::openSession(double timeout_s) {
  // The hello: an opening of no number, which the firmware answers with its challenge (its
  // arrival time is part of the number).
  const double deadline = nowS() + timeout_s;
  double last_hello_s = -1;
  while (!session_answered_) {
    if (nowS() >= deadline) {
      std::cerr << "airtube-hil: the firmware sent no session challenge within " << timeout_s
                << " s (does it hold the same key?)\n";
      return false;
    }
    if (last_hello_s < 0 || nowS() - last_hello_s > 1.0) {
      sendMsg(link::SessionOpenMsg{});
      last_hello_s = nowS();
    }
    if (!poll()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

bool SerialBridge::poll() {
  std::uint8_t buf[4096];
  if (link_.unplugged()) {
    // Unplugged: reopened every 100 ms; the firmware flies on its own clock meanwhile (the
    // failsafe ladder), and the simulator asks again for the step that was lost.
    switch (link_.reconnect()) {
      case BoardLink::Reconnect::kGaveUp:
        return false;
      case BoardLink::Reconnect::kWaiting:
        return true;
      case BoardLink::Reconnect::kBack:
        break;
    }
    last_rx_s_ = nowS();
    printDiagnostic(
        "airtube-hil: the serial device %s is back after %.2f s (reconnect %lld); "
        "handing the route over again (a board that was reset needs it; one that kept "
        "flying refuses it as locked)\n",
        link_.device().path.c_str(), link_.lastAbsenceS(),
        static_cast<long long>(link_.counters().reconnects));
    decoder_.dropPartialFrame();  // bytes of a frame cut by the unplug are not a frame
    awaiting_board_ = true;
    reconnected_s_ = nowS();
    handover_attempts_ = 0;
    handOverAgain();
    return true;
  }
  // An acknowledgement lost on a line just plugged in: the route again, a second a try.
  if (handover_after_reconnect_ && nowS() - handover_sent_s_ > 1.0) {
    if (handover_attempts_ < o_.route_attempts) {
      handOverAgain();
    } else {
      handover_after_reconnect_ = false;
      std::cerr << "airtube-hil: no answer to the route after the reconnect (" << handover_attempts_
                << " transfers); the states it gets decide what it flies\n";
    }
  }
  if (awaiting_board_ && nowS() - reconnected_s_ > kAwaitBoardS) {
    awaiting_board_ = false;  // a board that only answers states: give it states
    printDiagnostic(
        "airtube-hil: the board said nothing within %.1f s of the reconnect; "
        "forwarding states again\n",
        kAwaitBoardS);
  }
  for (;;) {
    std::size_t n = 0;
    const BoardLink::Read r = link_.read(buf, sizeof buf, n);
    if (r == BoardLink::Read::kNothing) break;
    if (r == BoardLink::Read::kUnplugged) return true;
    if (r == BoardLink::Read::kClosed) return false;
    last_rx_s_ = nowS();
    for (std::size_t i = 0; i < n; ++i) {
      if (!decoder_.push(buf[i], frame_)) continue;
      // A challenge is taken on its tag alone: the firmware has no time before a session, and
      // an old one played back only earns an opening the firmware refuses.
      const bool challenge =
          frame_.id == static_cast<std::uint8_t>(link::MessageId::kSessionChallenge);
      const link::AuthVerdict v = challenge
                                      ? auth_.checkTag(frame_)
                                      : auth_.check(frame_, link::timestampFromUnixUs(wallUtime()));
      if (v == link::AuthVerdict::kAccepted) {
        // A status (or a command) says the board is up and what it flies: states may go again.
        // Not its answer to the route: a board that went stale during the gap reports its
        // failsafe on its own clock once a period, and a state sent before that report would
        // end the failsafe unrecorded.
        const auto id = static_cast<link::MessageId>(frame_.id);
        if (id == link::MessageId::kStatus || id == link::MessageId::kCommand) {
          awaiting_board_ = false;
        }
        handleFrame(frame_);
      }  // else counted
    }
  }
  static double last_beat = 0;
  if (nowS() - last_beat > 1.0) {
    heartbeat(landed_ ? ProcessState::kFinished : ProcessState::kRunning, last_utime_);
    last_beat = nowS();
  }
  if (o_.flood_frames_after_s > 0 && ack_ok_ && !landed_ &&
      nowS() - accepted_s_ > o_.flood_frames_after_s) {
    floodFrames();
  }
  if (o_.forge_frames_after_s > 0 && ack_ok_ && !landed_ &&
      nowS() - accepted_s_ > o_.forge_frames_after_s && nowS() - last_forge_s_ > 1.0) {
    sendForgedFrames();
    last_forge_s_ = nowS();
  }
  if (have_ack_ && !landed_ && states_sent_ > 0 && nowS() - last_rx_s_ > o_.link_timeout_s) {
    std::cerr << "airtube-hil: no byte from the firmware for " << o_.link_timeout_s << " s\n";
    return false;
  }
  return true;
}

void SerialBridge::onState(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  airtube::vehicle_state_t m;
  if (!bus_.receive(rbuf, channel, link::SenderId::kSimulator, m)) return;  // counted
  link::StateMsg s;
  if (!toStateFrame(m, s)) {
    ++bad_payloads_;  // never sent down the wire: the firmware would refuse it anyway
    return;
  }
  if (awaiting_board_) {
    ++states_held_;  // the simulator asks again for it
    return;
  }
  if (o_.kill_board_at_s >= 0 && o_.board_pid > 0 &&
      static_cast<double>(m.utime) * 1e-6 >= o_.kill_board_at_s - 1e-9) {
    printDiagnostic(
        "airtube-hil: --kill-board-at: the board (process %d) killed at the state "
        "of t = %.2f s\n",
        o_.board_pid, static_cast<double>(m.utime) * 1e-6);
    ::kill(o_.board_pid, SIGKILL);
    o_.kill_board_at_s = -1;
    return;  // this state never reaches it
  }
  if (o_.reset_board_at_s >= 0 &&
      static_cast<double>(m.utime) * 1e-6 >= o_.reset_board_at_s - 1e-9) {
    o_.reset_board_at_s = -1;
    printDiagnostic(
        "airtube-hil: --reset-board-at: the emulator resets the board at the "
        "state of t = %.2f s: %s\n",
        static_cast<double>(m.utime) * 1e-6, resetBoard(o_.board_monitor) ? "done" : "FAILED");
    reset_sent_s_ = nowS();
    return;  // this state never reaches it
  }
  forged_before_state_ = forged_sent_;
  last_state_utime_sent_ = s.utime;
  sendMsg(s);
  ++states_sent_;
  last_state_sent_s_ = nowS();
}

void SerialBridge::sendForgedFrames() {
  // What a rogue device on the wire could send: a route commit and a state that would take the
  // vehicle elsewhere, unsigned and signed with a key that is not the vehicle's, a state
  // signed with the vehicle's key but by a sender that is not the bridge, and a replay of the
  // first real state frame. The firmware must act on none of them.
  link::RouteCommitMsg commit;
  commit.num_stops = 2;
  commit.route_crc = handover_.crc();
  link::StateMsg state;
  state.utime = last_utime_ + 5000000;  // 5 s ahead
  state.x[0] = 2000;                    // 2 km east of the vehicle
  std::uint8_t payload[link::kMaxPayload], frame[link::kMaxFrame];
  std::uint8_t other_key_bytes[link::kKeyBytes];
  for (std::size_t i = 0; i < sizeof other_key_bytes; ++i) {
    other_key_bytes[i] = static_cast<std::uint8_t>(0xA0 + i);
  }
  link::SigningKey other_key;
  other_key.set(other_key_bytes);
  const std::uint64_t t = tx_time_.last() + 1000;  // newer than anything sent: not a replay
  auto forge = [&](link::MessageId id, std::size_t n, const link::SigningKey* key,
                   link::SenderId sender) {
    const std::size_t size = key == nullptr
                                 ? link::encodeFrame(id, tx_seq_, payload, n, frame, sizeof frame)
                                 : link::encodeSignedFrame(id, tx_seq_, payload, n, *key, sender, t,
                                                           frame, sizeof frame);
    write(frame, size);
    ++forged_sent_;
  };
  std::size_t n = commit.encode(payload, sizeof payload);
  forge(link::MessageId::kRouteCommit, n, nullptr, link::SenderId::kBridge);
  forge(link::MessageId::kRouteCommit, n, &other_key, link::SenderId::kBridge);
  n = state.encode(payload, sizeof payload);
  forge(link::MessageId::kState, n, nullptr, link::SenderId::kBridge);
  forge(link::MessageId::kState, n, &other_key, link::SenderId::kBridge);
  if (key_ != nullptr) {
    forge(link::MessageId::kState, n, key_, link::SenderId::kTool);
    // Signed as this bridge (a key holder, or a bridge whose clock was wrong), dated a second
    // past the firmware's skew and three years ahead: out of its window.
    auto forgeAt = [&](std::uint64_t at) {
      write(frame, link::encodeSignedFrame(link::MessageId::kState, tx_seq_, payload, n, *key_,
                                           link::SenderId::kBridge, at, frame, sizeof frame));
      ++forged_sent_;
    };
    const std::uint64_t now = link::timestampFromUnixUs(wallUtime());
    forgeAt(now + link::kTimestampFutureSkew + 100000);
    forgeAt(now + 3ULL * 365 * 24 * 3600 * 100000);
    // The opening of the first session again: its number is spent.
    if (first_opening_size_ > 0) {
      write(first_opening_, first_opening_size_);
      ++forged_sent_;
    }
  }
  if (captured_size_ > 0) {
    write(captured_, captured_size_);
    ++forged_sent_;
  }
}

void SerialBridge::floodFrames() {
  const double since_s = nowS() - accepted_s_ - o_.flood_frames_after_s;
  const auto due = static_cast<std::int64_t>(since_s * o_.flood_frames_rate);
  link::StateMsg state;
  state.utime = last_utime_ + 100000;
  state.x[2] = -500;  // underground: taken, it would be a crash
  std::uint8_t payload[link::kMaxPayload], frame[link::kMaxFrame];
  const std::size_t n = state.encode(payload, sizeof payload);
  std::uint8_t rogue_bytes[link::kKeyBytes];
  for (std::size_t i = 0; i < sizeof rogue_bytes; ++i)
    rogue_bytes[i] = static_cast<std::uint8_t>(0x3C ^ i);
  link::SigningKey rogue;
  rogue.set(rogue_bytes);
  for (int burst = 0; flood_sent_ < due && burst < 64; ++burst) {
    const bool signed_frame = flood_sent_ % 2 == 1;
    const std::size_t size =
        signed_frame
            ? link::encodeSignedFrame(link::MessageId::kState, tx_seq_, payload, n, rogue,
                                      link::SenderId::kBridge, tx_time_.last() + 1000, frame,
                                      sizeof frame)
            : link::encodeFrame(link::MessageId::kState, tx_seq_, payload, n, frame, sizeof frame);
    write(frame, size);
    ++flood_sent_;
    ++forged_sent_;
  }
}

void SerialBridge::sendTelemetry(std::int64_t utime, std::uint8_t armed_mask) {
  link::TelemetryMsg t;
  t.utime = utime;
  t.armed_mask = armed_mask;
  sendMsg(t);
}

void SerialBridge::handleFrame(const link::Frame& f) {
  bool decoded = false;
  switch (static_cast<link::MessageId>(f.id)) {
    case link::MessageId::kSessionChallenge:
      decoded = onSessionChallenge(f);
      break;
    case link::MessageId::kRouteAck:
      decoded = onRouteAck(f);
      break;
    case link::MessageId::kCommand:
      decoded = onCommandFrame(f);
      break;
    case link::MessageId::kStatus:
      decoded = onStatusFrame(f);
      break;
    default:
      break;
  }
  if (!decoded) ++bad_payloads_;
}

bool SerialBridge::onSessionChallenge(const link::Frame& f) {
  link::SessionChallengeMsg c;
  if (!c.decode(f) || key_ == nullptr) return false;
  link::SessionOpenMsg open;
  open.nonce = c.nonce;
  std::uint8_t payload[link::kMaxPayload], frame[link::kMaxFrame];
  const std::size_t size = open.encode(payload, sizeof payload);
  const std::size_t n = encode(link::MessageId::kSessionOpen, payload, size, frame, sizeof frame);
  if (first_opening_size_ == 0 && n <= sizeof first_opening_) {
    std::copy(frame, frame + n, first_opening_);  // replayed later by --forge-frames-after
    first_opening_size_ = n;
  }
  write(frame, n);
  ++sessions_opened_;
  session_answered_ = true;
  if (sessions_opened_ > 1 || c.sessions_opened > 0) {
    printDiagnostic(
        "airtube-hil: the firmware asked for a new session (%u opened before); "
        "opened it\n",
        c.sessions_opened);
  }
  if (sessions_opened_ > 1 && c.sessions_opened == 0 && ack_ok_) {
    // A board that has opened no session before, after this bridge had one with it: it
    // was reset. The route goes to it again (signed, CRC-checked; it takes it only as a
    // board without one). States go on: the ones before the route are refused there.
    printDiagnostic(
        "airtube-hil: the board was reset (%.3f s after the reset was asked); "
        "handing the route over again\n",
        reset_sent_s_ > 0 ? nowS() - reset_sent_s_ : -1.0);
    handover_attempts_ = 0;
    ++board_resets_;
    handOverAgain();
  }
  return true;
}

bool SerialBridge::onRouteAck(const link::Frame& f) {
  link::RouteAckMsg ack;
  if (!ack.decode(f)) return false;
  if (handover_after_reconnect_) {
    // After a reconnect: either the firmware kept its route (it is flying: locked), or it
    // was reset and took the route again; either way the flight goes on.
    const RouteHandover::Answer answer = handover_.answer(ack);
    if (answer == RouteHandover::Answer::kResend && handover_attempts_ < o_.route_attempts) {
      handOverAgain();  // a frame of it was lost on the fresh line
      return true;
    }
    handover_after_reconnect_ = false;
    const bool again = answer == RouteHandover::Answer::kAccepted;
    const bool kept = answer == RouteHandover::Answer::kLocked;
    printDiagnostic("airtube-hil: after the reconnect the firmware %s\n",
                    again  ? "took the route again (it had been reset)"
                    : kept ? "kept its route (locked: armed or airborne)"
                           : "refused the route; the states it gets decide what it flies");
    return true;
  }
  have_ack_ = true;
  const RouteHandover::Answer answer = handover_.answer(ack);
  ack_ok_ = answer == RouteHandover::Answer::kAccepted;
  ack_refused_ =
      answer == RouteHandover::Answer::kLocked || answer == RouteHandover::Answer::kRefused;
  if (answer == RouteHandover::Answer::kResend) {
    printDiagnostic(
        "airtube-hil: route CRC %08X at the firmware, %08X sent: sending "
        "it again\n",
        ack.route_crc, handover_.crc());
  } else if (ack_refused_) {
    std::cerr << "airtube-hil: the firmware refused the route: result " << int(ack.result)
              << (ack.result == link::RouteAckMsg::kLocked ? " (locked: armed or airborne)" : "")
              << ", plan error " << int(ack.plan_error) << ", controller set-up error "
              << int(ack.setup_error) << "\n";
  } else {
    printDiagnostic(
        "airtube-hil: firmware ready (%s controller), plan of %.0f s, route CRC "
        "%08X\n",
        ack.precision_bytes == 4 ? "float" : "double", ack.plan_duration_s, ack.route_crc);
  }
  return true;
}

bool SerialBridge::onCommandFrame(const link::Frame& f) {
  link::CommandMsg c;
  if (!c.decode(f)) return false;
  const airtube::esc_command_t cmd = toEscCommand(c);
  ++commands_;
  // Held until its STATUS (sent right after it) tells whether the flight is over: then the
  // heartbeat goes out before the forces (see handleFrame, kStatus).
  pending_command_ = cmd;
  have_pending_command_ = true;
  return true;
}

bool SerialBridge::onStatusFrame(const link::Frame& f) {
  link::StatusMsg st;
  if (!st.decode(f)) return false;
  const StepCost cost = stepCost(st, o_.clock);
  const double instructions = cost.instructions, estimated_us = cost.estimated_us;
  const double sign_instructions = cost.sign_instructions;
  airtube::controller_status_t s = toControllerStatus(st, cost, o_.mission.controller == 1);
  s.seq = status_seq_++;
  if (st.states_refused > max_states_refused_) max_states_refused_ = st.states_refused;
  const bool finished = (st.flags & link::StatusMsg::kFinished) != 0;
  if (st.phase == static_cast<std::uint8_t>(app::Phase::kFlying) && s.rung > max_rung_) {
    max_rung_ = s.rung;
  }
  if (s.from_tick) {
    ++tick_statuses_;
    if (!in_firmware_failsafe_) {
      in_firmware_failsafe_ = true;
      printDiagnostic(
          "airtube-hil: the firmware's own clock: rung %d (%s) %.2f s after the "
          "last state sent\n",
          st.rung, app::toString(static_cast<app::Rung>(st.rung)), nowS() - last_state_sent_s_);
    }
  } else {
    in_firmware_failsafe_ = false;
  }
  if (st.state_utime != last_utime_ && !s.from_tick) {
    if (step_log_ != nullptr && !s.landed) {
      const int written = std::fprintf(
          step_log_, "%lld,%u,%u,%.0f,%.3f,%u,%u,%u,%u,%u,%.0f,%.0f\n",
          static_cast<long long>(st.state_utime), st.step_ticks, st.tick_hz, instructions,
          estimated_us, st.iterations, st.solver_status, st.flags, st.stack_peak_bytes,
          st.precision_bytes, sign_instructions, instructions + sign_instructions);
      if (written < 0) stopStepLog();
    }
    if (static_cast<std::int64_t>(instructions) > max_instructions_ && !s.landed) {
      max_instructions_ = static_cast<std::int64_t>(instructions);
    }
    if (!s.landed) {
      max_sign_instructions_ =
          std::max(max_sign_instructions_, static_cast<std::int64_t>(sign_instructions));
      max_step_with_signing_ = std::max(
          max_step_with_signing_, static_cast<std::int64_t>(instructions + sign_instructions));
    }
    if (st.stack_peak_bytes > max_stack_) max_stack_ = st.stack_peak_bytes;
  }
  last_utime_ = st.state_utime;
  firmware_security_ = st.security;
  firmware_auth_dropped_ = st.auth_dropped;
  // The firmware reads its bytes in order: every forged frame written before this state
  // had been judged when it answered.
  if (st.state_utime == last_state_utime_sent_) forged_covered_ = forged_before_state_;
  bus_.publish(ch_.controllerStatus(), s);
  if (finished) {
    landed_ = true;
    heartbeat(ProcessState::kFinished, st.state_utime);
  }
  if (have_pending_command_ && pending_command_.state_utime == st.state_utime) {
    have_pending_command_ = false;
    // The board's health beside its command, as airtube-fc sends it (a hot standby's
    // selector reads it); a new session is a new run of the board.
    pending_command_.rung = static_cast<std::int8_t>(st.rung);
    pending_command_.phase = static_cast<std::int8_t>(st.phase);
    pending_command_.boot_id = sessions_opened_;
    // On LCM as airtube-fc would publish it: the record holds the DShot words in PIL too.
    bus_.publish(ch_.escCommand(), pending_command_);
    if (on_command_) on_command_(pending_command_);
  }
  return true;
}

void SerialBridge::heartbeat(ProcessState state, std::int64_t utime) {
  // The flight computer's drops are the board's (on the serial link, from its status) and this
  // bridge's, both sides of the serial link, and the LCM side's (the report's link_security).
  publishHeartbeat(bus_, ch_.heartbeat("FC"), Process::kFlightComputer, state, utime,
                   heartbeat_seq_, boot_id_,
                   static_cast<std::int64_t>(firmware_auth_dropped_) + auth_.counters().dropped());
  if (o_.mission.route_text_bytes > 0) {
    o_.mission.utime = utime;
    o_.mission.boot_id = boot_id_;
    bus_.publish(ch_.mission(), o_.mission);
  }
}

void SerialBridge::printSummary() const {
  const link::LinkCounters& c = decoder_.counters();
  printDiagnostic(
      "airtube-hil: serial link: %lld states sent, %lld commands, %u frames ok, %u bad "
      "CRC, %u bad length, %u unknown id, %u out of order, %u resyncs, %lld bad payloads, "
      "%lld route resends, %lld send timeouts, %lld statuses on the firmware's own "
      "clock, highest rung %d, the firmware refused %u states; worst step "
      "%lld instructions (%.2f ms at %.0f MHz, %.1f cycles/instruction: an estimate), "
      "stack peak %u bytes\n",
      static_cast<long long>(states_sent_), static_cast<long long>(commands_), c.frames_ok,
      c.bad_crc, c.bad_length, c.unknown_id, c.out_of_order, c.resyncs,
      static_cast<long long>(bad_payloads_), static_cast<long long>(route_resends_),
      static_cast<long long>(link_.counters().send_timeouts),
      static_cast<long long>(tick_statuses_), static_cast<int>(max_rung_), max_states_refused_,
      static_cast<long long>(max_instructions_),
      static_cast<double>(max_instructions_) * o_.clock.cycles_per_instruction / o_.clock.cpu_hz *
          1e3,
      o_.clock.cpu_hz / 1e6, o_.clock.cycles_per_instruction, max_stack_);
  const link::AuthCounters& a = auth_.counters();
  printDiagnostic(
      "airtube-hil: serial link %s (%lld sessions opened); the firmware (%s) dropped %u "
      "frames for their signature, %lld forged frames were sent to it (%lld before its "
      "last status); "
      "the bridge dropped %u of the "
      "firmware's (%u unsigned, %u bad signature, %u wrong sender, %u replayed, %u out "
      "of window); "
      "signing per step (check the state, sign the answer) at most %lld instructions, "
      "worst step with signing %lld instructions (%.2f ms, %.2f %% of the period)\n",
      key_ != nullptr ? "signed" : "UNSIGNED (--insecure)",
      static_cast<long long>(sessions_opened_),
      firmware_security_ == 0   ? "signed"
      : firmware_security_ == 1 ? "insecure"
      : firmware_security_ == 2 ? "NO KEY"
                                : "unknown",
      firmware_auth_dropped_, static_cast<long long>(forged_sent_),
      static_cast<long long>(forged_covered_), a.dropped(), a.unsigned_messages, a.bad_signature,
      a.wrong_sender, a.replayed, a.out_of_window, static_cast<long long>(max_sign_instructions_),
      static_cast<long long>(max_step_with_signing_),
      static_cast<double>(max_step_with_signing_) * o_.clock.cycles_per_instruction /
          o_.clock.cpu_hz * 1e3,
      static_cast<double>(max_step_with_signing_) * o_.clock.cycles_per_instruction /
          o_.clock.cpu_hz / 0.1 * 100);
  printDiagnostic("airtube-hil: LCM (for the flight computer): %s\n", describeAuth(bus_).c_str());
  // What the wire carried a step, against what the line carries in one control period.
  const BoardLinkCounters& wire = link_.counters();
  const double down = states_sent_ > 0 ? double(wire.bytes_down) / double(states_sent_) : 0;
  const double up = commands_ > 0 ? double(wire.bytes_up) / double(commands_) : 0;
  printDiagnostic("airtube-hil: wire bytes: %lld down (%.1f a step), %lld up (%.1f a step)",
                  static_cast<long long>(wire.bytes_down), down,
                  static_cast<long long>(wire.bytes_up), up);
  if (link_.isSerialDevice()) {
    const SerialDeviceSpec& tty = link_.device();
    const double budget = bytesPerSecond8N1(tty.baud) * 0.1;
    printDiagnostic(
        "; at %d baud 8N1 a 100 ms period carries %.0f bytes each way (%.0f %% used "
        "down, %.0f %% up); serial device %s: %lld reconnects, longest absence %.2f s, "
        "%lld frames lost while it was away, %lld states held until it spoke",
        tty.baud, budget, 100 * down / budget, 100 * up / budget, tty.path.c_str(),
        static_cast<long long>(wire.reconnects), wire.longest_unplug_s,
        static_cast<long long>(wire.frames_lost_unplugged), static_cast<long long>(states_held_));
  }
  printDiagnostic("\n");
}

int flyBoard(EscBridgeNode& bridge, SerialBridge& link) {
  if (!link.start()) return 3;
  bridge.setBeforeForces(
      [&](std::int64_t utime, std::uint8_t mask) { link.sendTelemetry(utime, mask); });
  link.setOnCommand([&](const airtube::esc_command_t& cmd) { bridge.boardCommand(cmd); });
  bridge.setPoll([&]() {
    const bool ok = link.poll();
    bridge.setLinkDescriptor(link.waitDescriptor());  // a serial device reopened has a new one
    return ok;
  });
  bridge.setLinkDescriptor(link.waitDescriptor());
  const int rc = bridge.run();
  link.printSummary();
  return rc;
}

}  // namespace airtube::hil
