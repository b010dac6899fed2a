#include "airtube/world/world_config.hpp"

#include <cstdio>
#include <stdexcept>

namespace airtube::world {

void addWorldOptions(cli::CommandLine& app, WorldConfig& w, unsigned parts) {
  if ((parts & kPlantPart) != 0) {
    app.add_option("--plant", w.plant, "plant: nonlinear (the simulator) or linear (the paper's)")
        ->check(cli::IsMember({"linear", "nonlinear"}))
        ->capture_default_str();
    app.add_option("--inertia", w.inertia, "inertia set: table1 (paper Table 1) or point-masses")
        ->check(cli::IsMember({"table1", "point-masses"}))
        ->capture_default_str();
    app.add_option("--wind-east", w.wind.mean_east_mps, "mean wind toward east, m/s");
    app.add_option("--wind-north", w.wind.mean_north_mps, "mean wind toward north, m/s");
    app.add_option("--gust-std", w.wind.gust_std_mps, "gust standard deviation, m/s")
        ->check(cli::NonNegativeNumber);
    app.add_option("--gust-tau", w.wind.gust_tau_s, "gust correlation time, s")
        ->check(cli::PositiveNumber)
        ->capture_default_str();
    app.add_option("--wind-seed", w.wind.seed, "seed of the gusts")->capture_default_str();
    app.add_option("--nav-grade", w.nav_grade,
                   "the navigation unit the flight computer reads: truth, gnss-ins (SBAS GNSS + "
                   "MEMS INS) or rtk (docs/flying.md); the truth goes to the record")
        ->check(cli::IsMember({"truth", "gnss-ins", "rtk"}))
        ->capture_default_str();
    app.add_option("--nav-seed", w.nav_seed, "seed of the navigation errors")
        ->capture_default_str();
    app.add_option("--plant-mass-scale", w.mass_scale,
                   "the plant's mass over the controller's (e.g. 1.1: 80 kg of unplanned payload)")
        ->check(cli::Range(0.7, 1.3))
        ->capture_default_str();
    app.add_option("--plant-inertia-scale", w.inertia_scale,
                   "the plant's moments of inertia over the controller's")
        ->check(cli::Range(0.5, 2.0))
        ->capture_default_str();
    app.add_option("--motor-scale", w.motor_scale,
                   "four thrust scales, motors 1..4 (each in [0.5, 1.5]; e.g. 0.95,1,1.03,0.97)")
        ->delimiter(',')
        ->expected(4);
    app.add_option("--motor-lag-ms", w.motor_lag_ms,
                   "motor time constants in ms: one for all four, or four (each in [0, 1000])")
        ->delimiter(',')
        ->expected(1, 4);
    app.add_option("--stale-from", w.stale_from_s,
                   "fault: from this mission time (s) no state reaches the flight computer ...");
    app.add_option("--stale-gap", w.stale_gap_s, "... for this long (s)")
        ->check(cli::NonNegativeNumber);
    app.add_option("--nav-jump-from", w.nav_jump_from_s,
                   "fault: from this mission time (s) the solution jumps east ...");
    app.add_option("--nav-jump-s", w.nav_jump_s, "... for this long (s) ...")
        ->check(cli::NonNegativeNumber);
    app.add_option("--nav-jump-m", w.nav_jump_m, "... by this many metres");
  }
  if ((parts & kLinkPart) != 0) {
    app.add_option("--stop-motor", w.stop_motor, "MOTOR@SECONDS: motor 1..4 stops at that time");
    app.add_option("--drop-rate", w.drop_rate, "share of messages lost (in and out)")
        ->check(cli::Range(0.0, 0.5))
        ->capture_default_str();
    app.add_option("--latency-ms", w.latency_ms, "delay added to every message")
        ->check(cli::Range(0.0, 1000.0))
        ->capture_default_str();
    app.add_option("--corrupt-rate", w.corrupt_rate, "share of DShot words with one bit flipped")
        ->check(cli::Range(0.0, 1.0))
        ->capture_default_str();
    app.add_option("--seed", w.fault_seed, "seed of the fault injection")->capture_default_str();
  }
}

bool finishWorld(WorldConfig& w, std::string& error) {
  if (!w.motor_scale.empty()) {
    for (int i = 0; i < 4; ++i) w.motors.thrust_scale(i) = w.motor_scale[i];
  }
  std::vector<double> lag = w.motor_lag_ms;
  if (lag.size() == 1) lag.assign(4, lag[0]);
  if (!lag.empty() && lag.size() != 4) {
    error = "--motor-lag-ms wants one value or four, got " + std::to_string(lag.size());
    return false;
  }
  for (std::size_t i = 0; i < lag.size(); ++i) w.motors.lag_s(static_cast<int>(i)) = lag[i] * 1e-3;
  try {
    w.motors.validate();
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return false;
  }
  if (!w.stop_motor.empty()) {
    int motor = 0;
    double at = 0;
    char rest = 0;
    if (std::sscanf(w.stop_motor.c_str(), "%d@%lf%c", &motor, &at, &rest) != 2 || motor < 1 ||
        motor > 4 || !(at >= 0)) {
      error = "--stop-motor wants MOTOR@SECONDS with MOTOR 1..4, got '" + w.stop_motor + "'";
      return false;
    }
    w.stopped_motor = motor;
    w.stop_at_s = at;
  }
  return true;
}

const char* kindName(FlightKind kind) {
  switch (kind) {
    case FlightKind::kInProcess:
      return "the in-process flight";
    case FlightKind::kLcm:
      return "the LCM flight";
    case FlightKind::kPil:
      return "the processor-in-the-loop flight";
  }
  return "?";
}

std::string unsupportedOn(const WorldConfig& w, FlightKind kind) {
  const std::string on = std::string(" on ") + kindName(kind) + ": ";
  if (kind == FlightKind::kInProcess) {
    if (w.latency_ms > 0) {
      return "--latency-ms" + on +
             "it hands each state to the flight computer at once, with no transport to delay "
             "(fly it over LCM or in the loop)";
    }
    if (w.corrupt_rate > 0) {
      return "--corrupt-rate" + on +
             "DShot words are corrupted by the ESC bridge's link (fly it over LCM or in the loop)";
    }
    if (w.plant == "linear" && sim::navErrorLevels(w.navGrade()).latency_s > 0) {
      return "--nav-grade " + w.nav_grade + on +
             "the linear plant steps whole periods, and a navigation latency needs the "
             "nonlinear plant (--plant nonlinear)";
    }
    return "";
  }
  if (w.plant != "nonlinear") {
    return "--plant " + w.plant + on + "the simulator process flies the nonlinear plant";
  }
  if (w.stale_from_s >= 0 && w.stale_gap_s > 0) {
    return "--stale-from" + on +
           "in lockstep the simulator waits for each state's answer, so states cannot stop "
           "while the plant flies on (the state source's faults are airtube-sim's "
           "--state-fault)";
  }
  return "";
}

}  // namespace airtube::world
