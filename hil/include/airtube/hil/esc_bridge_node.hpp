#pragma once
/// @file
/// The ESC bridge's LCM node: decodes the flight computer's four DShot600 words as four ESCs
/// would (checksum, arming, signal loss, thrust curve with a first-order lag), publishes the
/// motor forces to the simulator and KISS-style telemetry back; faults can be injected. In
/// lockstep a command sent again for the same step gets the same forces without advancing the
/// ESCs; in real time the ESCs run on the bridge's own clock. A library (header only), so that
/// its repeat, stale, restart and arming handling is tested in one process over memq://.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <utility>

#include <poll.h>

#include "airtube/esc_command_t.hpp"
#include "airtube/esc_telemetry_t.hpp"
#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/command_selector.hpp"
#include "airtube/hil/diagnostic.hpp"
#include "airtube/hil/esc_model.hpp"
#include "airtube/hil/lcm_boolean.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission_t.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "airtube/world_t.hpp"

namespace airtube::hil {

using WallClock = std::chrono::steady_clock;
inline double wallS() {
  return std::chrono::duration<double>(WallClock::now().time_since_epoch()).count();
}

struct BridgeOptions {
  std::string url = kDefaultLcmUrl;
  std::string prefix = kDefaultPrefix;
  double period_s = app::kControlPeriodS;
  double drop_rate = 0;     ///< share of messages dropped, in and out
  double corrupt_rate = 0;  ///< share of DShot words with one bit flipped
  double latency_ms = 0;    ///< added before every publication
  int stop_motor = 0;       ///< 1..4: this motor stops at stop_at_s (0: none)
  double stop_at_s = 0;
  std::uint64_t seed = 1;
  double idle_timeout_s = 30;
  bool quiet = false;
  /// Real time: the ESCs run on the bridge's own clock. Frames are taken at their wall time,
  /// forces go out with every command and, when commands stop, every period on the bridge's
  /// timer, so the 250 ms signal-loss cut happens whether or not anything arrives.
  bool realtime = false;
  /// Take ESC commands from LCM. Off in processor-in-the-loop: the commands come over the
  /// serial link, and the bridge itself publishes them on LCM for the record.
  bool lcm_commands = true;
  /// A hot standby: commands come from two flight computers (A on ESC_COMMAND, B on
  /// ESC_COMMAND_B, each with its own key) and the command selector (command_selector.hpp)
  /// chooses whose reach the ESCs. Lockstep only.
  bool standby = false;
  /// Lockstep: how long (wall time) a step's period lasts from its state (or its first
  /// command): a computer that has not answered by then is missing for that step, and with no
  /// command at all the ESCs run on without a new frame (their signal-loss cut counts), so a
  /// computer that dies or restarts is felt by the plant. 0: the step waits for its command
  /// (the lossless lockstep). A hot standby needs a bound (stepWaitS()).
  double step_wait_s = 0;
  double stepWaitS() const { return step_wait_s > 0 ? step_wait_s : (standby ? 0.1 : 0.0); }
  [[nodiscard]] bool periodBounded() const { return stepWaitS() > 0 && !realtime; }
  SelectorConfig selector;
  /// Fault injection: the link from flight computer `link_cut_computer` to the bridge is cut
  /// for link_cut_s from simulated time link_cut_from_s (its commands do not arrive).
  double link_cut_from_s = -1, link_cut_s = 0;
  Computer link_cut_computer = Computer::kA;
  /// The wall clock (s) the bridge runs its ESCs on in real time and bounds its periods with;
  /// a test gives a clock of its own, to step the signal-loss cut without waiting for it.
  double (*wall_clock_s)() = &wallS;
};

class EscBridgeNode {
 public:
  /// `key` null: an explicit insecure run (nothing signed or checked).
  EscBridgeNode(lcm::LCM& lcm, const BridgeOptions& o, const KeyRing* keys)
      : lcm_(lcm),
        bus_(lcm, keys, link::SenderId::kBridge),
        o_(o),
        rng_(o.seed),
        selector_(o.selector) {
    const Channels ch{o.prefix};
    if (o.lcm_commands) lcm_.subscribe(ch.escCommand(), &EscBridgeNode::onCommand, this);
    // The standby: over LCM beside airtube-fc A, or beside a board on the serial link.
    if (o.standby) {
      lcm_.subscribe(ch.escCommand(Computer::kB), &EscBridgeNode::onStandbyCommand, this);
    }
    answering_ = {true, o.standby};
    // A bounded period starts with its state: heard here as the flight computers hear it.
    if (o.periodBounded()) {
      lcm_.subscribe(ch.state(), &EscBridgeNode::onState, this);
    }
    lcm_.subscribe(ch.heartbeat("SIM"), &EscBridgeNode::onSimHeartbeat, this);
    forces_channel_ = ch.motorForces();
    telemetry_channel_ = ch.escTelemetry();
    heartbeat_channel_ = ch.heartbeat("HIL");
    world_channel_ = ch.world("HIL");
    boot_id_ = wallUtime();
  }

  /// One turn of the loop without the idle timeout (tests drive the node with it): LCM for at
  /// most wait_ms, then the bridge's own clock in real time. Returns the messages handled.
  int spinOnce(int wait_ms) {
    const int handled = lcm_.handleTimeout(wait_ms);
    if (o_.realtime) clockTick(o_.wall_clock_s());
    endStepAtDeadline(o_.wall_clock_s());
    return handled;
  }
  const EscBridgeModel& escs() const { return escs_; }
  std::int64_t staleCommands() const { return stale_; }
  std::int64_t droppedCommands() const { return dropped_; }
  const BusCounters& busCounters() const { return bus_.counters(); }
  std::int64_t commandResyncs() const { return resyncs_; }
  std::int64_t simulatorRestarts() const { return sim_restarts_; }
  const CommandSelector& selector() const { return selector_; }
  /// The mission to hand to a flight computer reset in flight: one whose heartbeat says it is
  /// starting (it has no route) gets it on ROUTE_HANDOVER, signed by the bridge. A computer
  /// that has a route never asks, and would refuse it as locked.
  void setRouteHandover(const airtube::mission_t& mission) {
    handover_ = std::make_unique<airtube::mission_t>(mission);
    const Channels ch{o_.prefix};
    lcm_.subscribe(ch.fcHeartbeat(Computer::kA), &EscBridgeNode::onFcHeartbeat, this);
    lcm_.subscribe(ch.fcHeartbeat(Computer::kB), &EscBridgeNode::onFcHeartbeat, this);
  }
  std::int64_t routeHandovers() const { return handovers_; }
  /// Bounded periods: steps that ended with no command (the ESCs ran on without a frame).
  std::int64_t stepsWithoutCommand() const { return steps_without_command_; }
  /// Hot standby: steps a computer that had been answering missed (its period ended first).
  std::int64_t missedAnswers(Computer c) const { return missed_[slot(c)]; }

  int run() {
    auto last_traffic = std::chrono::steady_clock::now();
    auto last_beat = last_traffic - std::chrono::seconds(2);
    while (!done_) {
      if (poll_ && !poll_()) {
        if (!o_.standby) {
          heartbeat(ProcessState::kFailed);
          return 3;
        }
        // The board was computer A: with a standby, the flight goes on without it.
        printDiagnostic("airtube-hil: the board's link is dead; the standby flies on\n");
        poll_ = nullptr;
        link_fd_ = -1;
      }
      int handled = 0;
      if (link_fd_ >= 0) {
        // Wake on whichever comes first: LCM traffic or the firmware's bytes.
        pollfd fds[2] = {{lcm_.getFileno(), POLLIN, 0}, {link_fd_, POLLIN, 0}};
        ::poll(fds, 2, 1);
        handled = (fds[0].revents & POLLIN) != 0 ? lcm_.handleTimeout(0) : 0;
      } else {
        handled = lcm_.handleTimeout(poll_ ? 1 : (o_.realtime || o_.periodBounded() ? 10 : 100));
      }
      if (o_.realtime) clockTick(o_.wall_clock_s());
      endStepAtDeadline(o_.wall_clock_s());
      if (handled < 0) {
        std::cerr << "airtube-hil: LCM error on " << o_.url << "\n";
        return 3;
      }
      const auto now = std::chrono::steady_clock::now();
      if (handled > 0) last_traffic = now;
      if (now - last_beat > std::chrono::seconds(1)) {
        heartbeat(ProcessState::kRunning);
        last_beat = now;
      }
      if (std::chrono::duration<double>(now - last_traffic).count() > o_.idle_timeout_s) {
        std::cerr << "airtube-hil: no message for " << o_.idle_timeout_s
                  << " s; is airtube-sim running on " << o_.url << "?\n";
        heartbeat(ProcessState::kFailed);
        return 3;
      }
    }
    heartbeat(ProcessState::kFinished);
    if (!o_.quiet) {
      const auto& c = totals();
      printDiagnostic(
          "airtube-hil: done: %lld commands, %lld DShot words with bad checksum, %lld "
          "ignored commands, %lld throttle before arming, %lld signal-loss cuts, %lld "
          "messages dropped (%lld off the control grid), %lld injected drops; worst "
          "cut %.3f s after the last valid frame (wall clock); %s\n",
          static_cast<long long>(commands_), static_cast<long long>(c.bad_checksum),
          static_cast<long long>(c.commands_ignored), static_cast<long long>(c.throttle_disarmed),
          static_cast<long long>(c.signal_loss_cuts),
          static_cast<long long>(dropped_) + static_cast<long long>(stale_) +
              static_cast<long long>(bus_.counters().dropped()),
          static_cast<long long>(dropped_), static_cast<long long>(injected_drops_), worst_cut_s_,
          describeAuth(bus_).c_str());
      if (o_.periodBounded()) {
        printDiagnostic(
            "airtube-hil: bounded periods of %.0f ms: %lld steps without a command (the "
            "ESCs ran on without a frame); %lld commands lost to the link cut\n",
            o_.stepWaitS() * 1e3, static_cast<long long>(steps_without_command_),
            static_cast<long long>(link_cut_commands_));
      }
      if (o_.standby) {
        const SelectorCounters& sc = selector_.counters();
        printDiagnostic(
            "airtube-hil: hot standby: %lld steps decided, %lld switches on a missing "
            "command, %lld on a failsafe, %lld on a restart, %lld ladder steps, %lld stale "
            "commands ignored, answers missed: A %lld, B %lld; computer %s commands at the end\n",
            static_cast<long long>(sc.steps), static_cast<long long>(sc.switches_missing),
            static_cast<long long>(sc.switches_failsafe),
            static_cast<long long>(sc.switches_restarted), static_cast<long long>(sc.ladder_steps),
            static_cast<long long>(sc.stale_offers), static_cast<long long>(missed_[0]),
            static_cast<long long>(missed_[1]), selector_.active() == Computer::kA ? "A" : "B");
      }
    }
    return 0;
  }

 private:
  [[nodiscard]] bool chance(double p) {
    return p > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p;
  }

  EscCounters totals() const {
    EscCounters t;
    for (int i = 0; i < 4; ++i) {
      const auto& c = escs_.esc(i).counters();
      t.frames_ok += c.frames_ok;
      t.bad_checksum += c.bad_checksum;
      t.commands_ignored += c.commands_ignored;
      t.throttle_disarmed += c.throttle_disarmed;
      t.signal_loss_cuts += c.signal_loss_cuts;
      t.telemetry_requests += c.telemetry_requests;
    }
    return t;
  }

  template <typename Msg>
  void publishWithFaults(const std::string& channel, const Msg& msg) {
    if (o_.latency_ms > 0) {
      std::this_thread::sleep_for(
          std::chrono::microseconds(static_cast<long>(o_.latency_ms * 1e3)));
    }
    if (chance(o_.drop_rate)) {
      ++injected_drops_;
      return;
    }
    bus_.publish(channel, msg);
  }

  void onCommand(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    takeCommand(rbuf, channel, Computer::kA);
  }
  void onStandbyCommand(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    takeCommand(rbuf, channel, Computer::kB);
  }

  /// A flight computer's command from LCM: checked as that computer's (its own key), then to
  /// the selector (bounded periods, a hot standby) or straight to the ESCs.
  void takeCommand(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Computer from) {
    if (chance(o_.drop_rate)) {
      ++injected_drops_;
      return;
    }
    airtube::esc_command_t cmd;
    const link::SenderId sender =
        from == Computer::kB ? link::SenderId::kStandbyComputer : link::SenderId::kFlightComputer;
    if (!bus_.receive(rbuf, channel, sender, cmd)) return;  // counted
    if (linkCut(from, cmd.state_utime)) return;
    if (o_.periodBounded()) {
      offerCommand(from, cmd);
    } else {
      processCommand(cmd);
    }
  }

  static std::size_t slot(Computer c) { return static_cast<std::size_t>(c); }

  /// --link-cut: that computer's commands for states in the window do not arrive (counted).
  [[nodiscard]] bool linkCut(Computer from, std::int64_t state_utime) {
    const double t_s = static_cast<double>(state_utime) * 1e-6;
    if (o_.link_cut_s <= 0 || from != o_.link_cut_computer || t_s < o_.link_cut_from_s - 1e-9 ||
        t_s >= o_.link_cut_from_s + o_.link_cut_s - 1e-9) {
      return false;
    }
    ++link_cut_commands_;
    return true;
  }

  /// Hot standby: a verified command of `from`. The step it answers is decided once every
  /// computer that has been answering has answered, or when its period ends (the deadline);
  /// a command for the step already decided is a retry (the same forces again).
  void offerCommand(Computer from, const airtube::esc_command_t& cmd) {
    const std::int64_t period_us = periodUs();
    if (cmd.state_utime < 0 || cmd.state_utime % period_us != 0) {
      ++dropped_;  // not on the control grid: not a command of this system
      return;
    }
    answering_[slot(from)] = true;
    if (have_last_ && cmd.state_utime == decided_utime_) {
      if (cmd.seq == last_seq_) publishWithFaults(forces_channel_, last_forces_);  // a retry
      return;
    }
    if (pending_ && cmd.state_utime > pending_utime_) endStep();  // a later step: this one is over
    // The first answer for the step counts: a computer's later command for the same state (its
    // own clock's, when states seem to have stopped) answers no state.
    if (pending_ && cmd.state_utime == pending_utime_ && offered_[slot(from)]) return;
    OfferedCommand offer;
    offer.state_utime = cmd.state_utime;
    const esc::ThrustCurve curve;
    for (std::size_t i = 0; i < 4; ++i) {
      esc::DshotFrame frame;
      const bool valid = esc::decodeDshot(static_cast<std::uint16_t>(cmd.dshot[i]), frame);
      offer.force_n[i] =
          valid && frame.value >= esc::kDshotMinThrottle ? curve.forceAt(frame.value) : 0.0;
    }
    offer.rung = static_cast<app::Rung>(cmd.rung);
    offer.phase = static_cast<app::Phase>(cmd.phase);
    offer.boot_id = cmd.boot_id;
    selector_.offer(from, offer);  // a stale one (a replay) is counted and ignored there
    if (cmd.state_utime <= decided_utime_) return;
    pending_command_[slot(from)] = cmd;
    offered_[slot(from)] = true;
    if (!pending_) openStep(cmd.state_utime);
    const bool all_in = (offered_[0] || !answering_[0]) && (offered_[1] || !answering_[1]);
    if (all_in) endStep();
  }

  /// A bounded period: the simulator's state opens its step.
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::vehicle_state_t state;
    if (!bus_.receive(rbuf, channel, link::SenderId::kSimulator, state)) return;  // counted
    const std::int64_t period_us = periodUs();
    if (state.utime < 0 || state.utime % period_us != 0 || state.utime <= decided_utime_) return;
    if (pending_ && state.utime > pending_utime_) endStep();
    if (!pending_) openStep(state.utime);
  }

  void openStep(std::int64_t utime) {
    pending_ = true;
    pending_utime_ = utime;
    step_deadline_s_ = o_.wall_clock_s() + o_.stepWaitS();
  }

  void endStepAtDeadline(double now_s) {
    if (pending_ && now_s >= step_deadline_s_) endStep();
  }

  /// The pending step's period is over: the selector says whose command the ESCs take.
  void endStep() {
    pending_ = false;
    for (std::size_t c = 0; c < 2; ++c) {
      if (answering_[c] && !offered_[c]) {
        ++missed_[c];  // it had been answering: missing now (dead, reset or late)
        answering_[c] = false;
      }
    }
    const StepVerdict v = selector_.decide(pending_utime_);
    decided_utime_ = pending_utime_;
    verdict_ = v;
    if (v.commander) {
      processCommand(pending_command_[slot(*v.commander)]);
    } else {
      runOnWithoutCommand(pending_utime_);
    }
    offered_ = {false, false};
    verdict_ = StepVerdict{};
  }

 public:
  /// Serial mode: the board's command. With a standby the board is computer A, and its command
  /// is offered to the selector; without, it goes to the ESCs.
  void boardCommand(const airtube::esc_command_t& cmd) {
    if (o_.periodBounded()) {
      offerCommand(Computer::kA, cmd);
    } else {
      processCommand(cmd);
    }
  }
  /// Runs one command through the ESCs and publishes the forces (and telemetry). Used for LCM
  /// commands and, in serial mode, for the firmware's commands.
  void processCommand(const airtube::esc_command_t& cmd) {
    if (o_.realtime) {
      realtimeCommand(cmd);
      return;
    }
    if (have_last_ && cmd.seq == last_seq_) {  // a retry: the same answer, the ESCs not advanced
      publishWithFaults(forces_channel_, last_forces_);
      return;
    }
    if (olderThanLast(cmd)) return;
    const std::int64_t period_us = periodUs();
    if (cmd.state_utime < 0 || cmd.state_utime % period_us != 0) {
      ++dropped_;  // not on the control grid: not a command of this system
      return;
    }
    const std::int64_t step = cmd.state_utime / period_us;  // whole periods
    const double t_s = static_cast<double>(step) * o_.period_s;
    escs_.onFrames(wordsOnTheWire(cmd), t_s);
    const std::array<double, 4> f = escs_.advance(t_s, o_.period_s);
    ++commands_;
    const airtube::motor_forces_t out = forcesOf(cmd.state_utime, t_s, f, cmd.seq);
    last_forces_ = out;
    last_seq_ = cmd.seq;
    have_last_ = true;
    // Telemetry first: on loopback it then reaches the flight computer before the next state,
    // which the simulator sends only after these forces (so re-arming stays deterministic).
    // KISS telemetry answers a request (the telemetry bit of a frame); the flight computer asks
    // every tenth command, which keeps the message rate down for the logger.
    bool requested = false;
    for (int i = 0; i < 4; ++i) requested = escs_.esc(i).takeTelemetryRequest() || requested;
    if (requested) publishTelemetry(cmd.state_utime);
    if (before_forces_) before_forces_(cmd.state_utime, armedMask());
    publishWithFaults(forces_channel_, out);
  }

  /// A step whose period ended with no command: the ESCs run on without a new frame (an ESC
  /// whose last frame is older than its timeout cuts its motor) and the forces go out.
  void runOnWithoutCommand(std::int64_t utime) {
    const std::int64_t period_us = periodUs();
    const std::int64_t step = utime / period_us;  // whole periods
    const double t_s = static_cast<double>(step) * o_.period_s;
    const std::array<double, 4> f = escs_.advance(t_s, o_.period_s);
    ++steps_without_command_;
    last_forces_ = forcesOf(utime, t_s, f, -1);  // the verdict has no commander: -1
    publishWithFaults(forces_channel_, last_forces_);
  }

  /// The forces message of the step at `utime` (t_s): the ESCs' forces `f` (a stopped motor's
  /// 0), and whose command they answer (A alone without bounded periods) with the verdict.
  airtube::motor_forces_t forcesOf(std::int64_t utime, double t_s, const std::array<double, 4>& f,
                                   std::int64_t command_seq) {
    airtube::motor_forces_t out{};
    out.utime = utime;
    out.seq = out_seq_++;
    out.command_seq = command_seq;
    for (int i = 0; i < 4; ++i) {
      const bool stopped = motorStopped(i, t_s);
      out.force_n[i] = stopped ? 0.0 : f[static_cast<std::size_t>(i)];
      out.motor_running[i] = lcmBoolean(!stopped && escs_.esc(i).armed());
    }
    out.commander = static_cast<std::int8_t>(
        o_.periodBounded() ? (verdict_.commander ? static_cast<int>(*verdict_.commander) : -1) : 0);
    out.switch_reason = static_cast<std::int8_t>(verdict_.switched);
    out.ladder = lcmBoolean(verdict_.ladder);
    return out;
  }

  std::uint8_t armedMask() const {
    int m = 0;
    for (int i = 0; i < 4; ++i) m |= escs_.esc(i).armed() ? (1 << i) : 0;
    return static_cast<std::uint8_t>(m);
  }
  /// Serial mode: called with the ESCs' arming before the forces go out.
  void setBeforeForces(std::function<void(std::int64_t, std::uint8_t)> hook) {
    before_forces_ = std::move(hook);
  }
  /// Serial mode: polled every loop turn with the LCM wait; returns false to stop with an error.
  void setPoll(std::function<bool()> poll) { poll_ = std::move(poll); }
  /// With the poll: a descriptor that is readable when the serial link has bytes (-1: none).
  void setLinkDescriptor(int fd) { link_fd_ = fd; }
  lcm::LCM& lcm() { return lcm_; }

 private:
  /// The control period in whole microseconds: the grid every command's state time is on.
  [[nodiscard]] std::int64_t periodUs() const {
    return static_cast<std::int64_t>(std::llround(o_.period_s * 1e6));
  }
  std::function<void(std::int64_t, std::uint8_t)> before_forces_;
  std::function<bool()> poll_;
  int link_fd_ = -1;
  /// The four DShot words as the ESCs receive them: with --corrupt-rate, one bit flipped.
  std::array<std::uint16_t, 4> wordsOnTheWire(const airtube::esc_command_t& cmd) {
    std::array<std::uint16_t, 4> words{};
    for (int i = 0; i < 4; ++i) {
      words[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(cmd.dshot[i]);
      if (chance(o_.corrupt_rate)) {
        const int bit = std::uniform_int_distribution<int>(0, 15)(rng_);
        words[static_cast<std::size_t>(i)] ^= static_cast<std::uint16_t>(1u << bit);
      }
    }
    return words;
  }

  /// A command older than the last one taken is dropped and counted; but three in a row that
  /// agree among themselves (not decreasing) re-anchor the sequence, so that a stray newer
  /// command (e.g. the flight computer's failsafe for a simulator run that has just ended)
  /// cannot lock the bridge out.
  [[nodiscard]] bool olderThanLast(const airtube::esc_command_t& cmd) {
    if (!have_last_ || cmd.seq >= last_seq_) {
      older_streak_ = 0;
      return false;
    }
    older_streak_ = (older_streak_ > 0 && cmd.seq >= older_last_seq_) ? older_streak_ + 1 : 1;
    older_last_seq_ = cmd.seq;
    if (older_streak_ >= 3) {
      older_streak_ = 0;
      have_last_ = false;
      ++resyncs_;
      return false;
    }
    ++stale_;
    return true;
  }

  /// Real time: the frames are taken at their wall time (a command sent again for the same
  /// state is a new frame on the wire too); the forces of the next period go out at once.
  void realtimeCommand(const airtube::esc_command_t& cmd) {
    if (olderThanLast(cmd)) return;
    const std::int64_t period_us = periodUs();
    if (cmd.state_utime < 0 || cmd.state_utime % period_us != 0) {
      ++dropped_;
      return;
    }
    const double now = o_.wall_clock_s();
    if (clock_start_s_ < 0) clock_start_s_ = now;
    const std::array<std::uint16_t, 4> words = wordsOnTheWire(cmd);
    const double t = now - clock_start_s_;
    for (int i = 0; i < 4; ++i) {
      if (escs_.esc(i).onFrame(words[static_cast<std::size_t>(i)], t)) last_valid_frame_s_[i] = t;
    }
    ++commands_;
    last_seq_ = cmd.seq;
    have_last_ = true;
    latest_utime_ = cmd.state_utime;
    bool requested = false;
    for (int i = 0; i < 4; ++i) requested = escs_.esc(i).takeTelemetryRequest() || requested;
    if (requested) publishTelemetry(cmd.state_utime);
    advanceAndPublish(t, cmd.seq);
  }

  /// Real time: the bridge's own clock. A period without commands still advances the ESCs (and
  /// so cuts a motor whose frames stopped) and publishes the forces.
  void clockTick(double now) {
    if (clock_start_s_ < 0) return;  // nothing commanded yet
    const double t = now - clock_start_s_;
    if (t >= model_until_s_) advanceAndPublish(model_until_s_, last_seq_);
  }

  void advanceAndPublish(double t, std::int64_t command_seq) {
    std::array<bool, 4> armed_before{};
    for (int i = 0; i < 4; ++i) armed_before[static_cast<std::size_t>(i)] = escs_.esc(i).armed();
    const std::array<double, 4> f = escs_.advance(t, o_.period_s);
    model_until_s_ = t + o_.period_s;
    airtube::motor_forces_t out{};
    out.utime = latest_utime_;
    out.seq = out_seq_++;
    out.command_seq = command_seq;
    for (int i = 0; i < 4; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const bool stopped = motorStopped(i, static_cast<double>(latest_utime_) * 1e-6);
      out.force_n[i] = stopped ? 0.0 : f[u];
      out.motor_running[i] = lcmBoolean(!stopped && escs_.esc(i).armed());
      if (armed_before[u] && !escs_.esc(i).armed()) {
        // Cut on signal loss: measured from the last valid frame to these zero forces.
        // Measured on the wall clock at the publication of the zero forces.
        const double since = (o_.wall_clock_s() - clock_start_s_) - last_valid_frame_s_[i];
        if (since > worst_cut_s_) worst_cut_s_ = since;
        printDiagnostic("airtube-hil: ESC %d cut %.3f s after its last valid frame\n", i + 1,
                        since);
        out.force_n[i] = 0.0;  // the cut is at the start of this period
      }
    }
    last_forces_ = out;
    publishWithFaults(forces_channel_, out);
  }

  /// --stop-motor: motor i (0..3) stands still from stop_at_s on (simulated time).
  [[nodiscard]] bool motorStopped(int i, double t_s) const {
    return o_.stop_motor == i + 1 && t_s >= o_.stop_at_s;
  }

  void publishTelemetry(std::int64_t utime) {
    airtube::esc_telemetry_t t{};
    t.utime = utime;
    t.seq = telemetry_seq_++;
    for (int i = 0; i < 4; ++i) {
      Esc& esc = escs_.esc(i);
      const EscTelemetry v = esc.telemetry();
      t.erpm[i] = v.erpm_hundreds * 100;
      t.temperature_c[i] = v.temperature_c;
      t.voltage_v[i] = v.voltage_cv / 100.0;
      t.current_a[i] = v.current_ca / 100.0;
      t.consumption_mah[i] = v.consumption_mah;
      t.armed[i] = lcmBoolean(esc.armed());
      if (motorStopped(i, static_cast<double>(utime) * 1e-6)) {
        // The stopped motor's rotor stands still and draws nothing, whatever its ESC is told.
        t.erpm[i] = 0;
        t.current_a[i] = 0;
      }
    }
    const EscCounters c = totals();
    t.frames_ok = c.frames_ok;
    t.bad_checksum = c.bad_checksum;
    t.commands_ignored = c.commands_ignored;
    t.throttle_disarmed = c.throttle_disarmed;
    t.signal_loss_cuts = c.signal_loss_cuts;
    t.messages_dropped = dropped_ + stale_ + bus_.counters().dropped();
    bus_.publish(telemetry_channel_, t);
  }

  void onFcHeartbeat(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    const Channels ch{o_.prefix};
    const link::SenderId from = channel == ch.fcHeartbeat(Computer::kB)
                                    ? link::SenderId::kStandbyComputer
                                    : link::SenderId::kFlightComputer;
    airtube::heartbeat_t hb;
    if (!bus_.receive(rbuf, channel, from, hb)) return;  // counted
    if (hb.state != static_cast<std::int8_t>(ProcessState::kStarting) || !handover_) return;
    const double now = o_.wall_clock_s();
    if (now < last_handover_s_ + 0.05) return;  // it asks every 50 ms: one answer is enough
    last_handover_s_ = now;
    bus_.publish(ch.routeHandover(), *handover_);
    if (handovers_++ == 0) {
      printDiagnostic(
          "airtube-hil: a flight computer without a route asked; its route "
          "handed over (signed, CRC-32 of the route)\n");
    }
  }

  void onSimHeartbeat(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::heartbeat_t hb;
    if (!bus_.receive(rbuf, channel, link::SenderId::kSimulator, hb)) return;  // counted
    if (sim_boot_id_ != 0 && hb.boot_id != sim_boot_id_) {
      // The simulator restarted: its flight starts again, with ESCs that are off.
      escs_ = EscBridgeModel();
      have_last_ = false;
      selector_ = CommandSelector(o_.selector);  // the new run's steps start again at 0
      pending_ = false;
      decided_utime_ = -1;
      offered_ = {false, false};
      ++sim_restarts_;
      printDiagnostic("airtube-hil: the simulator restarted; ESCs reset\n");
    }
    sim_boot_id_ = hb.boot_id;
    if (hb.state == static_cast<std::int8_t>(ProcessState::kFinished) ||
        hb.state == static_cast<std::int8_t>(ProcessState::kFailed)) {
      done_ = true;
    }
  }

  void heartbeat(ProcessState state) {
    publishHeartbeat(bus_, heartbeat_channel_, Process::kBridge, state, last_forces_.utime,
                     heartbeat_seq_, boot_id_);
    // The bridge's part of the world, for the record (world_t.lcm).
    airtube::world_t w{};
    w.utime = last_forces_.utime;
    w.part = 2;
    w.stop_motor = static_cast<std::int8_t>(o_.stop_motor);
    w.stop_at_s = o_.stop_at_s;
    w.drop_rate = o_.drop_rate;
    w.latency_ms = o_.latency_ms;
    w.corrupt_rate = o_.corrupt_rate;
    w.fault_seed = static_cast<std::int64_t>(o_.seed);
    bus_.publish(world_channel_, w);
  }

  lcm::LCM& lcm_;
  SignedBus bus_;
  BridgeOptions o_;
  std::mt19937_64 rng_;
  EscBridgeModel escs_;
  std::string forces_channel_, telemetry_channel_, heartbeat_channel_, world_channel_;
  airtube::motor_forces_t last_forces_{};
  std::int64_t last_seq_ = -1, out_seq_ = 0, telemetry_seq_ = 0, heartbeat_seq_ = 0;
  std::int64_t commands_ = 0, dropped_ = 0, stale_ = 0, injected_drops_ = 0, boot_id_ = 0;
  std::int64_t sim_boot_id_ = 0, sim_restarts_ = 0;
  bool have_last_ = false;
  bool done_ = false;
  // Real time (own clock): wall seconds since the first command.
  double clock_start_s_ = -1, model_until_s_ = 0, worst_cut_s_ = 0;
  double last_valid_frame_s_[4] = {0, 0, 0, 0};
  int older_streak_ = 0;
  std::int64_t older_last_seq_ = 0, resyncs_ = 0;
  std::int64_t latest_utime_ = 0;
  // Hot standby (lockstep): the step being decided and what each computer offered for it.
  CommandSelector selector_;
  StepVerdict verdict_;  ///< of the step whose command is being processed
  std::array<airtube::esc_command_t, 2> pending_command_{};
  std::array<bool, 2> offered_{false, false};
  std::array<bool, 2> answering_{true,
                                 true};  ///< answered its last step (expected until it misses one)
  std::array<std::int64_t, 2> missed_{0, 0};
  std::int64_t steps_without_command_ = 0, link_cut_commands_ = 0;
  std::unique_ptr<airtube::mission_t> handover_;  ///< on the heap: 8 KiB of route text
  std::int64_t handovers_ = 0;
  double last_handover_s_ = -1;
  bool pending_ = false;
  std::int64_t pending_utime_ = -1, decided_utime_ = -1;
  double step_deadline_s_ = 0;
};

}  // namespace airtube::hil
