#include "airtube/hil/fc_node.hpp"
#include "airtube/hil/diagnostic.hpp"
#include "airtube/hil/lcm_boolean.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "airtube/esc_telemetry_t.hpp"
#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/lcm_translate.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/vehicle_state_t.hpp"

namespace airtube::hil {

FlightComputerNode::FlightComputerNode(lcm::LCM& lcm, const std::string& prefix,
                                       app::FlightCore<double>& core, const KeyRing* keys,
                                       Computer computer)
    : lcm_(lcm),
      computer_(computer),
      bus_(lcm, keys,
           computer == Computer::kB ? link::SenderId::kStandbyComputer
                                    : link::SenderId::kFlightComputer),
      core_(core),
      ch_{prefix} {
  lcm_.subscribe(ch_.state(), &FlightComputerNode::onState, this);
  lcm_.subscribe(ch_.escTelemetry(), &FlightComputerNode::onTelemetry, this);
  lcm_.subscribe(ch_.heartbeat("SIM"), &FlightComputerNode::onSimHeartbeat, this);
  lcm_.subscribe(ch_.motorForces(), &FlightComputerNode::onForces, this);
  boot_id_ = wallUtime();
}

std::int64_t FlightComputerNode::messagesDropped() const {
  return bus_.counters().dropped() + counters_.off_grid + core_.intakeCounters().refused() +
         core_.counters().no_route_states;
}

int FlightComputerNode::spinOnce(int wait_ms, std::uint64_t now_us) {
  now_us_ = now_us;
  const int handled = lcm_.handleTimeout(wait_ms);
  if (handled < 0) return -1;
  app::CoreCommand c;
  if (core_.onTick(now_us, c)) {
    ++counters_.tick_commands;
    publish(c, 0);
  }
  refreshCommand(now_us);
  return handled;
}

void FlightComputerNode::refreshCommand(std::uint64_t now_us) {
  if (!have_command_ ||
      now_us < last_command_us_ + static_cast<std::uint64_t>(app::kControlPeriodUs)) {
    return;
  }
  bus_.publish(ch_.escCommand(computer_), last_command_);
  last_command_us_ = now_us;
  ++counters_.refreshes;
}

void FlightComputerNode::onState(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  airtube::vehicle_state_t m;
  if (!bus_.receive(rbuf, channel, link::SenderId::kSimulator, m)) return;  // counted
  if (m.utime % app::kControlPeriodUs != 0) {
    ++counters_.off_grid;  // not on the control grid: not a state of this system
    return;
  }
  if (before_state_ && !before_state_(m.utime)) return;  // not heard (still booting)
  const auto t0 = std::chrono::steady_clock::now();
  app::CoreCommand c;
  if (!core_.onState(toStateSample(m), now_us_, c)) return;  // refused, counted by the core
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (core_.lastVerdict() == app::IntakeVerdict::kRepeat) {
    ++counters_.repeats;
  } else {
    ++counters_.answers;
  }
  last_utime_ = c.state_utime;
  // Finished: the heartbeat goes before the command, so that a lockstep simulator hears that
  // the flight is over before the forces that would let it take another step.
  if (core_.finished()) heartbeat();
  publish(c, solve_us);
}

void FlightComputerNode::publish(const app::CoreCommand& c, double solve_us) {
  airtube::esc_command_t cmd = toEscCommand(c, app::kControlPeriodUs);
  cmd.boot_id = boot_id_;
  if (command_bias_from_s_ >= 0 &&
      static_cast<double>(c.state_utime) * 1e-6 >= command_bias_from_s_) {
    // The fault: motor 1 asked for more than the core computed (its telemetry bit kept).
    esc::DshotFrame frame;
    if (esc::decodeDshot(static_cast<std::uint16_t>(cmd.dshot[0]), frame) &&
        frame.value >= esc::kDshotMinThrottle) {
      const esc::ThrustCurve curve;
      const std::uint16_t value = curve.throttleFor(curve.forceAt(frame.value) + command_bias_n_);
      cmd.dshot[0] = static_cast<std::int16_t>(esc::encodeDshot(value, frame.telemetry));
    }
  }
  bus_.publish(ch_.escCommand(computer_), cmd);
  last_command_ = cmd;
  have_command_ = true;
  last_command_us_ = now_us_;
  airtube::controller_status_t s{};
  fillStatus(c, s);
  s.seq = status_seq_++;
  s.solve_us = c.solved ? solve_us : 0;
  s.landed = lcmBoolean(core_.missionComplete());
  s.fallbacks_total = static_cast<std::int32_t>(core_.counters().fallbacks);
  s.messages_dropped = messagesDropped();
  s.states_refused = core_.intakeCounters().refused();
  if (core_.controller().contouring()) {
    // The progress decision's reference (no clock of the plan's).
    const Eigen::Vector3d p = core_.controller().referencePosition(0);
    const Eigen::Vector3d v = core_.controller().referenceVelocity(0);
    for (int i = 0; i < 3; ++i) {
      s.reference_position_m[i] = p(i);
      s.reference_velocity_mps[i] = v(i);
    }
  } else {
    const route::ReferenceSample ref = core_.plan().sample(c.t_s);
    s.reference_position_m[0] = ref.position_m.x;
    s.reference_position_m[1] = ref.position_m.y;
    s.reference_position_m[2] = ref.position_m.z;
    s.reference_velocity_mps[0] = ref.velocity_mps.x;
    s.reference_velocity_mps[1] = ref.velocity_mps.y;
    s.reference_velocity_mps[2] = ref.velocity_mps.z;
  }
  if (c.solved) {
    for (int k = 0; k < kPredictedPoints; ++k) {
      const Eigen::Vector3d p = core_.controller().predictedPosition(k);
      for (int i = 0; i < 3; ++i) s.predicted_position_m[k][i] = p(i);
    }
  }
  bus_.publish(ch_.controllerStatus(computer_), s);
}

void FlightComputerNode::onTelemetry(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  airtube::esc_telemetry_t t;
  if (!bus_.receive(rbuf, channel, link::SenderId::kBridge, t)) return;
  std::uint8_t mask = 0;
  for (int i = 0; i < 4; ++i) mask = static_cast<std::uint8_t>(mask | (t.armed[i] ? 1u << i : 0u));
  core_.onTelemetry(t.utime, mask);
  app::MotorTelemetry speeds;
  for (int i = 0; i < 4; ++i) {
    speeds.erpm[i] = static_cast<double>(t.erpm[i]);
    speeds.current_a[i] = t.current_a[i];
  }
  core_.onMotorTelemetry(t.utime, speeds);
}

void FlightComputerNode::onForces(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  airtube::motor_forces_t f;
  if (!bus_.receive(rbuf, channel, link::SenderId::kBridge, f)) return;  // counted
  if (f.ladder && !ladder_heard_) {
    ladder_heard_ = true;  // latched at the bridge: once is enough
    core_.descendOnVerdict();
  }
}

void FlightComputerNode::onSimHeartbeat(const lcm::ReceiveBuffer* rbuf,
                                        const std::string& channel) {
  airtube::heartbeat_t hb;
  if (!bus_.receive(rbuf, channel, link::SenderId::kSimulator, hb)) return;
  // A restart is recognised by the boot id in the states themselves (the core); this only
  // counts it for the summary.
  if (sim_boot_id_ != 0 && hb.boot_id != sim_boot_id_) ++counters_.sim_restarts_seen;
  sim_boot_id_ = hb.boot_id;
  if (hb.state == static_cast<std::int8_t>(ProcessState::kFinished) ||
      hb.state == static_cast<std::int8_t>(ProcessState::kFailed)) {
    sim_done_ = true;
  }
}

void FlightComputerNode::heartbeat() {
  publishHeartbeat(bus_, ch_.fcHeartbeat(computer_), Process::kFlightComputer,
                   core_.finished() ? ProcessState::kFinished : ProcessState::kRunning, last_utime_,
                   heartbeat_seq_, boot_id_);
  if (mission_) {
    mission_->utime = last_utime_;
    mission_->boot_id = boot_id_;
    bus_.publish(ch_.mission(computer_), *mission_);
  }
}

void FlightComputerNode::setMission(const airtube::mission_t& mission) {
  mission_ = std::make_unique<airtube::mission_t>(mission);
}

int FlightComputerNode::run(double idle_timeout_s, const std::string& url) {
  using Clock = std::chrono::steady_clock;
  auto monotonicUs = [] {
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch())
            .count());
  };
  auto last_traffic = Clock::now();
  auto last_beat = last_traffic - std::chrono::seconds(2);
  while (!simulatorDone()) {
    // 10 ms waits: the core's clock runs at ten times the control rate.
    const int handled = spinOnce(10, monotonicUs());
    if (handled < 0) {
      std::cerr << "airtube-fc: LCM error on " << url << "\n";
      return 3;
    }
    const auto now = Clock::now();
    if (handled > 0) last_traffic = now;
    if (now - last_beat > std::chrono::seconds(1)) {
      heartbeat();
      last_beat = now;
    }
    if (std::chrono::duration<double>(now - last_traffic).count() > idle_timeout_s) {
      std::cerr << "airtube-fc: no message for " << idle_timeout_s
                << " s; is airtube-sim running on " << url << "?\n";
      return 3;
    }
  }
  return 0;
}

std::string FlightComputerNode::summary() const {
  const app::CoreCounters& c = core_.counters();
  const app::IntakeCounters& in = core_.intakeCounters();
  const char* name = computer_ == Computer::kB ? "airtube-fc B" : "airtube-fc";
  return formatText(
      "%s: %s after %u steps, %u fallbacks, %lld messages dropped, %lld state retries "
      "answered, %lld command refreshes, %u re-arms, %u simulator restarts, %u failsafe entries, "
      "%u recoveries; states refused: %u old, %u ahead, %u other run, %u resyncs; ladder: %u "
      "holds, %u descents, %u open-loop descents (%u past their bound), %u failsafe landings, %u "
      "lift-offs while landed, %u frozen streams; navigation: %u solutions refused by the jump "
      "gate, %u re-syncs; %u motors found lost; %u descents on the selector's verdict; final rung "
      "%s\n%s: %s",
      name, core_.missionComplete() ? "landed" : (core_.finished() ? "disarmed" : "stopped"),
      c.steps, c.fallbacks, static_cast<long long>(messagesDropped()),
      static_cast<long long>(counters_.repeats), static_cast<long long>(counters_.refreshes),
      c.rearms, c.restarts, c.stale_entries, c.stale_recoveries, in.old, in.ahead, in.other_run,
      in.resyncs, c.holds, c.descents, c.open_loop_descents, c.open_loop_overruns,
      c.failsafe_landings, c.liftoffs_in_landed, c.frozen_entries, core_.navCounters().rejected,
      core_.navCounters().resyncs, c.motor_losses, c.descent_verdicts, app::toString(core_.rung()),
      name, describeAuth(bus_).c_str());
}

}  // namespace airtube::hil
