// Short routes flown in one process on both plants: completion, the tube, the stops in order,
// and a report whose numbers agree with the recorded trajectory.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "airtube/route/flight_plan.hpp"
#include "airtube/sim/linear_plant.hpp"
#include "airtube/sim/nonlinear_plant.hpp"
#include "flight.hpp"
#include "flight_report.hpp"

using namespace airtube;

namespace {

struct Flown {
  fly::FlightLog log;
  fly::FlightReport report;
  fly::ReportContext ctx;
};

app::FlightCore<double> g_core;
const route::RoutePlan& g_plan = g_core.plan();

Flown flyRoute(const std::string& route_name, const std::string& plant_name, double tube_radius_m,
               const std::string& profile = "default", const sim::WindConfig& wind = {},
               const route::SpeedPlanOptions& speed = {},
               const std::function<void(fly::FlightOptions&)>& tweak = {}, double mass_scale = 1.0,
               double inertia_scale = 1.0,
               double disturbance_gain = control::MpcConfig{}.disturbance_gain,
               control::TubeFrame tube_frame = control::TubeFrame::kWorld,
               const std::function<void(control::MpcConfig&)>& configure = {}) {
  const std::string file = std::string(AIRTUBE_SOURCE_DIR) + "/tools/routes/" + route_name;
  const route::LocalRoute local = route::projectRoute(route::readRouteFile(file));
  const model::VehicleParams<double> params;
  control::MpcConfig config;
  config.weights = profile == "seed" ? control::seedWeights() : control::defaultWeights();
  config.tube_radius_m = tube_radius_m;
  config.disturbance_gain = disturbance_gain;
  config.tube_frame = tube_frame;
  if (configure) configure(config);
  model::VehicleParams<double> plant_params = params;  // the vehicle as built
  plant_params.mass_kg *= mass_scale;
  plant_params.jxx_kgm2 *= inertia_scale;
  plant_params.jyy_kgm2 *= inertia_scale;
  plant_params.jzz_kgm2 *= inertia_scale;
  Flown f;
  if (tweak) tweak(f.ctx.options);
  app::CoreConfig core_config;  // the core compensates the navigation unit's latency
  core_config.nav.latency_s = sim::navErrorLevels(f.ctx.options.nav_grade).latency_s;
  g_core.configure(core_config);
  g_core.powerOnReset();
  REQUIRE(g_core.loadRoute(route::makeRouteDescription(local, file, speed), config, 2.0, params) ==
          app::RouteLoad::kOk);
  f.ctx.route_name = local.spec.name;
  f.ctx.plant = plant_name;
  f.ctx.profile = profile;
  const bool contouring = config.controller == control::ControllerKind::kContouring;
  f.ctx.tube_frame = tube_frame == control::TubeFrame::kPath || contouring ? "path" : "world";
  f.ctx.controller = contouring ? "contouring" : "tracking";
  f.ctx.time_energy_weight = config.progress.time_energy_weight;
  f.ctx.tube_radius_m = tube_radius_m;
  f.ctx.options.wind = wind;
  f.ctx.options.aero.airspeed_drag = speed.drag;
  f.ctx.options.aero.drag_area_m2 = speed.drag_area_m2;
  if (plant_name == "linear") {
    sim::LinearPlant plant(plant_params, 0.1);
    f.log = fly::runFlight(g_core, f.ctx.options, plant);
  } else {
    sim::NonlinearPlant plant(plant_params, sim::PlantConfig{});
    f.log = fly::runFlight(g_core, f.ctx.options, plant);
  }
  f.report = fly::computeReport(f.log, g_plan, f.ctx);
  return f;
}

void checkGoodFlight(const Flown& f, const std::vector<std::string>& stops) {
  const fly::FlightReport& r = f.report;
  CHECK(r.completed);
  CHECK(r.stops_reached == stops);
  CHECK(r.tube_violation_steps == 0);
  CHECK(r.max_box_deviation_m < r.box_half_width_m);
  CHECK(r.fallbacks == 0);
  CHECK_FALSE(r.entered_hold);
  CHECK(r.max_roll_deg < 30.5);
  CHECK(r.max_pitch_deg < 30.5);
  // The flight follows the plan: about its length and its duration.
  CHECK(r.distance_flown_m == Approx(r.plan_length_m).epsilon(0.02));
  CHECK(r.flight_time_s >= r.plan_duration_s - 0.1);
  CHECK(r.flight_time_s <= r.plan_duration_s + 30);
}

}  // namespace

TEST_CASE("the short route is flown inside a 10 m tube on both plants", "[flight]") {
  for (const char* plant : {"linear", "nonlinear"}) {
    INFO("plant " << plant);
    const Flown f = flyRoute("short_test.toml", plant, 10.0);
    checkGoodFlight(f, {"A", "B"});
  }
}

TEST_CASE("the two-leg route lands, dwells and takes off again, stops in order", "[flight]") {
  for (const char* plant : {"linear", "nonlinear"}) {
    INFO("plant " << plant);
    const Flown f = flyRoute("short_two_legs.toml", plant, 5.0);
    checkGoodFlight(f, {"A", "B", "C"});
    // During B's dwell the vehicle sits at B.
    const double tb = g_plan.landingTimeS(1);
    for (const auto& s : f.log.steps) {
      if (s.t_s > tb + 1 && s.t_s < tb + 4) {
        CHECK((s.x.head<2>() - Eigen::Vector2d(g_plan.stop(1).x, g_plan.stop(1).y)).norm() < 2.0);
      }
    }
  }
}

TEST_CASE("the report's numbers agree with the recorded trajectory", "[flight][report]") {
  const Flown f = flyRoute("short_test.toml", "nonlinear", 10.0);
  const fly::FlightReport& r = f.report;
  REQUIRE(f.log.steps.size() > 100);
  CHECK(r.steps == static_cast<int>(f.log.steps.size()));
  CHECK(r.flight_time_s == Approx(f.log.steps.back().t_s));
  double box = 0, roll = 0, cost = 0;
  int misses = 0;
  for (std::size_t i = 0; i + 1 < f.log.steps.size(); ++i) {
    const auto& s = f.log.steps[i];
    box = std::max(box, (s.x.head<3>() - s.ref_position_m).cwiseAbs().maxCoeff());
    roll = std::max(roll, std::fabs(s.x(6)) * 180 / M_PI);
    cost += 10.0 * s.u_n.squaredNorm() * 0.1;
    misses += s.solve_us > 1e5 ? 1 : 0;
  }
  const auto& last = f.log.steps.back();
  box = std::max(box, (last.x.head<3>() - last.ref_position_m).cwiseAbs().maxCoeff());
  CHECK(r.max_box_deviation_m == Approx(box));
  CHECK(r.max_roll_deg == Approx(std::max(roll, std::fabs(last.x(6)) * 180 / M_PI)));
  CHECK(r.input_cost == Approx(cost));
  CHECK(r.deadline_misses == misses);
  // Path distance is never more than the box deviation's 3-D diagonal, and the sag is part of
  // the box deviation.
  CHECK(r.max_path_distance_m <= std::sqrt(3.0) * r.max_box_deviation_m + 1e-9);
  CHECK(r.max_below_reference_m <= r.max_box_deviation_m + 1e-12);
  // Energy: at least hover power for the flight time (momentum theory, 4 rotors of 12.566 m^2),
  // and not much more on this gentle route.
  const double hover_w = 4 * std::pow(800 * 9.81 / 4, 1.5) / std::sqrt(2 * 1.225 * 12.566);
  const double hover_kwh = hover_w * r.flight_time_s / 3.6e6;
  CHECK(r.induced_energy_kwh > 0.98 * hover_kwh);
  CHECK(r.induced_energy_kwh < 1.15 * hover_kwh);
  // The drag's work (the plant's sum over its 1 ms sub-steps) against the recorded velocities
  // at 0.1 s (still air): 1/2 rho CdA |v|^3 a period, to a few per cent.
  double drag_j = 0;
  for (std::size_t i = 0; i + 1 < f.log.steps.size(); ++i) {
    const double v = f.log.steps[i].x.segment<3>(3).norm();
    if (f.log.steps[i].x(2) > 0) drag_j += 0.5 * 1.225 * 1.5 * v * v * v * 0.1;
  }
  CHECK(r.drag_energy_kwh == Approx(drag_j / 3.6e6).epsilon(0.03));
  CHECK(r.drag_energy_kwh > 0.05 * r.energy_kwh);
  CHECK(r.energy_kwh == Approx(r.induced_energy_kwh + r.drag_energy_kwh));
  CHECK(r.solve_us.median <= r.solve_us.p99);
  CHECK(r.solve_us.p99 <= r.solve_us.max);
  CHECK(r.iterations_max >= r.iterations_mean);
  // The path frame: lateral and vertical are the two components of the distance across the
  // path, so neither exceeds the largest distance from it; a vehicle inside its box is at most
  // the box's 3-D diagonal behind its reference along the path.
  CHECK(r.path_lateral_max_m <= r.max_path_distance_m + 1e-9);
  CHECK(r.path_vertical_max_m <= r.max_path_distance_m + 1e-9);
  CHECK(r.path_lateral_max_m > 0);
  CHECK(r.path_lateral_rms_m <= r.path_lateral_max_m);
  CHECK(r.path_vertical_rms_m <= r.path_vertical_max_m);
  CHECK(r.along_track_lag_max_m <= std::sqrt(3.0) * r.max_box_deviation_m + 1e-6);
  // Comfort, against the recorded velocities: the peak acceleration of any two airborne steps
  // in a row, and its parts no larger than it.
  double accel_peak = 0;
  for (std::size_t i = 0; i + 1 < f.log.steps.size(); ++i) {
    const auto& s0 = f.log.steps[i];
    const auto& s1 = f.log.steps[i + 1];
    if (s0.x(2) > 0.3 && s1.x(2) > 0.3) {
      accel_peak = std::max(accel_peak, (s1.x.segment<3>(3) - s0.x.segment<3>(3)).norm() / 0.1);
    }
  }
  CHECK(r.accel_peak_mps2 == Approx(accel_peak));
  CHECK(r.longitudinal_accel_peak_mps2 <= r.accel_peak_mps2 + 1e-12);
  CHECK(r.vertical_accel_peak_mps2 <= r.accel_peak_mps2 + 1e-12);
  CHECK(r.accel_rms_mps2 <= r.accel_peak_mps2);
  CHECK(r.jerk_rms_mps3 <= r.jerk_peak_mps3);
  CHECK(r.jerk_peak_mps3 > 0);
}

TEST_CASE("the run folder holds the report fields and one CSV row a step", "[flight][report]") {
  const Flown f = flyRoute("short_test.toml", "linear", 10.0);
  // In the build tree: nothing generated lands in the source tree (or outside the build).
  const std::string dir = std::string(AIRTUBE_TEST_OUTPUT_DIR) + "/flight_test_run";
  fly::writeRunFolder(dir, f.report, f.log, g_plan, f.ctx);
  std::ifstream in(dir + "/report.json");
  REQUIRE(in);
  nlohmann::json j;
  in >> j;
  for (const char* key : {"route",
                          "plant",
                          "profile",
                          "completed",
                          "steps",
                          "flight_time_s",
                          "distance_flown_m",
                          "stops_reached",
                          "max_box_deviation_m",
                          "max_path_distance_m",
                          "tube_violation_steps",
                          "max_roll_deg",
                          "max_pitch_deg",
                          "input_cost",
                          "energy_kwh",
                          "solve_us",
                          "qp_iterations",
                          "fallbacks",
                          "deadline_misses",
                          "path_frame",
                          "comfort"}) {
    CHECK(j.contains(key));
  }
  CHECK(j["path_frame"].contains("lateral_max_m"));
  CHECK(j["comfort"].contains("jerk_peak_mps3"));
  CHECK(j["solve_us"].contains("median"));
  CHECK(j["solve_us"].contains("p99"));
  CHECK(j["qp_iterations"].contains("mean"));
  CHECK(j["plant"] == "linear");
  CHECK(j["steps"].get<int>() == f.report.steps);
  std::ifstream csv(dir + "/trajectory.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  CHECK(rows == f.report.steps);
}

TEST_CASE(
    "the seed profile stays in the 50 m tube on the linear plant but rides low, into the ground",
    "[flight][seed]") {
  route::SpeedPlanOptions paper;  // the seed paper's model: no drag
  paper.drag = false;
  const Flown f = flyRoute("short_test.toml", "linear", 50.0, "seed", {}, paper);
  CHECK(f.report.drag_energy_kwh == 0);
  // The paper's R = 10 on the absolute forces makes every newton expensive: the vehicle sinks
  // toward the tube's floor instead of tracking the reference, and meets the ground at the last
  // stop sinking at 5 m/s: inside the tube, and a landing to the flight computer, but a crash
  // by the outcome rules (sim/ground_contact.hpp), and so reported.
  CHECK(f.report.tube_violation_steps == 0);
  CHECK(f.report.max_below_reference_m > 10.0);
  CHECK(f.report.crashed);
  CHECK_FALSE(f.report.completed);
  CHECK(f.report.crash_reason.find("m/s down") != std::string::npos);
  REQUIRE_FALSE(f.report.contacts.empty());
  CHECK(sim::worstContact(f.report.contacts)->down_mps > sim::kCrashDownMps);
}

TEST_CASE("a 10 m/s crosswind with 2 m/s gusts: the short route still holds the 10 m tube",
          "[flight][wind]") {
  sim::WindConfig wind;
  wind.mean_east_mps = 10;
  wind.gust_std_mps = 2;
  wind.seed = 11;
  const Flown calm = flyRoute("short_test.toml", "nonlinear", 10.0);
  const Flown windy = flyRoute("short_test.toml", "nonlinear", 10.0, "default", wind);
  checkGoodFlight(windy, {"A", "B"});
  // The wind is felt: without a disturbance model the vehicle sits off the reference.
  CHECK(windy.report.max_box_deviation_m > calm.report.max_box_deviation_m);
}

TEST_CASE(
    "a headwind the old plan could not fly: the speed plan slows and the tilt stays under "
    "30 deg",
    "[flight][drag]") {
  // 15 m/s from the east on a 50 m/s leg east: the old plan (no tilt check) asks for 36 deg.
  sim::WindConfig headwind;
  headwind.mean_east_mps = -15;
  const Flown f = flyRoute("headwind_test.toml", "nonlinear", 10.0, "default", headwind);
  checkGoodFlight(f, {"West", "East"});
  CHECK(std::max(f.report.max_roll_deg, f.report.max_pitch_deg) < 30.0);
  REQUIRE(f.report.legs.size() == 1);
  const fly::LegReport& leg = f.report.legs[0];
  CHECK(leg.plan_peak_speed_mps < 35);  // about 32.4 m/s (test_route_plan.cpp)
  CHECK(leg.flown_s == Approx(leg.planned_s).margin(10.0));
  CHECK(leg.max_tilt_deg < 30.0);
  // The rotors pay for the drag: its work is most of the energy at cruise.
  CHECK(f.report.drag_energy_kwh > 0.3 * f.report.energy_kwh);

  route::SpeedPlanOptions old_plan;  // drag on, but no tilt check in the plan
  old_plan.tilt_limit_deg = 0;
  const Flown old =
      flyRoute("headwind_test.toml", "nonlinear", 10.0, "default", headwind, old_plan);
  REQUIRE(old.report.legs.size() == 1);
  CHECK(old.report.legs[0].plan_peak_speed_mps == Approx(50));
  // It rides the attitude limit (a soft bound in the QP) while it accelerates into the wind and
  // lags its reference; the new plan keeps its margin and stays closer.
  const double old_tilt = std::max(old.report.max_roll_deg, old.report.max_pitch_deg);
  INFO("old plan: max tilt " << old_tilt << " deg, max deviation " << old.report.max_box_deviation_m
                             << " m");
  CHECK(old_tilt > 29.0);
  CHECK(leg.max_tilt_deg < 25.5);
  CHECK(old.report.max_box_deviation_m > f.report.max_box_deviation_m);
}

TEST_CASE(
    "an unforecast 20 m/s headwind: the world box is lost behind schedule, the path-frame tube "
    "is flown",
    "[flight][path_frame]") {
  // The plan asks for 50 m/s east with no wind forecast; 20 m/s from the east needs more than
  // the 30 deg the attitude limit allows, so the vehicle falls behind its timed reference.
  sim::WindConfig headwind;
  headwind.mean_east_mps = -20;
  route::SpeedPlanOptions unforecast;
  unforecast.forecast_wind_east_mps = 0;
  const double gain = control::MpcConfig{}.disturbance_gain;
  const Flown world = flyRoute("headwind_test.toml", "nonlinear", 6.0, "default", headwind,
                               unforecast, {}, 1.0, 1.0, gain, control::TubeFrame::kWorld);
  const Flown path = flyRoute("headwind_test.toml", "nonlinear", 6.0, "default", headwind,
                              unforecast, {}, 1.0, 1.0, gain, control::TubeFrame::kPath);
  INFO("world: completed " << world.report.completed << ", " << world.report.tube_violation_steps
                           << " box steps, " << world.report.fallbacks << " fallbacks");
  INFO("path: lag " << path.report.along_track_lag_max_m << " m, lateral "
                    << path.report.path_lateral_max_m << " m, vertical "
                    << path.report.path_vertical_max_m << " m");
  // The world box: once the lag passes the box's half-width the tube and the attitude limit
  // cannot both hold; the vehicle leaves the tube and does not complete the route.
  CHECK(world.report.tube_violation_steps > 100);
  CHECK(world.report.path_tube_violation_steps > 0);
  // The path's frame: far behind schedule (more than the box), never off the path.
  CHECK(path.report.completed);
  CHECK(path.report.stops_reached == std::vector<std::string>{"West", "East"});
  CHECK(path.report.along_track_lag_max_m > 2 * path.report.box_half_width_m);
  CHECK(path.report.path_tube_violation_steps == 0);
  CHECK(path.report.path_lateral_max_m < path.report.box_half_width_m);
  CHECK(path.report.path_vertical_max_m < path.report.box_half_width_m);
  CHECK(path.report.fallbacks == 0);
  CHECK(std::max(path.report.max_roll_deg, path.report.max_pitch_deg) < 30.5);
}

TEST_CASE("drag off is the seed paper's model: no drag power, no tilt check in the plan",
          "[flight][drag]") {
  route::SpeedPlanOptions paper;
  paper.drag = false;
  const Flown f = flyRoute("headwind_test.toml", "nonlinear", 50.0, "default", {}, paper);
  REQUIRE(f.report.legs.size() == 1);
  CHECK(f.report.legs[0].plan_peak_speed_mps == Approx(50));
  CHECK(f.report.drag_energy_kwh == 0);
  CHECK(f.report.energy_kwh == f.report.induced_energy_kwh);
  CHECK(g_plan.limits().drag_per_mass_1pm == 0);
}

TEST_CASE("a GNSS/INS solution, 50 ms late: the short route holds the 10 m tube on the truth",
          "[flight][nav]") {
  sim::WindConfig wind;
  wind.mean_east_mps = 10;
  wind.gust_std_mps = 2;
  wind.seed = 11;
  route::SpeedPlanOptions forecast;
  forecast.forecast_wind_east_mps = 10;
  const Flown f = flyRoute("short_test.toml", "nonlinear", 10.0, "default", wind, forecast,
                           [](fly::FlightOptions& o) { o.nav_grade = sim::NavGrade::kGnssIns; });
  checkGoodFlight(f, {"A", "B"});
  // The navigation error was there and was seen: about the grade's metre.
  CHECK(f.report.nav_grade == "gnss-ins");
  CHECK(f.report.nav_latency_s == 0.05);
  CHECK(f.report.nav_position_error_max_m > 0.3);
  CHECK(f.report.nav_position_error_max_m < 6.0);
  CHECK(f.report.nav_rejected == 0);  // ordinary errors pass the gate
}

TEST_CASE("a 40 m jump of the solution is refused for its 0.3 s, a lasting one re-synced",
          "[flight][nav]") {
  const Flown clean = flyRoute("short_test.toml", "nonlinear", 10.0);
  const Flown jump =
      flyRoute("short_test.toml", "nonlinear", 10.0, "default", {}, {}, [](fly::FlightOptions& o) {
        o.nav_jump_from_s = 60;
        o.nav_jump_s = 0.3;
        o.nav_jump_m = 40;
      });
  checkGoodFlight(jump, {"A", "B"});
  CHECK(jump.report.nav_rejected == 3);
  CHECK(jump.report.nav_resyncs == 0);
  CHECK(jump.report.max_box_deviation_m < clean.report.max_box_deviation_m + 0.5);
  // A jump that lasts 3 s: five periods are refused, then the flight computer takes the
  // solution again (it cannot tell which is right). Believing itself 40 m out of the tube it
  // flies back toward it; its QP then fails (the working set fills) and the failsafe ladder
  // lands it: the mission is lost, the vehicle is not (docs/flying.md "Navigation").
  const Flown lasting =
      flyRoute("short_test.toml", "nonlinear", 10.0, "default", {}, {}, [](fly::FlightOptions& o) {
        o.nav_jump_from_s = 60;
        o.nav_jump_s = 3;
        o.nav_jump_m = 40;
      });
  CHECK(lasting.report.nav_resyncs >= 1);
  CHECK(lasting.log.disarmed);
  CHECK(lasting.log.after_landing_max_height_m < 0.01);
}

TEST_CASE("a heavier vehicle on unequal, slower motors: the offset-free estimator absorbs it",
          "[flight][spread]") {
  // 10 % more mass and 20 % more inertia than the controller assumes, thrust scales of 0.95 to
  // 1.04 and an 80 ms lag on every motor.
  auto spread = [](fly::FlightOptions& o) {
    o.motors.thrust_scale << 0.95, 1.02, 1.04, 0.97;
    o.motors.lag_s.setConstant(0.08);
  };
  const Flown with =
      flyRoute("short_test.toml", "nonlinear", 10.0, "default", {}, {}, spread, 1.1, 1.2);
  checkGoodFlight(with, {"A", "B"});
  const Flown without =
      flyRoute("short_test.toml", "nonlinear", 10.0, "default", {}, {}, spread, 1.1, 1.2, 0.0);
  // Without the estimator the heavier vehicle rides metres low; with it, within a few metres at
  // worst (the take-off, before the estimate has converged) and on the reference in cruise.
  CHECK(with.report.max_box_deviation_m < 3.5);
  CHECK(without.report.max_box_deviation_m > with.report.max_box_deviation_m + 2.0);
  CHECK(without.report.max_below_reference_m > 4.0);
}

namespace {
/// The contouring controller at time-energy weight w (and the comfort limits' defaults).
std::function<void(control::MpcConfig&)> contouring(double w) {
  return [w](control::MpcConfig& c) {
    c.controller = control::ControllerKind::kContouring;
    c.progress.time_energy_weight = w;
  };
}
/// Trip time: from leaving the first stop to the touchdown at the last (the dwell included).
double tripTimeS(const fly::FlightReport& r) {
  double t = 0;
  for (const fly::LegReport& leg : r.legs) t += leg.flown_s;
  return t;
}
}  // namespace

TEST_CASE(
    "contouring on the bay route: the path-frame tube and every comfort limit kept, a shorter "
    "trip than tracking, and the time-energy weight trades one for the other",
    "[flight][contouring]") {
  const control::ProgressConfig progress;
  const route::ProgressLimits& lim = progress.limits;
#if defined(AIRTUBE_SANITIZED_BUILD)
  // Instrumented, the four bay-route flights take 90 s: the same code on the short two-leg
  // route (a landing, a dwell and a take-off too), without the half-way weight.
  const std::string route_file = "short_two_legs.toml";
#else
  const std::string route_file = "bay_area.toml";
#endif
  auto fly = [&](double w) {
    return flyRoute(route_file, "nonlinear", 10.0, "default", {}, {}, {}, 1.0, 1.0,
                    control::MpcConfig{}.disturbance_gain, control::TubeFrame::kWorld,
                    contouring(w));
  };
  const Flown tracking = flyRoute(route_file, "nonlinear", 10.0);
  const Flown fast = fly(1.0);
  const fly::FlightReport& r = fast.report;
  INFO("contouring: trip " << tripTimeS(r) << " s, " << r.energy_kwh << " kWh, longitudinal "
                           << r.longitudinal_accel_peak_mps2 << ", vertical "
                           << r.vertical_accel_peak_mps2 << " m/s^2, jerk " << r.jerk_peak_mps3
                           << " m/s^3; lateral " << r.path_lateral_max_m << ", vertical "
                           << r.path_vertical_max_m << " m");
  INFO("tracking: trip " << tripTimeS(tracking.report) << " s, " << tracking.report.energy_kwh
                         << " kWh, longitudinal " << tracking.report.longitudinal_accel_peak_mps2
                         << ", vertical " << tracking.report.vertical_accel_peak_mps2);
  CHECK(r.completed);
  CHECK(r.stops_reached.size() == 3);
  CHECK(r.stops_reached == tracking.report.stops_reached);
  CHECK(r.tube_frame == "path");
  CHECK(r.path_tube_violation_steps == 0);
  CHECK(r.fallbacks == 0);
  CHECK_FALSE(r.entered_hold);
  // Every comfort limit, measured on the flown trajectory (not on the reference).
  CHECK(r.longitudinal_accel_peak_mps2 <= lim.longitudinal_accel_mps2);
  CHECK(r.vertical_accel_peak_mps2 <= lim.vertical_accel_mps2);
  CHECK(r.jerk_peak_mps3 <= lim.jerk_mps3);
  CHECK(std::max(r.max_roll_deg, r.max_pitch_deg) < 30.0);
  // The corners above the stops are flown without coming to rest, inside half the tube.
  CHECK(r.path_lateral_max_m < r.box_half_width_m);
  CHECK(r.path_vertical_max_m < r.box_half_width_m);
  CHECK(r.path_vertical_max_m > 2.0);  // the blends do cut the corners
  // A shorter trip than the tracking controller's rest-to-rest plan at the same limits, which
  // its vehicle does not keep (it catches up beyond them after each speed change).
  REQUIRE(tracking.report.completed);
  CHECK(tripTimeS(r) < tripTimeS(tracking.report));
  CHECK(tracking.report.longitudinal_accel_peak_mps2 > lim.longitudinal_accel_mps2);

  // The weight: minimum energy flies slower and spends less; half-way is in between (on the bay
  // route; on the short one its 40.3 m/s is above the route's 40 m/s).
  const Flown thrifty = fly(0.0);
  INFO("w = 0: " << tripTimeS(thrifty.report) << " s, " << thrifty.report.energy_kwh << " kWh");
  std::vector<const Flown*> slower{&thrifty};
#if !defined(AIRTUBE_SANITIZED_BUILD)
  const Flown half = fly(0.5);
  INFO("w = 0.5: " << tripTimeS(half.report) << " s, " << half.report.energy_kwh << " kWh");
  CHECK(tripTimeS(r) < tripTimeS(half.report));
  CHECK(tripTimeS(half.report) < tripTimeS(thrifty.report));
  CHECK(r.energy_kwh > half.report.energy_kwh);
  CHECK(half.report.energy_kwh > thrifty.report.energy_kwh);
  slower.push_back(&half);
#endif
  for (const Flown* f : slower) {
    CHECK(f->report.completed);
    CHECK(f->report.path_tube_violation_steps == 0);
    CHECK(f->report.longitudinal_accel_peak_mps2 <= lim.longitudinal_accel_mps2);
    CHECK(f->report.vertical_accel_peak_mps2 <= lim.vertical_accel_mps2);
  }
  CHECK(tripTimeS(r) < tripTimeS(thrifty.report));
  CHECK(r.energy_kwh > thrifty.report.energy_kwh);
}
