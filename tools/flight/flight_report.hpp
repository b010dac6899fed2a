#pragma once
/// @file
/// What a flight shows: the report's numbers, computed from the recorded steps alone (so that
/// the same code serves the in-process flight and, later, flights read back from LCM logs), and
/// the files of a run folder (report.json, trajectory.csv, reference.csv).

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/route/route_plan.hpp"
#include "flight.hpp"

namespace airtube::fly {

/// What the report needs to know besides the steps.
/// The world a flight was flown in, as report.json states it (tools/world's items; over LCM as
/// the flight record holds them: each process's part, or unknown).
struct WorldSummary {
  bool plant_part_known = true, link_part_known = true;
  std::string plant = "nonlinear", inertia = "table1";
  bool drag = true;
  double drag_area_m2 = 1.5;
  double wind_east_mps = 0, wind_north_mps = 0, gust_std_mps = 0, gust_tau_s = 0;
  std::uint64_t wind_seed = 0;
  std::string nav_grade = "truth";
  std::uint64_t nav_seed = 0;
  double mass_scale = 1, inertia_scale = 1;
  std::array<double, 4> motor_scale{1, 1, 1, 1}, motor_lag_s{0, 0, 0, 0};
  double nav_jump_from_s = -1, nav_jump_s = 0, nav_jump_m = 0;
  double stale_from_s = -1, stale_gap_s = 0;
  int stop_motor = 0;
  double stop_at_s = 0, drop_rate = 0, latency_ms = 0, corrupt_rate = 0;
  std::uint64_t fault_seed = 0;
};

struct ReportContext {
  std::string route_name;
  std::string plant;                 ///< "linear" | "nonlinear"
  std::string profile;               ///< "default" | "seed"
  std::string tube_frame = "world";  ///< the controller's tube: "world" | "path"
  /// "tracking" | "contouring". A contouring flight keeps no clock of the plan's: its stops and
  /// legs are found in order, and its path points on the leg it flies.
  std::string controller = "tracking";
  double time_energy_weight = 1.0;  ///< contouring only
  double tube_radius_m = 50;
  double vehicle_width_m = 2;
  double attitude_limit_deg = 30;  ///< <= 0: none
  double period_s = app::kControlPeriodS;
  /// Ideal induced power by momentum theory, P = T^1.5 / sqrt(2 rho A) per rotor.
  double rotor_disk_area_m2 = 12.566;  ///< a 2 m rotor radius (fits the 3 m arms at 45 deg)
  double air_density_kgpm3 = 1.225;
  double input_cost_r = 10.0;  ///< the paper's R = 10 I on the absolute forces
  int iteration_cap = control::MpcConfig{}.max_iterations;  ///< the controller's cap (passes)
  bool drag_energy_known = true;  ///< false: from an LCM log (no airspeed recorded)
  FlightOptions options;
  WorldSummary world;
};

struct Stats {
  double median = 0, p99 = 0, max = 0, mean = 0;
};

/// One leg, stop to stop: the plan's time from its take-off to its landing against the flown one
/// (from leaving the ground to the touchdown; -1 when the leg was not completed), the plan's
/// highest speed and the largest tilt flown on it.
struct LegReport {
  std::string from, to;
  double planned_s = 0, flown_s = -1;
  double plan_peak_speed_mps = 0;
  double max_tilt_deg = 0;  ///< max(|roll|, |pitch|)
};

struct FlightReport {
  WorldSummary world;
  std::string route, plant, profile;
  std::string tube_frame = "world";
  std::string controller = "tracking";
  double time_energy_weight = 1.0;
  bool completed = false;
  int steps = 0;
  double flight_time_s = 0;
  double distance_flown_m = 0;
  std::vector<std::string> stops_reached;
  double max_box_deviation_m = 0;    ///< largest per-axis distance from the step's reference
  double max_path_distance_m = 0;    ///< largest distance from the planned path
  double max_below_reference_m = 0;  ///< largest sag under the reference
  int tube_violation_steps = 0;      ///< vehicle outside the box by more than 1 mm
  double max_roll_deg = 0, max_pitch_deg = 0;
  /// The deviation in the path's own frame (firmware route/path_frame.hpp): across the path,
  /// whatever the timing, over the airborne steps near a line or an arc of the plan.
  double path_lateral_max_m = 0, path_lateral_rms_m = 0;
  double path_vertical_max_m = 0, path_vertical_rms_m = 0;
  double along_track_lag_max_m =
      0;  ///< how far the vehicle was behind its reference along the path
  /// Airborne steps outside the path-frame box (|lateral| or |vertical| beyond the box's
  /// half-width by more than 1 mm): the tube of a path-frame controller.
  int path_tube_violation_steps = 0;
  /// Comfort: the vehicle's acceleration and jerk (first and second differences of its
  /// velocity, one period apart), airborne steps only.
  double accel_peak_mps2 = 0, accel_rms_mps2 = 0;
  double longitudinal_accel_peak_mps2 = 0, vertical_accel_peak_mps2 = 0;
  double jerk_peak_mps3 = 0, jerk_rms_mps3 = 0;
  double input_cost = 0;          ///< sum of u' R u Ts with the paper's R
  double energy_kwh = 0;          ///< induced + drag
  double induced_energy_kwh = 0;  ///< momentum theory, P = T^1.5 / sqrt(2 rho A) per rotor
  double drag_energy_kwh = 0;     ///< work against the airspeed drag (1/2 rho CdA |v - w|^3)
  /// False for a report from an LCM log: the record holds no airspeed (drag_energy_kwh null).
  bool drag_energy_known = true;
  std::vector<LegReport> legs;
  /// The navigation error seen (the unit's solution against the truth at its time of validity;
  /// the tube above is scored on the true state): position 3-D norm {max, rms}, velocity and
  /// roll/pitch maxima, and what the flight computer's filter refused.
  std::string nav_grade = "truth";
  double nav_latency_s = 0;
  double nav_position_error_max_m = 0, nav_position_error_rms_m = 0;
  double nav_velocity_error_max_mps = 0, nav_attitude_error_max_deg = 0;
  std::int64_t nav_rejected = 0, nav_resyncs = 0;
  Stats solve_us;
  double iterations_mean = 0;
  int iterations_max = 0;
  int fallbacks = 0;
  int deadline_misses = 0;  ///< solves longer than the control period
  bool entered_hold = false;
  double tube_radius_m = 0, box_half_width_m = 0, attitude_limit_deg = 0;
  double plan_duration_s = 0, plan_length_m = 0;
  double wall_time_s = 0, real_time_factor = 0;
  /// Set from an LCM log (airtube-report): the loop as the logger heard it.
  bool has_loop_timing = false;
  Stats latency_ms;        ///< state published -> forces answering it
  Stats period_jitter_ms;  ///< |interval between states - period|
  int late_answers = 0;    ///< states answered after more than one period, or never
  int failsafe_commands = 0;
  int log_gaps = 0;                ///< steps missing from the log
  bool has_after_landing = false;  ///< in-process flights: the plant after the disarm
  double after_landing_max_distance_m = 0, after_landing_max_height_m = 0;
  /// Set from an LCM log: the links' security and what was refused for its signature.
  bool has_link_security = false;
  bool links_signed = false;
  std::int64_t log_unsigned = 0, log_bad_signature = 0, log_wrong_sender = 0, log_replayed = 0;
  /// Per receiver (simulator, flight computer, bridge), from its last signed heartbeat: messages
  /// it dropped for their signature (-1: no heartbeat heard).
  std::int64_t sim_auth_dropped = -1, fc_auth_dropped = -1, hil_auth_dropped = -1;
  /// Set from an LCM log: (process, airtube version) from each process's heartbeats, so the
  /// report says what flew the flight, not only what read it back.
  std::vector<std::pair<std::string, std::string>> recorded_versions;
  /// Set from an LCM log: the motor the flight computer found lost (1..4; 0: none) and when.
  int motor_lost = 0;
  double motor_lost_detected_t_s = 0;
  /// Set from an LCM log of a hot standby (two flight computers): who commanded each step, from
  /// the bridge's forces (motor_forces_t.commander).
  bool has_command_selection = false;
  int steps_by_a = 0, steps_by_b = 0, steps_without_command = 0, ladder_steps = 0;
  struct CommandSwitch {
    double t_s = 0;
    char to = 'A';
    std::string reason;  ///< "missing" or "failsafe"
  };
  std::vector<CommandSwitch> command_switches;
  /// Every contact with the ground from the air, and the verdict (sim/ground_contact.hpp): a
  /// flight with a crash is never completed, whatever the flight computer believed.
  std::vector<sim::GroundContact> contacts;
  bool crashed = false;
  std::string crash_reason;  ///< of the worst contact; empty without a crash
  /// "landed" (completed, no crash), "crashed", or "not completed".
  [[nodiscard]] const char* outcome() const {
    return crashed ? "crashed" : completed ? "landed" : "not completed";
  }
  int max_rung = 0;           ///< highest failsafe rung reached (app::Rung)
  int ground_idle_steps = 0;  ///< steps at ground idle (dwell)
};

FlightReport computeReport(const FlightLog& log, const route::RoutePlan& plan,
                           const ReportContext& context);

/// Writes report.json, trajectory.csv (one row a step) and reference.csv (the plan every 0.5 s)
/// into `dir` (created if missing). Throws std::runtime_error naming the file on failure.
void writeRunFolder(const std::string& dir, const FlightReport& report, const FlightLog& log,
                    const route::RoutePlan& plan, const ReportContext& context);

/// Draws the PNG plots of a run folder with tools/plot_flight.py (Debian's python3 and
/// matplotlib). Returns false, after saying why on stderr, when that fails.
bool drawPlots(const std::string& dir, const std::string& program);

}  // namespace airtube::fly
