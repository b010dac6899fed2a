// airtube-fc: the flight computer as a process. The firmware controller (route plan, MPC, ESC
// commander) behind a thin LCM adapter: each vehicle state in, four DShot words and the
// controller status out. The adapter may use the heap; the firmware it drives does not.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/esc_telemetry_t.hpp"
#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/esc/esc_commander.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/route/flight_plan.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "flight.hpp"

namespace {

using namespace airtube;
using Clock = std::chrono::steady_clock;

// The firmware's objects, in static storage as on the flight computer.
control::MpcController<double> g_controller;
route::RoutePlan g_plan;
esc::EscCommander g_commander;

struct Options {
  std::string url = hil::kDefaultLcmUrl;
  std::string prefix = hil::kDefaultPrefix;
  double period_s = 0.1;
  double idle_timeout_s = 30;
  bool realtime = false;        ///< own 10 Hz timer on the latest state (else: on each state)
  double stale_limit_s = 0.3;   ///< real time: a state older than this triggers the failsafe
  double failsafe_hold_s = 2.0; ///< failsafe: hover trim this long, then the descent trim
  double descent_thrust_share = 0.97;  ///< failsafe descent: this share of m g, level
  bool quiet = false;
};

class FlightComputer {
 public:
  FlightComputer(lcm::LCM& lcm, const Options& o, const fly::FlightOptions& flight)
      : lcm_(lcm), o_(o), flight_(flight) {
    const hil::Channels ch{o.prefix};
    command_channel_ = ch.escCommand();
    status_channel_ = ch.controllerStatus();
    heartbeat_channel_ = ch.heartbeat("FC");
    lcm_.subscribe(ch.state(), &FlightComputer::onState, this);
    lcm_.subscribe(ch.escTelemetry(), &FlightComputer::onTelemetry, this);
    lcm_.subscribe(ch.heartbeat("SIM"), &FlightComputer::onSimHeartbeat, this);
    period_us_ = static_cast<std::int64_t>(o.period_s * 1e6 + 0.5);
    boot_id_ = hil::wallUtime();
  }

  int run() {
    auto last_traffic = Clock::now();
    auto last_beat = last_traffic - std::chrono::seconds(2);
    auto next_tick = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(o_.period_s));
    while (!done_) {
      int wait_ms = 100;
      if (o_.realtime) {
        const auto now = Clock::now();
        if (now >= next_tick) {
          tick();
          next_tick += period;
          if (next_tick < now) next_tick = now + period;  // fell behind: skip, never burst
        }
        wait_ms = static_cast<int>(
                      std::chrono::duration<double, std::milli>(next_tick - Clock::now()).count()) +
                  1;
        if (wait_ms < 1) wait_ms = 1;
      }
      const int handled = lcm_.handleTimeout(wait_ms);
      if (handled < 0) {
        std::cerr << "airtube-fc: LCM error on " << o_.url << "\n";
        return 3;
      }
      const auto now = Clock::now();
      if (handled > 0) last_traffic = now;
      if (now - last_beat > std::chrono::seconds(1)) {
        heartbeat(finished_ ? hil::ProcessState::kFinished : hil::ProcessState::kRunning);
        last_beat = now;
      }
      if (std::chrono::duration<double>(now - last_traffic).count() > o_.idle_timeout_s) {
        std::cerr << "airtube-fc: no message for " << o_.idle_timeout_s
                  << " s; is airtube-sim running on " << o_.url << "?\n";
        return 3;
      }
    }
    if (!o_.quiet) {
      std::fprintf(stderr,
                   "airtube-fc: %s after %lld steps, %lld fallbacks, %lld messages dropped, "
                   "%lld state retries answered, %lld re-arms, %lld simulator restarts, "
                   "%lld failsafe entries, %lld recoveries\n",
                   finished_ ? "landed" : "stopped", static_cast<long long>(steps_),
                   static_cast<long long>(fallbacks_), static_cast<long long>(dropped_),
                   static_cast<long long>(repeats_), static_cast<long long>(rearms_),
                   static_cast<long long>(sim_restarts_),
                   static_cast<long long>(failsafe_entries_),
                   static_cast<long long>(failsafe_recoveries_));
    }
    return finished_ ? 0 : 4;
  }

 private:
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    airtube::vehicle_state_t m;
    if (!hil::decodeChecked(rbuf, m)) {
      ++dropped_;
      return;
    }
    if (m.utime < 0 || m.utime % period_us_ != 0) {
      ++dropped_;
      return;
    }
    if (o_.realtime) {  // the timer uses it
      latest_ = m;
      latest_rx_ = Clock::now();
      have_latest_ = true;
      return;
    }
    stepOn(m);
  }

  /// Real time: every period, the latest state if it is fresh; the failsafe if it is stale.
  void tick() {
    if (!have_latest_ || finished_) return;
    const double age = std::chrono::duration<double>(Clock::now() - latest_rx_).count();
    if (age > o_.stale_limit_s) {
      failsafeCommand();
      return;
    }
    if (in_failsafe_) {
      in_failsafe_ = false;
      ++failsafe_recoveries_;
      g_controller.reset();  // the warm start is from before the gap
      std::fprintf(stderr, "airtube-fc: fresh state again after the failsafe; resuming\n");
    }
    if (latest_.utime / period_us_ == last_step_) {
      lcm_.publish(command_channel_, &last_command_);  // no new state yet: keep the ESCs fed
      return;
    }
    stepOn(latest_);
  }

  /// Stale state: hold with the hover trim, then sink slowly with a level, reduced thrust, until
  /// fresh state returns. Open loop: without a state nothing better is known.
  void failsafeCommand() {
    const auto now = Clock::now();
    if (!in_failsafe_) {
      in_failsafe_ = true;
      failsafe_start_ = now;
      ++failsafe_entries_;
      std::fprintf(stderr, "airtube-fc: state older than %.2f s: failsafe (hold, then descent)\n",
                   o_.stale_limit_s);
    }
    const double in_s = std::chrono::duration<double>(now - failsafe_start_).count();
    const double share = in_s < o_.failsafe_hold_s ? 1.0 : o_.descent_thrust_share;
    const model::VehicleParams<double> params;
    const Eigen::Vector4d f = Eigen::Vector4d::Constant(share * params.hoverForcePerMotorN());
    const double t_s = static_cast<double>(latest_.utime / period_us_) * o_.period_s;
    const esc::EscCommander::Frames frames = g_commander.command(f, t_s + in_s);
    airtube::esc_command_t c = last_command_;
    c.utime = latest_.utime;
    c.seq = command_seq_++;
    for (int i = 0; i < 4; ++i) c.dshot[i] = static_cast<std::int16_t>(frames.word[i]);
    c.armed = frames.armed;
    lcm_.publish(command_channel_, &c);
    airtube::controller_status_t st = last_status_;
    st.seq = status_seq_++;
    st.failsafe = true;
    st.holding = in_s < o_.failsafe_hold_s;
    for (int i = 0; i < 4; ++i) st.motor_force_cmd_n[i] = f(i);
    lcm_.publish(status_channel_, &st);
  }

  void stepOn(const airtube::vehicle_state_t& m) {
    const std::int64_t k = m.utime / period_us_;
    if (k == last_step_) {  // the simulator asks again: same answer, no second solve
      ++repeats_;
      if (finished_) {
        heartbeat(hil::ProcessState::kFinished);
      } else {
        lcm_.publish(command_channel_, &last_command_);
        lcm_.publish(status_channel_, &last_status_);
      }
      return;
    }
    if (k < last_step_) {
      ++dropped_;  // older than what was already answered (a restarted simulator says so first)
      return;
    }
    last_step_ = k;
    Eigen::Matrix<double, 12, 1> x;
    for (int i = 0; i < 3; ++i) {
      x(i) = m.position_m[i];
      x(3 + i) = m.velocity_mps[i];
      x(6 + i) = m.euler_rad[i];
      x(9 + i) = m.body_rate_radps[i];
    }
    const double t_s = static_cast<double>(k) * o_.period_s;
    const int last = g_plan.numStops() - 1;
    if (t_s >= g_plan.landingTimeS(last) && fly::landedAt(g_plan.stop(last), x, flight_)) {
      finished_ = true;
      airtube::controller_status_t s{};
      s.utime = m.utime;
      s.seq = status_seq_++;
      s.state_utime = m.utime;
      s.landed = true;
      s.fallbacks_total = static_cast<std::int32_t>(fallbacks_);
      lcm_.publish(status_channel_, &s);
      heartbeat(hil::ProcessState::kFinished, m.utime);
      done_after_linger_ = Clock::now();
      return;
    }
    if (rearm_) {
      g_commander.reset();
      rearm_ = false;
      ++rearms_;
    }
    const auto t0 = Clock::now();
    const control::ControlOutput out = g_controller.step(x, t_s, g_plan);
    const esc::EscCommander::Frames frames =
        g_commander.command(out.motor_force_n, t_s, /*telemetry=*/k % 10 == 0);
    const double solve_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    ++steps_;
    if (out.fallback) ++fallbacks_;

    airtube::esc_command_t c{};
    c.utime = m.utime;
    c.seq = command_seq_++;
    c.state_utime = m.utime;
    for (int i = 0; i < 4; ++i) c.dshot[i] = static_cast<std::int16_t>(frames.word[i]);
    c.armed = frames.armed;
    last_command_ = c;
    lcm_.publish(command_channel_, &c);

    airtube::controller_status_t s{};
    s.utime = m.utime;
    s.seq = status_seq_++;
    s.state_utime = m.utime;
    s.solve_us = solve_us;
    s.iterations = out.iterations;
    s.solver_status = static_cast<std::int8_t>(out.status);
    s.fallback = out.fallback;
    s.holding = out.holding;
    s.failsafe = false;
    s.landed = false;
    s.fallbacks_total = static_cast<std::int32_t>(fallbacks_);
    const route::ReferenceSample ref = g_plan.sample(t_s);
    s.leg = ref.leg;
    s.active_state_bounds = out.active_state_bounds;
    for (int i = 0; i < 4; ++i) s.motor_force_cmd_n[i] = out.motor_force_n(i);
    s.reference_position_m[0] = ref.position_m.x;
    s.reference_position_m[1] = ref.position_m.y;
    s.reference_position_m[2] = ref.position_m.z;
    s.reference_velocity_mps[0] = ref.velocity_mps.x;
    s.reference_velocity_mps[1] = ref.velocity_mps.y;
    s.reference_velocity_mps[2] = ref.velocity_mps.z;
    for (int kk = 0; kk <= solver::kFlightHorizon; ++kk) {
      const Eigen::Vector3d p = g_controller.predictedPosition(kk);
      for (int i = 0; i < 3; ++i) s.predicted_position_m[kk][i] = p(i);
    }
    s.messages_dropped = dropped_;
    last_status_ = s;
    lcm_.publish(status_channel_, &s);
  }

  void onTelemetry(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    airtube::esc_telemetry_t t;
    if (!hil::decodeChecked(rbuf, t)) {
      ++dropped_;
      return;
    }
    // An ESC that is not armed although it was sent throttle has lost its arming (the bridge
    // restarted, or cut a motor on signal loss): send the arming sequence again.
    if (t.utime == last_command_.state_utime && last_command_.armed) {
      for (int i = 0; i < 4; ++i) {
        if (!t.armed[i]) rearm_ = true;
      }
    }
  }

  void onSimHeartbeat(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    airtube::heartbeat_t hb;
    if (!hil::decodeChecked(rbuf, hb)) {
      ++dropped_;
      return;
    }
    if (sim_boot_id_ != 0 && hb.boot_id != sim_boot_id_) {
      // The simulator restarted: the flight starts again from its new state.
      g_controller.reset();
      g_commander.reset();
      last_step_ = -1;
      finished_ = false;
      ++sim_restarts_;
      std::fprintf(stderr, "airtube-fc: the simulator restarted; the flight starts again\n");
    }
    sim_boot_id_ = hb.boot_id;
    if (hb.state == static_cast<std::int8_t>(hil::ProcessState::kFinished) ||
        hb.state == static_cast<std::int8_t>(hil::ProcessState::kFailed)) {
      done_ = true;
    }
  }

  void heartbeat(hil::ProcessState state, std::int64_t utime = -1) {
    hil::publishHeartbeat(lcm_, heartbeat_channel_, hil::Process::kFlightComputer, state,
                          utime >= 0 ? utime : last_step_ * period_us_, heartbeat_seq_, boot_id_);
  }

  lcm::LCM& lcm_;
  Options o_;
  fly::FlightOptions flight_;
  std::string command_channel_, status_channel_, heartbeat_channel_;
  airtube::esc_command_t last_command_{};
  airtube::controller_status_t last_status_{};
  std::int64_t period_us_ = 100000, last_step_ = -1;
  std::int64_t command_seq_ = 0, status_seq_ = 0, heartbeat_seq_ = 0;
  std::int64_t steps_ = 0, fallbacks_ = 0, dropped_ = 0, repeats_ = 0, boot_id_ = 0;
  std::int64_t rearms_ = 0, sim_boot_id_ = 0, sim_restarts_ = 0;
  bool finished_ = false, done_ = false, rearm_ = false;
  airtube::vehicle_state_t latest_{};
  Clock::time_point latest_rx_{}, failsafe_start_{};
  bool have_latest_ = false, in_failsafe_ = false;
  std::int64_t failsafe_entries_ = 0, failsafe_recoveries_ = 0;
  Clock::time_point done_after_linger_{};
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"airtube-fc: the flight computer over LCM: the firmware's route plan, MPC "
               "controller and DShot commander behind a thin LCM adapter."};
  Options o;
  fly::FlightOptions flight;
  std::string route_file = std::string(AIRTUBE_SOURCE_DIR) + "/tools/routes/bay_area.toml";
  std::string profile = "default";
  double tube_radius_m = NAN, attitude_limit_deg = 30.0;
  app.add_option("--route", route_file, "route file (TOML)")->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--profile", profile, "default or seed")
      ->check(CLI::IsMember({"default", "seed"}))->capture_default_str();
  app.add_option("--tube-radius", tube_radius_m, "tube radius in m (default: the route file's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--attitude-limit-deg", attitude_limit_deg, "0 turns it off")
      ->check(CLI::Range(0.0, 89.0))->capture_default_str();
  app.add_option("--landing-tolerance", flight.landing_tolerance_m, "m")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--lcm-url", o.url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", o.prefix, "channel prefix")->capture_default_str();
  app.add_option("--idle-timeout", o.idle_timeout_s, "exit when nothing arrives for this long (s)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--realtime", o.realtime, "run on an own 10 Hz timer with the latest state");
  app.add_option("--stale-limit", o.stale_limit_s,
                 "real time: state older than this (s) triggers the failsafe")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--quiet", o.quiet, "no summary");
  CLI11_PARSE(app, argc, argv);
  route::LocalRoute local;
  try {
    local = route::loadRoute(route_file, g_plan);
  } catch (const route::RouteError& e) {
    std::cerr << "airtube-fc: " << e.what() << "\n";
    return 2;
  }
  control::MpcConfig config;
  config.weights = profile == "seed" ? control::seedWeights() : control::defaultWeights();
  config.tube_radius_m = std::isnan(tube_radius_m) ? local.spec.tube_radius_m : tube_radius_m;
  config.attitude_limit_deg = attitude_limit_deg;
  const control::SetupError e = g_controller.setup(model::VehicleParams<double>(), config);
  if (e != control::SetupError::kOk) {
    std::cerr << "airtube-fc: controller set-up failed: " << control::toString(e) << "\n";
    return 2;
  }
  g_controller.reset();
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    std::cerr << "airtube-fc: cannot open LCM at " << o.url << "\n";
    return 3;
  }
  FlightComputer fc(lcm, o, flight);
  return fc.run();
}
