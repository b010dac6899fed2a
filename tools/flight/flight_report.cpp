#include "flight_report.hpp"

#include "airtube/cli/command_line.hpp"
#include "airtube/cli/data_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include "airtube/firmware/route/path_frame.hpp"
#include "airtube/firmware/units.hpp"

namespace airtube::fly {
namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(p * static_cast<double>(v.size() - 1)));
  return v[std::min(i, v.size() - 1)];
}

std::ofstream openOrThrow(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out.precision(17);  // round-trip exact doubles: runs are compared to 1e-9
  return out;
}

}  // namespace

FlightReport computeReport(const FlightLog& log, const route::RoutePlan& plan,
                           const ReportContext& ctx) {
  FlightReport r;
  r.world = ctx.world;
  r.route = ctx.route_name;
  r.plant = ctx.plant;
  r.profile = ctx.profile;
  r.tube_frame = ctx.tube_frame;
  r.controller = ctx.controller;
  r.time_energy_weight = ctx.time_energy_weight;
  // A contouring flight keeps no clock of the plan's: its stops are found in order, and its
  // path points among the primitives of the leg it flies.
  const bool by_order = ctx.controller == "contouring";
  if (log.contacts_from_plant) {
    r.contacts = log.contacts;
  } else {
    std::vector<sim::State> states;
    states.reserve(log.steps.size());
    for (const StepRecord& s : log.steps) states.push_back(s.x);
    r.contacts = sim::contactsOfSamples(states, ctx.period_s);
  }
  if (const sim::GroundContact* worst = sim::worstContact(r.contacts)) {
    r.crash_reason = worst->crashReason();
    r.crashed = !r.crash_reason.empty();
  }
  r.completed = log.completed && !r.crashed;
  r.steps = static_cast<int>(log.steps.size());
  r.tube_radius_m = ctx.tube_radius_m;
  r.box_half_width_m = ctx.tube_radius_m - ctx.vehicle_width_m / 2;
  r.attitude_limit_deg = ctx.attitude_limit_deg;
  r.plan_duration_s = plan.durationS();
  r.plan_length_m = plan.pathLengthM();
  r.wall_time_s = log.wall_time_s;
  if (log.steps.empty()) return r;
  r.flight_time_s = log.steps.back().t_s;
  r.real_time_factor = log.wall_time_s > 0 ? r.flight_time_s / log.wall_time_s : 0;

  const double induced_coeff = 1.0 / std::sqrt(2 * ctx.air_density_kgpm3 * ctx.rotor_disk_area_m2);
  std::vector<double> solve_times;
  solve_times.reserve(log.steps.size());
  long iteration_sum = 0;
  int solves = 0;
  double energy_j = 0;
  // A stop counts as reached when the vehicle is landed on it after the reference has landed
  // there (the first stop: at the start).
  std::vector<bool> reached(static_cast<std::size_t>(plan.numStops()), false);
  const std::size_t legs = plan.numStops() > 1 ? static_cast<std::size_t>(plan.numStops() - 1) : 0;
  std::vector<double> touchdown_s(legs + 1, -1), liftoff_s(legs + 1, -1);
  r.legs.resize(legs);
  for (std::size_t l = 0; l < legs; ++l) {
    r.legs[l].from = plan.stopName(static_cast<int>(l));
    r.legs[l].to = plan.stopName(static_cast<int>(l + 1));
    r.legs[l].planned_s =
        plan.landingTimeS(static_cast<int>(l + 1)) - plan.takeoffTimeS(static_cast<int>(l));
  }
  for (int p = 0; p < plan.numPrimitives(); ++p) {
    const route::Primitive& prim = plan.primitive(p);
    const auto l = static_cast<std::size_t>(prim.leg);
    if (l < legs)
      r.legs[l].plan_peak_speed_mps = std::max(r.legs[l].plan_peak_speed_mps, prim.v_peak_mps);
  }
  double lateral_sq = 0, vertical_sq = 0, accel_sq = 0, jerk_sq = 0;
  long path_steps = 0, accel_steps = 0, jerk_steps = 0;
  Eigen::Vector3d last_accel = Eigen::Vector3d::Zero();
  bool have_last_accel = false;
  for (std::size_t i = 0; i < log.steps.size(); ++i) {
    const StepRecord& s = log.steps[i];
    const Eigen::Vector3d pos = s.x.head<3>();
    const int leg_now = std::max(0, std::min(s.leg, plan.numStops() - 2));
    const double from_s = by_order ? plan.takeoffTimeS(leg_now) - 1 : s.t_s - 60;
    const double to_s = by_order ? plan.landingTimeS(leg_now + 1) + 1 : s.t_s + 60;
    // The world box: around the reference point; for a contouring flight, which has no timed
    // reference (and whose reference a serial link does not carry), around the closest point of
    // the plan's path on the leg flown.
    Eigen::Vector3d centre = s.ref_position_m;
    route::PathPoint box_on;
    if (by_order &&
        route::closestPathPoint(plan, {pos.x(), pos.y(), pos.z()}, from_s, to_s, box_on)) {
      centre = Eigen::Vector3d(box_on.position_m.x, box_on.position_m.y, box_on.position_m.z);
    }
    const double box = (pos - centre).cwiseAbs().maxCoeff();
    r.max_box_deviation_m = std::max(r.max_box_deviation_m, box);
    if (box > r.box_half_width_m + 1e-3) ++r.tube_violation_steps;
    r.max_below_reference_m = std::max(r.max_below_reference_m, centre.z() - pos.z());
    const double path = plan.distanceToPath({pos.x(), pos.y(), pos.z()}, from_s, to_s);
    r.max_path_distance_m = std::max(r.max_path_distance_m, path);
    const bool airborne = pos.z() > route::kTouchdownHeightM;
    if (airborne) {
      route::PathPoint on, ref_on;
      const double near_from_s = by_order ? from_s : s.t_s - 30;
      const double near_to_s = by_order ? to_s : s.t_s + 30;
      if (route::closestPathPoint(plan, {pos.x(), pos.y(), pos.z()}, near_from_s, near_to_s, on)) {
        const route::PathOffset o = route::offsetInFrame(on, {pos.x(), pos.y(), pos.z()});
        r.path_lateral_max_m = std::max(r.path_lateral_max_m, std::fabs(o.lateral_m));
        r.path_vertical_max_m = std::max(r.path_vertical_max_m, std::fabs(o.vertical_m));
        if (std::max(std::fabs(o.lateral_m), std::fabs(o.vertical_m)) > r.box_half_width_m + 1e-3) {
          ++r.path_tube_violation_steps;
        }
        lateral_sq += o.lateral_m * o.lateral_m;
        vertical_sq += o.vertical_m * o.vertical_m;
        ++path_steps;
        const Eigen::Vector3d& rp = s.ref_position_m;
        if (rp.allFinite() &&
            route::closestPathPoint(plan, {rp.x(), rp.y(), rp.z()}, by_order ? from_s : s.t_s - 1,
                                    by_order ? to_s : s.t_s + 1, ref_on)) {
          r.along_track_lag_max_m = std::max(r.along_track_lag_max_m, ref_on.s_m - on.s_m);
        }
      }
    }
    if (airborne && i + 1 < log.steps.size() && log.steps[i + 1].x(2) > route::kTouchdownHeightM) {
      const Eigen::Vector3d v = s.x.segment<3>(3);
      const Eigen::Vector3d a = (log.steps[i + 1].x.segment<3>(3) - v) / ctx.period_s;
      r.accel_peak_mps2 = std::max(r.accel_peak_mps2, a.norm());
      accel_sq += a.squaredNorm();
      ++accel_steps;
      if (v.norm() > 1.0) {
        r.longitudinal_accel_peak_mps2 =
            std::max(r.longitudinal_accel_peak_mps2, std::fabs(a.dot(v.normalized())));
      }
      r.vertical_accel_peak_mps2 = std::max(r.vertical_accel_peak_mps2, std::fabs(a.z()));
      if (have_last_accel) {
        const double jerk = (a - last_accel).norm() / ctx.period_s;
        r.jerk_peak_mps3 = std::max(r.jerk_peak_mps3, jerk);
        jerk_sq += jerk * jerk;
        ++jerk_steps;
      }
      last_accel = a;
      have_last_accel = true;
    } else {
      have_last_accel = false;
    }
    r.max_roll_deg = std::max(r.max_roll_deg, std::fabs(s.x(6)) * kRadToDeg);
    r.max_pitch_deg = std::max(r.max_pitch_deg, std::fabs(s.x(7)) * kRadToDeg);
    const auto leg = static_cast<std::size_t>(std::max(0, s.leg));
    if (leg < legs) {
      const double tilt = std::max(std::fabs(s.x(6)), std::fabs(s.x(7))) * kRadToDeg;
      r.legs[leg].max_tilt_deg = std::max(r.legs[leg].max_tilt_deg, tilt);
      // Lift-off from stop `leg`: the first step above the touchdown height after its take-off
      // time.
      const bool may_lift = by_order ? (leg == 0 || touchdown_s[leg] >= 0)
                                     : s.t_s >= plan.takeoffTimeS(static_cast<int>(leg));
      if (liftoff_s[leg] < 0 && may_lift && pos.z() > route::kTouchdownHeightM) {
        liftoff_s[leg] = s.t_s;
      }
    }
    if (i + 1 < log.steps.size()) {
      r.distance_flown_m += (log.steps[i + 1].x.head<3>() - pos).norm();
    }
    for (int st = 0; st < plan.numStops(); ++st) {
      const bool may_land = by_order ? (st == 0 || liftoff_s[static_cast<std::size_t>(st - 1)] >= 0)
                                     : s.t_s >= plan.landingTimeS(st) - route::kTouchdownEarlyS;
      if (!reached[static_cast<std::size_t>(st)] && may_land &&
          route::touchedDownAt(plan.stop(st), {s.x(0), s.x(1), s.x(2)}, {s.x(3), s.x(4), s.x(5)},
                               ctx.options.landing_tolerance_m, r.box_half_width_m,
                               ctx.options.landed_speed_mps)) {
        reached[static_cast<std::size_t>(st)] = true;
        touchdown_s[static_cast<std::size_t>(st)] = s.t_s;
      }
    }
    if (s.phase == static_cast<int>(app::Phase::kFlying)) r.max_rung = std::max(r.max_rung, s.rung);
    if (s.phase == static_cast<int>(app::Phase::kGroundIdle)) ++r.ground_idle_steps;
    const bool last_record = log.disarmed && i + 1 == log.steps.size();
    if (last_record) continue;  // landed: no solve, no command applied
    r.input_cost += ctx.input_cost_r * s.u_n.squaredNorm() * ctx.period_s;
    for (int m = 0; m < 4; ++m) {
      energy_j += std::pow(std::max(0.0, s.u_n(m)), 1.5) * induced_coeff * ctx.period_s;
    }
    solve_times.push_back(s.solve_us);
    iteration_sum += s.iterations;
    ++solves;
    r.iterations_max = std::max(r.iterations_max, s.iterations);
    if (s.fallback) ++r.fallbacks;
    if (s.holding) r.entered_hold = true;
    if (s.solve_us > ctx.period_s * 1e6) ++r.deadline_misses;
  }
  for (int st = 0; st < plan.numStops(); ++st) {
    if (reached[static_cast<std::size_t>(st)]) r.stops_reached.emplace_back(plan.stopName(st));
  }
  auto rms = [](double sum_sq, long n) { return n > 0 ? std::sqrt(sum_sq / n) : 0.0; };
  r.path_lateral_rms_m = rms(lateral_sq, path_steps);
  r.path_vertical_rms_m = rms(vertical_sq, path_steps);
  r.accel_rms_mps2 = rms(accel_sq, accel_steps);
  r.jerk_rms_mps3 = rms(jerk_sq, jerk_steps);
  for (std::size_t l = 0; l < legs; ++l) {
    if (liftoff_s[l] >= 0 && touchdown_s[l + 1] > liftoff_s[l]) {
      r.legs[l].flown_s = touchdown_s[l + 1] - liftoff_s[l];
    }
  }
  // The rotors pay for the drag too: its work (the plant's, on the true airspeed) up to the
  // last record. The induced part is the momentum-theory figure of the forces.
  r.induced_energy_kwh = energy_j / 3.6e6;
  r.drag_energy_known = ctx.drag_energy_known;
  r.drag_energy_kwh = r.drag_energy_known ? log.steps.back().drag_energy_j / 3.6e6 : 0;
  r.energy_kwh = r.induced_energy_kwh + r.drag_energy_kwh;
  r.solve_us.median = percentile(solve_times, 0.5);
  r.solve_us.p99 = percentile(solve_times, 0.99);
  r.solve_us.max = percentile(solve_times, 1.0);
  r.iterations_mean = solves > 0 ? double(iteration_sum) / solves : 0;
  r.nav_grade = log.nav_grade;
  r.nav_latency_s = log.nav_latency_s;
  r.nav_rejected = log.nav_rejected;
  r.nav_resyncs = log.nav_resyncs;
  double nav_sq = 0;
  for (const StepRecord& s : log.steps) {
    const double e = s.nav_error.head<3>().norm();
    nav_sq += e * e;
    r.nav_position_error_max_m = std::max(r.nav_position_error_max_m, e);
    r.nav_velocity_error_max_mps =
        std::max(r.nav_velocity_error_max_mps, s.nav_error.segment<3>(3).cwiseAbs().maxCoeff());
    r.nav_attitude_error_max_deg = std::max(
        r.nav_attitude_error_max_deg, s.nav_error.segment<2>(6).cwiseAbs().maxCoeff() * kRadToDeg);
  }
  r.nav_position_error_rms_m = std::sqrt(nav_sq / static_cast<double>(log.steps.size()));
  r.has_after_landing = log.has_after_landing;
  r.after_landing_max_distance_m = log.after_landing_max_distance_m;
  r.after_landing_max_height_m = log.after_landing_max_height_m;
  return r;
}

void writeRunFolder(const std::string& dir, const FlightReport& r, const FlightLog& log,
                    const route::RoutePlan& plan, const ReportContext& ctx) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create run folder " + dir + ": " + ec.message());
  const fs::path root(dir);

  nlohmann::ordered_json j;
  j["airtube_version"] = cli::version();  // the software that wrote it (and, in-process, flew it)
  if (!r.recorded_versions.empty()) {
    nlohmann::ordered_json flown_by = nlohmann::ordered_json::object();
    for (const auto& [process, version] : r.recorded_versions) flown_by[process] = version;
    j["flown_by"] = flown_by;  // each process of a distributed flight, from its heartbeats
  }
  j["route"] = r.route;
  j["plant"] = r.plant;
  j["profile"] = r.profile;
  j["completed"] = r.completed;
  j["outcome"] = r.outcome();
  j["crashed"] = r.crashed;
  j["crash_reason"] = r.crash_reason;
  j["crash_limits"] = {{"down_mps", sim::kCrashDownMps},
                       {"across_mps", sim::kCrashAcrossMps},
                       {"tilt_deg", sim::kCrashTiltDeg}};
  j["ground_contacts"] = nlohmann::ordered_json::array();
  for (const sim::GroundContact& c : r.contacts) {
    j["ground_contacts"].push_back({{"t_s", c.t_s},
                                    {"down_mps", c.down_mps},
                                    {"across_mps", c.across_mps},
                                    {"roll_deg", c.roll_deg},
                                    {"pitch_deg", c.pitch_deg},
                                    {"x_m", c.x_m},
                                    {"y_m", c.y_m},
                                    {"crash", c.crashed()}});
  }
  j["steps"] = r.steps;
  j["flight_time_s"] = r.flight_time_s;
  j["distance_flown_m"] = r.distance_flown_m;
  j["stops_reached"] = r.stops_reached;
  j["stops_total"] = plan.numStops();
  j["max_box_deviation_m"] = r.max_box_deviation_m;
  j["max_path_distance_m"] = r.max_path_distance_m;
  j["max_below_reference_m"] = r.max_below_reference_m;
  j["tube_violation_steps"] = r.tube_violation_steps;
  j["tube_frame"] = r.tube_frame;
  j["controller"] = r.controller;
  if (r.controller == "contouring") j["time_energy_weight"] = r.time_energy_weight;
  j["max_roll_deg"] = r.max_roll_deg;
  j["max_pitch_deg"] = r.max_pitch_deg;
  j["path_frame"] = {{"lateral_max_m", r.path_lateral_max_m},
                     {"lateral_rms_m", r.path_lateral_rms_m},
                     {"vertical_max_m", r.path_vertical_max_m},
                     {"vertical_rms_m", r.path_vertical_rms_m},
                     {"along_track_lag_max_m", r.along_track_lag_max_m},
                     {"tube_violation_steps", r.path_tube_violation_steps}};
  j["comfort"] = {{"accel_peak_mps2", r.accel_peak_mps2},
                  {"accel_rms_mps2", r.accel_rms_mps2},
                  {"longitudinal_accel_peak_mps2", r.longitudinal_accel_peak_mps2},
                  {"vertical_accel_peak_mps2", r.vertical_accel_peak_mps2},
                  {"jerk_peak_mps3", r.jerk_peak_mps3},
                  {"jerk_rms_mps3", r.jerk_rms_mps3},
                  {"tilt_peak_deg", std::max(r.max_roll_deg, r.max_pitch_deg)}};
  j["input_cost"] = r.input_cost;
  j["energy_kwh"] = r.energy_kwh;
  j["induced_energy_kwh"] = r.induced_energy_kwh;
  if (r.drag_energy_known) {
    j["drag_energy_kwh"] = r.drag_energy_kwh;
  } else {
    j["drag_energy_kwh"] = nullptr;  // an LCM record holds no airspeed: energy_kwh is induced only
  }
  const route::PlanLimits& lim = plan.limits();
  j["drag"] = {{"airspeed_drag", ctx.options.aero.airspeed_drag},
               {"drag_area_m2", ctx.options.aero.drag_area_m2},
               {"plan_drag_per_mass_1pm", lim.drag_per_mass_1pm},
               {"forecast_wind_mps", {lim.forecast_wind_east_mps, lim.forecast_wind_north_mps}},
               {"plan_tilt_limit_deg", lim.tilt_limit_deg},
               {"plan_tilt_margin_deg", lim.tilt_margin_deg}};
  nlohmann::ordered_json legs = nlohmann::ordered_json::array();
  for (const LegReport& leg : r.legs) {
    legs.push_back({{"from", leg.from},
                    {"to", leg.to},
                    {"planned_s", leg.planned_s},
                    {"flown_s", leg.flown_s},
                    {"plan_peak_speed_mps", leg.plan_peak_speed_mps},
                    {"max_tilt_deg", leg.max_tilt_deg}});
  }
  j["legs"] = legs;
  const WorldSummary& w = r.world;
  nlohmann::ordered_json world;
  if (w.plant_part_known) {
    world["plant"] = w.plant;
    world["inertia"] = w.inertia;
    world["drag"] = {{"on", w.drag}, {"area_m2", w.drag_area_m2}};
    world["wind"] = {{"east_mps", w.wind_east_mps},
                     {"north_mps", w.wind_north_mps},
                     {"gust_std_mps", w.gust_std_mps},
                     {"gust_tau_s", w.gust_tau_s},
                     {"seed", w.wind_seed}};
    world["navigation"] = {{"grade", w.nav_grade}, {"seed", w.nav_seed}};
    world["vehicle_as_built"] = {{"mass_scale", w.mass_scale},
                                 {"inertia_scale", w.inertia_scale},
                                 {"motor_scale", w.motor_scale},
                                 {"motor_lag_s", w.motor_lag_s}};
    world["nav_jump"] = {{"from_s", w.nav_jump_from_s}, {"s", w.nav_jump_s}, {"m", w.nav_jump_m}};
    world["state_gap"] = {{"from_s", w.stale_from_s}, {"s", w.stale_gap_s}};
  } else {
    world["plant"] = "not in the record";
  }
  if (w.link_part_known) {
    world["faults"] = {{"stop_motor", w.stop_motor},     {"stop_at_s", w.stop_at_s},
                       {"drop_rate", w.drop_rate},       {"latency_ms", w.latency_ms},
                       {"corrupt_rate", w.corrupt_rate}, {"seed", w.fault_seed}};
  } else {
    world["faults"] = "not in the record";
  }
  j["world"] = world;
  j["navigation"] = {{"grade", r.nav_grade},
                     {"latency_s", r.nav_latency_s},
                     {"position_error_m",
                      {{"max", r.nav_position_error_max_m}, {"rms", r.nav_position_error_rms_m}}},
                     {"velocity_error_max_mps", r.nav_velocity_error_max_mps},
                     {"attitude_error_max_deg", r.nav_attitude_error_max_deg},
                     {"rejected_by_flight_computer", r.nav_rejected},
                     {"resyncs", r.nav_resyncs}};
  j["solve_us"] = {{"median", r.solve_us.median}, {"p99", r.solve_us.p99}, {"max", r.solve_us.max}};
  j["qp_iterations"] = {
      {"mean", r.iterations_mean}, {"max", r.iterations_max}, {"cap", ctx.iteration_cap}};
  j["fallbacks"] = r.fallbacks;
  j["deadline_misses"] = r.deadline_misses;
  j["entered_hold"] = r.entered_hold;
  j["max_rung"] = app::toString(static_cast<app::Rung>(r.max_rung));
  j["ground_idle_steps"] = r.ground_idle_steps;
  if (r.has_after_landing) {
    j["after_landing"] = {{"seconds", ctx.options.after_landing_s},
                          {"max_distance_m", r.after_landing_max_distance_m},
                          {"max_height_m", r.after_landing_max_height_m}};
  }
  j["tube_radius_m"] = r.tube_radius_m;
  j["box_half_width_m"] = r.box_half_width_m;
  j["attitude_limit_deg"] = r.attitude_limit_deg;
  j["plan_duration_s"] = r.plan_duration_s;
  j["plan_length_m"] = r.plan_length_m;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.real_time_factor;
  j["rotor_disk_area_m2"] = ctx.rotor_disk_area_m2;
  if (r.has_loop_timing) {
    auto stats = [](const Stats& st) {
      return nlohmann::ordered_json{{"median", st.median}, {"p99", st.p99}, {"max", st.max}};
    };
    j["loop_timing"] = {{"latency_ms", stats(r.latency_ms)},
                        {"period_jitter_ms", stats(r.period_jitter_ms)},
                        {"late_answers", r.late_answers},
                        {"failsafe_commands", r.failsafe_commands},
                        {"log_missing_steps", r.log_gaps}};
  }
  if (r.has_link_security) {
    j["link_security"] = {
        {"mode", r.links_signed ? "signed" : "INSECURE (unsigned links)"},
        {"log_refused",
         {{"unsigned", r.log_unsigned},
          {"bad_signature", r.log_bad_signature},
          {"wrong_sender", r.log_wrong_sender},
          {"replayed", r.log_replayed}}},
        {"receivers_dropped",
         {{"sim", r.sim_auth_dropped}, {"fc", r.fc_auth_dropped}, {"hil", r.hil_auth_dropped}}}};
  }
  if (r.motor_lost > 0) {
    nlohmann::ordered_json loss = {{"motor", r.motor_lost},
                                   {"detected_at_s", r.motor_lost_detected_t_s}};
    if (ctx.world.link_part_known && ctx.world.stop_motor == r.motor_lost) {
      // The bridge stops the motor from the first step at or after the time asked for.
      const double stopped_s = std::ceil(ctx.world.stop_at_s / ctx.period_s - 1e-9) * ctx.period_s;
      loss["stop_asked_at_s"] = ctx.world.stop_at_s;
      loss["stopped_at_s"] = stopped_s;
      loss["detection_s"] = r.motor_lost_detected_t_s - stopped_s;
    }
    j["motor_loss"] = loss;
  }
  if (r.has_command_selection) {
    nlohmann::ordered_json switches = nlohmann::ordered_json::array();
    for (const auto& sw : r.command_switches) {
      switches.push_back({{"t_s", sw.t_s}, {"to", std::string(1, sw.to)}, {"reason", sw.reason}});
    }
    j["command_selection"] = {{"steps_by_a", r.steps_by_a},
                              {"steps_by_b", r.steps_by_b},
                              {"steps_without_command", r.steps_without_command},
                              {"ladder_steps", r.ladder_steps},
                              {"switches", switches}};
  }
  j["landing_tolerance_m"] = ctx.options.landing_tolerance_m;
  nlohmann::ordered_json stops = nlohmann::ordered_json::array();
  for (int i = 0; i < plan.numStops(); ++i) {
    stops.push_back({{"name", plan.stopName(i)},
                     {"x_m", plan.stop(i).x},
                     {"y_m", plan.stop(i).y},
                     {"landing_time_s", plan.landingTimeS(i)}});
  }
  j["stops"] = stops;
  {
    std::ofstream out = openOrThrow(root / "report.json");
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + (root / "report.json").string());
  }
  {
    std::ofstream out = openOrThrow(root / "trajectory.csv");
    out << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad,p_radps,q_radps,"
           "r_radps,ref_x_m,ref_y_m,ref_z_m,ref_vx_mps,ref_vy_mps,ref_vz_mps,u1_n,u2_n,u3_n,u4_n,"
           "solve_us,iterations,status,fallback,holding,leg,active_state_bounds,rung,phase\n";
    for (const StepRecord& s : log.steps) {
      out << s.t_s;
      for (int i = 0; i < 12; ++i) out << ',' << s.x(i);
      for (int i = 0; i < 3; ++i) out << ',' << s.ref_position_m(i);
      for (int i = 0; i < 3; ++i) out << ',' << s.ref_velocity_mps(i);
      for (int i = 0; i < 4; ++i) out << ',' << s.u_n(i);
      out << ',' << s.solve_us << ',' << s.iterations << ',' << s.status << ','
          << (s.fallback ? 1 : 0) << ',' << (s.holding ? 1 : 0) << ',' << s.leg << ','
          << s.active_state_bounds << ',' << s.rung << ',' << s.phase << '\n';
    }
    if (!out) throw std::runtime_error("cannot write " + (root / "trajectory.csv").string());
  }
  {
    std::ofstream out = openOrThrow(root / "reference.csv");
    out << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,leg\n";
    for (double t = 0; t <= plan.durationS() + 0.25; t += 0.5) {
      const route::ReferenceSample s = plan.sample(t);
      out << t << ',' << s.position_m.x << ',' << s.position_m.y << ',' << s.position_m.z << ','
          << s.velocity_mps.x << ',' << s.velocity_mps.y << ',' << s.velocity_mps.z << ',' << s.leg
          << '\n';
    }
    if (!out) throw std::runtime_error("cannot write " + (root / "reference.csv").string());
  }
}

bool drawPlots(const std::string& dir, const std::string& program) {
  auto quote = [](const std::string& s) {
    std::string out = "'";
    for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  };
  const std::string cmd =
      "/usr/bin/python3 " + quote(cli::dataFile("plot_flight.py")) + " " + quote(dir);
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << program << ": plotting failed (the data in " << dir
              << " is complete); command: " << cmd << "\n";
    return false;
  }
  return true;
}

}  // namespace airtube::fly
