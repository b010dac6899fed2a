#pragma once
/// @file
/// The simulator's LCM node: the nonlinear plant publishing the vehicle state every control
/// period (with its run id, new at every start) and, in lockstep, advancing only after the
/// motor forces for that state have arrived (asking again after retry_ms); in real time on the
/// wall clock with the latest forces. Forces that are NaN, negative or above the motor range
/// are refused and counted; duplicates and old answers are ignored. A library (header only), so
/// that it is tested in one process over memq://.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/diagnostic.hpp"
#include "airtube/hil/flight_recorder.hpp"
#include "airtube/hil/lcm_boolean.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/lcm_translate.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/sim/motor_spread.hpp"
#include "airtube/sim/navigation.hpp"
#include "airtube/sim/nonlinear_plant.hpp"
#include "airtube/sim/state_fault.hpp"
#include "airtube/sim/wind.hpp"
#include "airtube/truth_t.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "airtube/world_t.hpp"

namespace airtube::hil {

struct SimOptions {
  std::string url = kDefaultLcmUrl;
  std::string prefix = kDefaultPrefix;
  double period_s = app::kControlPeriodS;
  double max_time_s = 3600;
  double step_timeout_s = 10;   ///< wall time to wait for the forces of one state
  double retry_ms = 50;         ///< the state is published again after this long without forces
  double start_timeout_s = 20;  ///< wall time to wait for the other two processes
  std::string inertia = "table1";
  bool realtime = false;   ///< run on the wall clock instead of lockstep
  double max_rate_hz = 0;  ///< lockstep: at most this many steps a wall second (0: no limit)
  /// Lockstep: a step ends only once the flight recorder (airtube-recorder) has acknowledged
  /// that its log holds all of it; the recorder's heartbeat is awaited at start too.
  bool wait_for_recorder = false;
  /// The state again after this long with forces but no acknowledgement: shorter than the
  /// flight computer's stale limit (0.3 s), so that a step message lost to a flood is asked for
  /// again before the flight computer's clock would enter the ladder.
  double recorder_retry_ms = 100;
  /// Lockstep: the flight recorder inside this process (hil/flight_recorder.hpp) writes this
  /// LCM log, and a step ends only once it holds all of the step; empty: no log here.
  std::string record_path;
  bool record_expects_command = true;  ///< a step's record includes ESC_COMMAND
  sim::WindConfig wind;
  sim::AeroConfig aero;  ///< the vehicle's drag (airspeed drag on unless --drag off)
  /// The navigation unit whose solution is published as the state (navigation.hpp); the truth
  /// goes to the record only, on TRUTH.
  sim::NavGrade nav_grade = sim::NavGrade::kTruth;
  std::uint64_t nav_seed = 7;
  bool quiet = false;
  /// Fault injection (lockstep): from this simulated time on the simulator hangs, sending
  /// nothing, as a process that stopped does, until it is killed. Negative: never.
  double hang_at_s = -1;
  /// The motors as built (motor_spread.hpp): what the plant gets of the forces it is sent.
  sim::MotorSpreadConfig motors;
  /// The vehicle as built against the controller's (the plant's parameters are already scaled;
  /// these go into the record's world).
  double mass_scale = 1, inertia_scale = 1;
  /// Fault injection: from this simulated time on, for nav_jump_s, the published solution is
  /// nav_jump_m east of where the unit put it (a multipath jump). Negative: never.
  double nav_jump_from_s = -1, nav_jump_s = 0, nav_jump_m = 0;
  /// Fault injection: faults of the state source (state_fault.hpp), applied in order.
  std::vector<sim::StateFault> state_faults;
  /// Real time: end the run (successfully) once the vehicle has rested on the ground this long
  /// after a contact from the air, whatever the flight computer does (0: never). For the
  /// state-source faults, where the flight computer cannot know it has landed.
  double end_on_ground_s = 0;
};

class SimulatorNode {
  using Clock = std::chrono::steady_clock;

 public:
  /// `key` null: an explicit insecure run (nothing signed or checked).
  SimulatorNode(lcm::LCM& lcm, const SimOptions& o, const sim::Params& params, const KeyRing* keys)
      : lcm_(lcm),
        bus_(lcm, keys, link::SenderId::kSimulator),
        o_(o),
        plant_(params, sim::PlantConfig{}),
        motors_(o.motors, sim::Params{}),
        wind_(o.wind),
        nav_(o.nav_grade, o.nav_seed) {
    plant_.setAero(o.aero);
    const Channels ch{o.prefix};
    state_channel_ = ch.state();
    truth_channel_ = ch.truth();
    heartbeat_channel_ = ch.heartbeat("SIM");
    world_channel_ = ch.world("SIM");
    lcm_.subscribe(ch.motorForces(), &SimulatorNode::onForces, this);
    lcm_.subscribe(ch.fcHeartbeat(Computer::kA), &SimulatorNode::onFcHeartbeat, this);
    // A hot standby's: either computer's word that the flight is over ends it (A may be dead).
    standby_heartbeat_channel_ = ch.fcHeartbeat(Computer::kB);
    lcm_.subscribe(standby_heartbeat_channel_, &SimulatorNode::onFcHeartbeat, this);
    lcm_.subscribe(ch.heartbeat("HIL"), &SimulatorNode::onHilHeartbeat, this);
    if (o.wait_for_recorder && !o.realtime) {
      lcm_.subscribe(ch.recorderAck(), &SimulatorNode::onRecorderAck, this);
      lcm_.subscribe(ch.heartbeat("REC"), &SimulatorNode::onRecorderHeartbeat, this);
    }
    period_us_ = static_cast<std::int64_t>(std::llround(o.period_s * 1e6));
    boot_id_ = wallUtime();
    if (!o.record_path.empty()) {
      RecorderOptions r;
      r.prefix = o.prefix;
      r.log_path = o.record_path;
      r.expect_command = o.record_expects_command;
      r.acknowledge = false;  // in this process: the step loop asks it directly
      r.heartbeat_period_s = 1e9;
      recorder_ = std::make_unique<FlightRecorder>(lcm, r, keys);
    }
  }

  /// The in-process recorder (null without record_path).
  const FlightRecorder* recorder() const { return recorder_.get(); }

  std::int64_t retries() const { return retries_; }
  std::int64_t recorderRetries() const { return recorder_retries_; }
  std::int64_t dropped() const { return dropped_ + bus_.counters().dropped(); }
  const BusCounters& busCounters() const { return bus_.counters(); }
  const sim::NonlinearPlant& plant() const { return plant_; }

  int run() {
    if (recorder_ && !recorder_->open()) return 3;
    const int rc = runFlight();
    if (recorder_) {
      recorder_->drain(100);  // the others' last heartbeats
      recorder_->close();
      if (!o_.quiet) printDiagnostic("%s\n", recorder_->summary().c_str());
    }
    if (!o_.quiet) {
      printDiagnostic("airtube-sim: %s\n", sim::describeContacts(plant_.groundContacts()).c_str());
    }
    if (recorder_ && recorder_->counters().write_errors > 0 && rc == 0) return 6;
    return rc;
  }

 private:
  int runFlight() {
    if (!waitForPeers()) return 3;
    plant_.reset(sim::State::Zero(), 0.0);
    contacts_published_ = 0;
    nav_state_ = nav_.measure(plant_.state(), o_.period_s);
    nav_error_ = nav_state_ - plant_.state();
    const auto wall_start = Clock::now();
    std::int64_t k = 0;
    const auto max_steps = static_cast<std::int64_t>(std::ceil(o_.max_time_s / o_.period_s));
    int result = 0;
    if (o_.realtime) return runRealtime(wall_start, max_steps);
    for (; k <= max_steps; ++k) {
      const std::int64_t utime = stepUtime(k, period_us_);
      pauseIfDue(static_cast<double>(k) * o_.period_s);
      if (o_.hang_at_s >= 0 && static_cast<double>(k) * o_.period_s >= o_.hang_at_s - 1e-9) {
        if (!o_.quiet)
          printDiagnostic("airtube-sim: hanging at %.1f s (--hang-at)\n",
                          static_cast<double>(k) * o_.period_s);
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
      }
      publishState(utime);
      if (k % static_cast<std::int64_t>(std::lround(1.0 / o_.period_s)) == 0) {
        heartbeat(ProcessState::kRunning, utime);
      }
      if (!waitForStep(utime)) {
        result = 3;
        break;
      }
      if (fc_finished_) break;
      advancePlant();
      if (o_.max_rate_hz > 0) {
        // Pace the lockstep (a slower study; the recorder needs no pacing).
        const auto due =
            wall_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                             static_cast<double>(k + 1) / o_.max_rate_hz));
        std::this_thread::sleep_until(due);
      }
    }
    if (result == 0 && !fc_finished_) {
      std::cerr << "airtube-sim: stopped at the time limit of " << o_.max_time_s
                << " s without the flight computer finishing\n";
      result = 4;
    }
    const std::int64_t end_utime = stepUtime(k, period_us_);
    for (int i = 0; i < 3; ++i) {  // repeated: a heartbeat may be dropped
      heartbeat(result == 0 ? ProcessState::kFinished : ProcessState::kFailed, end_utime);
    }
    const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
    if (!o_.quiet) {
      printDiagnostic(
          "airtube-sim: %lld steps, %.1f s simulated in %.2f s wall (x%.0f real time), "
          "%lld state retries (%lld for the recorder), %lld messages dropped; %s\n",
          static_cast<long long>(k), static_cast<double>(k) * o_.period_s, wall,
          wall > 0 ? static_cast<double>(k) * o_.period_s / wall : 0.0,
          static_cast<long long>(retries_), static_cast<long long>(recorder_retries_),
          static_cast<long long>(dropped()), describeAuth(bus_).c_str());
    }
    return result;
  }

  /// Real time: one period of wall clock per step; the forces applied are the latest that have
  /// arrived (as ESCs hold their last command); a step whose own answer is late counts as a miss.
  int runRealtime(Clock::time_point wall_start, std::int64_t max_steps) {
    std::int64_t k = 0, misses = 0, clock_resets = 0;
    std::vector<double> latency_ms;
    const auto period = std::chrono::duration<double>(o_.period_s);
    for (; k <= max_steps && !fc_finished_; ++k) {
      const std::int64_t utime = stepUtime(k, period_us_);
      wanted_utime_ = utime;
      answered_ = false;
      state_sent_ = Clock::now();
      publishState(utime);
      if (k % static_cast<std::int64_t>(std::lround(1.0 / o_.period_s)) == 0) {
        heartbeat(ProcessState::kRunning, utime);
      }
      auto tick_end =
          wall_start + std::chrono::duration_cast<Clock::duration>(period * double(k + 1));
      if (Clock::now() > tick_end) {
        // Behind by more than a period (the process was paused or starved): start the clock
        // again from now instead of bursting through the missed periods.
        ++clock_resets;
        wall_start = Clock::now() - std::chrono::duration_cast<Clock::duration>(period * double(k));
        tick_end = wall_start + std::chrono::duration_cast<Clock::duration>(period * double(k + 1));
      }
      while (!fc_finished_) {
        const auto left =
            std::chrono::duration<double, std::milli>(tick_end - Clock::now()).count();
        if (left <= 0) break;
        lcm_.handleTimeout(static_cast<int>(left) + 1);
      }
      if (answered_) {
        latency_ms.push_back(answer_latency_ms_);
      } else {
        ++misses;
      }
      if (fc_finished_) break;
      advancePlant();
      if (restedOnGround()) {
        ended_on_ground_ = true;
        if (!o_.quiet) {
          printDiagnostic(
              "airtube-sim: the vehicle has rested on the ground for %.1f s: the run "
              "ends (--end-on-ground)\n",
              o_.end_on_ground_s);
        }
        break;
      }
    }
    const std::int64_t end_utime = stepUtime(k, period_us_);
    const int result = fc_finished_ || ended_on_ground_ ? 0 : 4;
    for (int i = 0; i < 3; ++i) {
      heartbeat(result == 0 ? ProcessState::kFinished : ProcessState::kFailed, end_utime);
    }
    std::sort(latency_ms.begin(), latency_ms.end());
    auto pct = [&](double p) {
      return latency_ms.empty() ? 0.0
                                : latency_ms[static_cast<std::size_t>(
                                      p * static_cast<double>(latency_ms.size() - 1))];
    };
    if (!o_.quiet) {
      printDiagnostic(
          "airtube-sim: real time: %lld steps (%.1f s), %s; state-to-forces latency "
          "median %.2f ms, p99 %.2f ms, max %.2f ms; %lld steps without their own "
          "answer within the period; %lld clock resets; %lld messages dropped; %s\n",
          static_cast<long long>(k), static_cast<double>(k) * o_.period_s,
          fc_finished_ ? "the flight computer finished" : "time limit", pct(0.5), pct(0.99),
          pct(1.0), static_cast<long long>(misses), static_cast<long long>(clock_resets),
          static_cast<long long>(dropped()), describeAuth(bus_).c_str());
    }
    return result;
  }

  [[nodiscard]] bool waitForPeers() {
    const auto start = Clock::now();
    const bool need_recorder = o_.wait_for_recorder && !o_.realtime;
    auto last_beat = start - std::chrono::seconds(1);
    while (!(fc_seen_ && hil_seen_ && (recorder_seen_ || !need_recorder))) {
      // Ten a second, whatever arrives meanwhile (the record hears our own heartbeats too).
      if (Clock::now() - last_beat >= std::chrono::milliseconds(100)) {
        heartbeat(ProcessState::kStarting, 0);
        last_beat = Clock::now();
      }
      lcm_.handleTimeout(20);
      if (std::chrono::duration<double>(Clock::now() - start).count() > o_.start_timeout_s) {
        std::cerr << "airtube-sim: no heartbeat within " << o_.start_timeout_s << " s from "
                  << (fc_seen_ ? "" : "airtube-fc ") << (hil_seen_ ? "" : "airtube-hil ")
                  << (recorder_seen_ || !need_recorder ? "" : "airtube-recorder ") << "on "
                  << o_.url << " (prefix " << o_.prefix << ")\n";
        return false;
      }
    }
    return true;
  }

  /// Lockstep: waits for the forces that answer the state at `utime` (or the flight computer's
  /// finish) and, with a recorder, for its acknowledgement that the log holds the step. A lost
  /// message is asked for again by publishing the state once more: the others answer a repeated
  /// state with the same messages.
  [[nodiscard]] bool waitForStep(std::int64_t utime) {
    const auto start = Clock::now();
    auto last_send = start;
    have_forces_ = false;
    have_ack_ = false;
    wanted_utime_ = utime;
    const bool need_ack = o_.wait_for_recorder;
    auto answered = [&] { return have_forces_ || fc_finished_; };
    auto recorded = [&] { return !recorder_ || recorder_->lastStepUtime() == utime; };
    auto done = [&] { return answered() && (have_ack_ || !need_ack) && recorded(); };
    while (!done()) {
      lcm_.handleTimeout(static_cast<int>(o_.retry_ms / 4) + 1);
      if (done()) break;
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - start).count() > o_.step_timeout_s) {
        if (!answered()) {
          std::cerr << "airtube-sim: no motor forces for t = " << static_cast<double>(utime) * 1e-6
                    << " s within " << o_.step_timeout_s << " s; is airtube-hil running?\n";
        } else if (!recorded()) {
          std::cerr << "airtube-sim: the flight record does not hold t = "
                    << static_cast<double>(utime) * 1e-6 << " s within " << o_.step_timeout_s
                    << " s; writing " << o_.record_path << " failed?\n";
        } else {
          std::cerr << "airtube-sim: the recorder did not acknowledge t = "
                    << static_cast<double>(utime) * 1e-6 << " s within " << o_.step_timeout_s
                    << " s; is airtube-recorder running?\n";
        }
        return false;
      }
      const double since_ms = std::chrono::duration<double, std::milli>(now - last_send).count();
      if (since_ms > (answered() ? o_.recorder_retry_ms : o_.retry_ms)) {
        publishState(utime);  // the state or an answer to it was lost: ask again
        ++(answered() ? recorder_retries_ : retries_);
        last_send = now;
      }
    }
    return true;
  }

  /// One period with the forces held: the wind, then the plant to the instant the navigation
  /// solution of the next step is valid (latency_s before it), the solution, the rest.
  void advancePlant() {
    if (o_.wind.enabled()) plant_.setWind(wind_.next(o_.period_s));
    const sim::Forces u = o_.motors.active() ? motors_.apply(forces_, o_.period_s) : forces_;
    nav_state_ = sim::advanceAndMeasure(plant_, nav_, u, o_.period_s, nav_error_);
  }

  /// The step's state (the navigation solution), then its truth for the record. A repeat sends
  /// the same two again.
  void publishState(std::int64_t utime) {
    airtube::vehicle_state_t m{};
    m.utime = utime;
    m.seq = state_seq_++;
    m.boot_id = boot_id_;  // the flight computer recognises a restart by it
    fillState(nav_state_, m);
    const double t_s = static_cast<double>(utime) * 1e-6;
    if (o_.nav_jump_from_s >= 0 && t_s >= o_.nav_jump_from_s - 1e-9 &&
        t_s < o_.nav_jump_from_s + o_.nav_jump_s - 1e-9) {
      m.position_m[0] += o_.nav_jump_m;  // the fault: the solution jumps east
    }
    m.on_ground = lcmBoolean(plant_.onGround());  // the skids' contact switch
    publishFaulty(m);
    const sim::State& x = plant_.state();
    airtube::truth_t t{};
    t.utime = utime;
    t.seq = truth_seq_++;
    for (int i = 0; i < 3; ++i) {
      t.position_m[i] = x(i);
      t.velocity_mps[i] = x(3 + i);
      t.euler_rad[i] = x(6 + i);
      t.body_rate_radps[i] = x(9 + i);
      t.wind_mps[i] = plant_.wind()(i);
    }
    for (int i = 0; i < 12; ++i) t.nav_error[i] = nav_error_(i);
    t.nav_latency_s = nav_.levels().latency_s;
    t.nav_grade = static_cast<std::int8_t>(nav_.grade());
    t.drag_energy_j = plant_.dragEnergyJ();
    const std::vector<sim::GroundContact>& contacts = plant_.groundContacts();
    if (contacts.size() > contacts_published_) {
      const std::vector<sim::GroundContact> fresh(
          contacts.begin() + static_cast<std::ptrdiff_t>(contacts_published_), contacts.end());
      const sim::GroundContact& c = *sim::worstContact(fresh);
      t.contacts_in_period = static_cast<std::int32_t>(fresh.size());
      t.contact_t_s = c.t_s;
      t.contact_down_mps = c.down_mps;
      t.contact_across_mps = c.across_mps;
      t.contact_roll_deg = c.roll_deg;
      t.contact_pitch_deg = c.pitch_deg;
      t.contact_x_m = c.x_m;
      t.contact_y_m = c.y_m;
      contacts_published_ = contacts.size();
    }
    bus_.publish(truth_channel_, t);
  }

  /// --end-on-ground: on the ground for end_on_ground_s since the last contact from the air.
  [[nodiscard]] bool restedOnGround() const {
    if (o_.end_on_ground_s <= 0 || !plant_.onGround() || plant_.groundContacts().empty()) {
      return false;
    }
    return plant_.timeS() - plant_.groundContacts().back().t_s >= o_.end_on_ground_s;
  }

  /// kPause: the pause, once, when its time has come (lockstep).
  void pauseIfDue(double t_s) {
    for (std::size_t i = 0; i < o_.state_faults.size(); ++i) {
      const sim::StateFault& f = o_.state_faults[i];
      if (f.kind != sim::StateFault::Kind::kPause || paused_ || t_s < f.at_s - 1e-9) continue;
      paused_ = true;
      if (!o_.quiet) {
        printDiagnostic("airtube-sim: pausing %.1f s of wall time at %.1f s (--state-fault)\n",
                        sim::StateFault::kPauseS, t_s);
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(sim::StateFault::kPauseS));
    }
  }

  /// The state as the faults make it (state_fault.hpp), published; unchanged without one.
  void publishFaulty(airtube::vehicle_state_t m) {
    bool send = true;
    for (const sim::StateFault& f : o_.state_faults) send = applyFault(f, m) && send;
    if (send) bus_.publish(state_channel_, m);
  }

  /// One fault on the state about to go out; false when it must not go out.
  [[nodiscard]] bool applyFault(const sim::StateFault& f, airtube::vehicle_state_t& m) {
    using Kind = sim::StateFault::Kind;
    const double t_s = static_cast<double>(m.utime) * 1e-6;
    const bool from_at = t_s >= f.at_s - 1e-9;
    switch (f.kind) {
      case Kind::kNone:
      case Kind::kPause:
        break;
      case Kind::kZerosNewRun:
        if (from_at && t_s < f.at_s + 1.0) {
          airtube::vehicle_state_t zeros{};
          zeros.utime = m.utime - static_cast<std::int64_t>(std::llround(f.at_s * 1e6));
          zeros.seq = m.seq;
          zeros.boot_id = boot_id_ + 1;
          zeros.on_ground = true;
          bus_.publish(state_channel_, m);  // the real state first, then the zeros
          bus_.publish(state_channel_, zeros);
          ++faulty_states_;
          return false;
        }
        break;
      case Kind::kBadState:
        if (from_at && (bad_state_utime_ < 0 || bad_state_utime_ == m.utime)) {
          bad_state_utime_ = m.utime;  // the same state if asked for again
          m.position_m[2] = 0.2;
          for (double& v : m.velocity_mps) v = 0;
          m.on_ground = true;
          ++faulty_states_;
        }
        break;
      case Kind::kFreeze:
        if (from_at) {
          if (!frozen_) {
            frozen_ = true;
            frozen_state_ = m;
          }
          m = frozen_state_;
          ++faulty_states_;
        }
        break;
      case Kind::kStopAbove:
        stopped_ = stopped_ || plant_.state()(2) > f.height_m;
        if (stopped_) {
          ++faulty_states_;
          return false;  // the state source is gone
        }
        break;
    }
    return true;
  }

  void onForces(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::motor_forces_t m;
    if (!bus_.receive(rbuf, channel, link::SenderId::kBridge, m)) return;  // counted
    if (o_.realtime) {
      // The latest command holds, as on real ESCs; only an older one is ignored.
      if (m.utime < last_forces_utime_) return;
    } else if (m.utime != wanted_utime_ || have_forces_) {
      return;  // an old answer or a duplicate
    }
    sim::Forces f;
    for (int i = 0; i < 4; ++i) f(i) = m.force_n[i];
    if (!f.allFinite() || f.minCoeff() < 0 ||
        f.maxCoeff() > plant_.params().motor_force_max_n + 1) {
      ++dropped_;  // never applied: the plant's boundary would refuse it
      return;
    }
    forces_ = f;
    have_forces_ = true;
    last_forces_utime_ = m.utime;
    if (o_.realtime && m.utime == wanted_utime_ && !answered_) {
      answered_ = true;
      answer_latency_ms_ =
          std::chrono::duration<double, std::milli>(Clock::now() - state_sent_).count();
    }
  }

  void onFcHeartbeat(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::heartbeat_t hb;
    const link::SenderId from = channel == standby_heartbeat_channel_
                                    ? link::SenderId::kStandbyComputer
                                    : link::SenderId::kFlightComputer;
    if (!bus_.receive(rbuf, channel, from, hb)) return;
    fc_seen_ = true;
    if (hb.state == static_cast<std::int8_t>(ProcessState::kFinished) &&
        (hb.utime == wanted_utime_ ||
         (o_.realtime && hb.utime >= 0 && hb.utime <= wanted_utime_))) {
      fc_finished_ = true;
    }
  }

  void onHilHeartbeat(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::heartbeat_t hb;
    if (!bus_.receive(rbuf, channel, link::SenderId::kBridge, hb)) return;
    hil_seen_ = true;
  }

  void onRecorderAck(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::heartbeat_t hb;
    if (!bus_.receive(rbuf, channel, link::SenderId::kRecorder, hb)) return;
    if (hb.utime == wanted_utime_) have_ack_ = true;
  }

  void onRecorderHeartbeat(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::heartbeat_t hb;
    if (!bus_.receive(rbuf, channel, link::SenderId::kRecorder, hb)) return;
    recorder_seen_ = true;
  }

  void heartbeat(ProcessState state, std::int64_t utime) {
    publishHeartbeat(bus_, heartbeat_channel_, Process::kSim, state, utime, heartbeat_seq_,
                     boot_id_);
    publishWorld(utime);
  }

  /// The simulator's part of the world, for the record (world_t.lcm).
  void publishWorld(std::int64_t utime) {
    airtube::world_t w{};
    w.utime = utime;
    w.part = 1;
    w.inertia = static_cast<std::int8_t>(o_.inertia == "table1" ? 0 : 1);
    w.drag = static_cast<std::int8_t>(o_.aero.airspeed_drag ? 1 : 0);
    w.drag_area_m2 = o_.aero.drag_area_m2;
    w.wind_east_mps = o_.wind.mean_east_mps;
    w.wind_north_mps = o_.wind.mean_north_mps;
    w.gust_std_mps = o_.wind.gust_std_mps;
    w.gust_tau_s = o_.wind.gust_tau_s;
    w.wind_seed = static_cast<std::int64_t>(o_.wind.seed);
    w.nav_grade = static_cast<std::int8_t>(o_.nav_grade);
    w.nav_seed = static_cast<std::int64_t>(o_.nav_seed);
    w.mass_scale = o_.mass_scale;
    w.inertia_scale = o_.inertia_scale;
    for (int i = 0; i < 4; ++i) {
      w.motor_scale[i] = o_.motors.thrust_scale(i);
      w.motor_lag_s[i] = o_.motors.lag_s(i);
    }
    w.nav_jump_from_s = o_.nav_jump_from_s;
    w.nav_jump_s = o_.nav_jump_s;
    w.nav_jump_m = o_.nav_jump_m;
    bus_.publish(world_channel_, w);
  }

  lcm::LCM& lcm_;
  SignedBus bus_;
  std::unique_ptr<FlightRecorder> recorder_;
  SimOptions o_;
  sim::NonlinearPlant plant_;
  sim::MotorSpread motors_;
  sim::Wind wind_;
  sim::NavigationUnit nav_;
  sim::State nav_state_ = sim::State::Zero(), nav_error_ = sim::State::Zero();
  std::int64_t truth_seq_ = 0;
  std::string state_channel_, truth_channel_, heartbeat_channel_, world_channel_;
  std::int64_t period_us_ = 100000, wanted_utime_ = -1;
  std::int64_t state_seq_ = 0, heartbeat_seq_ = 0, retries_ = 0, dropped_ = 0, boot_id_ = 0;
  std::size_t contacts_published_ = 0;  ///< the plant's contacts already in a truth_t
  std::int64_t recorder_retries_ = 0;
  std::int64_t faulty_states_ = 0;     ///< states the fault changed, added or withheld
  std::int64_t bad_state_utime_ = -1;  ///< kBadState: the state it replaced
  bool frozen_ = false, stopped_ = false, ended_on_ground_ = false, paused_ = false;
  airtube::vehicle_state_t frozen_state_{};
  bool have_ack_ = false, recorder_seen_ = false;
  sim::Forces forces_ = sim::Forces::Zero();
  std::string standby_heartbeat_channel_;
  bool have_forces_ = false, fc_finished_ = false, fc_seen_ = false, hil_seen_ = false;
  std::int64_t last_forces_utime_ = -1;
  bool answered_ = false;
  double answer_latency_ms_ = 0;
  Clock::time_point state_sent_{};
};

}  // namespace airtube::hil
