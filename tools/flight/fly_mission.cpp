#include "fly_mission.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/route/tube_frame_cli.hpp"
#include "airtube/sim/linear_plant.hpp"
#include "airtube/sim/nonlinear_plant.hpp"
#include "flight.hpp"
#include "flight_report.hpp"

namespace airtube::fly {
namespace {

// The flight computer's core in static storage, as the firmware holds it: the double core, and
// the float one of the single-precision images (--float).
app::FlightCore<double> g_core;
app::FlightCore<float> g_core_float;

void printProgress(const StepRecord& s, double plan_duration_s, const route::RoutePlan& plan,
                   double distance_m, double wall_s, bool tty) {
  const double share = std::min(1.0, s.t_s / plan_duration_s);
  const int width = 30;
  const int filled = static_cast<int>(share * width);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  const int leg = std::max(0, std::min(s.leg, plan.numStops() - 2));
  std::fprintf(stderr, "%s[%s] %3.0f%%  leg %d/%d %s -> %s  %6.1f km  t %6.0f s  x%.0f real time%s",
               tty ? "\r" : "", bar.c_str(), 100 * share, leg + 1, plan.numStops() - 1,
               plan.stopName(leg), plan.stopName(leg + 1), distance_m / 1000, s.t_s,
               wall_s > 0 ? s.t_s / wall_s : 0.0, tty ? "   " : "\n");
  std::fflush(stderr);
}

}  // namespace

int flyInProcess(mission::MissionConfig mission, world::WorldConfig world,
                 const InProcessOptions& in) {
  ReportContext ctx;
  ctx.rotor_disk_area_m2 = in.rotor_disk_area_m2;
  ctx.options.esc_chain = in.esc_chain;
  ctx.options.after_landing_s = in.after_landing_s;
  std::string out_dir = in.out_dir;
  const bool no_plots = in.no_plots, quiet = in.quiet, use_float = in.use_float;
  const double nav_latency_ms = in.nav_latency_ms, tube_weight = in.tube_weight;
  const double disturbance_gain = in.disturbance_gain;
  const std::string& profile = mission.profile;
  std::string tube_frame = mission.tube_frame;
  ctx.options.landing_tolerance_m = mission.landing_tolerance_m;
  std::string world_error;
  if (!world::finishWorld(world, world_error)) {
    std::cerr << "airtube-fly: " << world_error << "\n";
    return 2;
  }
  world_error = world::unsupportedOn(world, world::FlightKind::kInProcess);
  if (!world_error.empty()) {
    std::cerr << "airtube-fly: " << world_error << "\n";
    return 2;
  }
  const std::string& plant_name = world.plant;
  ctx.options.wind = world.wind;
  ctx.options.nav_grade = world.navGrade();
  ctx.options.nav_seed = world.nav_seed;
  ctx.options.motors = world.motors;
  ctx.options.stale_from_s = world.stale_from_s;
  ctx.options.stale_gap_s = world.stale_gap_s;
  ctx.options.nav_jump_from_s = world.nav_jump_from_s;
  ctx.options.nav_jump_s = world.nav_jump_s;
  ctx.options.nav_jump_m = world.nav_jump_m;
  ctx.options.stopped_motor = world.stopped_motor;
  ctx.options.stop_at_s = world.stop_at_s;
  ctx.options.drop_rate = world.drop_rate;
  ctx.options.fault_seed = world.fault_seed;
  WorldSummary& w = ctx.world;
  w.plant = world.plant;
  w.inertia = world.inertia;
  w.wind_east_mps = world.wind.mean_east_mps;
  w.wind_north_mps = world.wind.mean_north_mps;
  w.gust_std_mps = world.wind.gust_std_mps;
  w.gust_tau_s = world.wind.gust_tau_s;
  w.wind_seed = world.wind.seed;
  w.nav_grade = world.nav_grade;
  w.nav_seed = world.nav_seed;
  w.mass_scale = world.mass_scale;
  w.inertia_scale = world.inertia_scale;
  for (int i = 0; i < 4; ++i) {
    w.motor_scale[static_cast<std::size_t>(i)] = world.motors.thrust_scale(i);
    w.motor_lag_s[static_cast<std::size_t>(i)] = world.motors.lag_s(i);
  }
  w.nav_jump_from_s = world.nav_jump_from_s;
  w.nav_jump_s = world.nav_jump_s;
  w.nav_jump_m = world.nav_jump_m;
  w.stale_from_s = world.stale_from_s;
  w.stale_gap_s = world.stale_gap_s;
  w.stop_motor = world.stopped_motor;
  w.stop_at_s = world.stop_at_s;
  w.drop_rate = world.drop_rate;
  w.latency_ms = world.latency_ms;
  w.corrupt_rate = world.corrupt_rate;
  w.fault_seed = world.fault_seed;
  {
    app::CoreConfig core_config;
    core_config.nav.latency_s = nav_latency_ms >= 0
                                    ? nav_latency_ms * 1e-3
                                    : sim::navErrorLevels(ctx.options.nav_grade).latency_s;
    g_core.configure(core_config);
    g_core_float.configure(core_config);
  }
  const route::SpeedPlanOptions speed = mission::speedPlan(mission);
  ctx.options.aero.airspeed_drag = speed.drag;
  ctx.options.aero.drag_area_m2 = speed.drag_area_m2;
  ctx.options.aero.air_density_kgpm3 = speed.air_density_kgpm3;
  ctx.world.drag = speed.drag;
  ctx.world.drag_area_m2 = speed.drag_area_m2;

  route::LocalRoute local;
  route::RouteDescription description;
  std::string route_error;
  if (!mission::loadMission(mission, local, description, route_error)) {
    std::cerr << "airtube-fly: " << route_error << "\n";
    return 2;
  }
  const auto params = model::VehicleParams<double>::withInertia(
      world.inertia == "table1" ? model::InertiaSet::kTable1
                                : model::InertiaSet::kMotorPointMasses);
  // The plant's vehicle: the controller's, with the spread asked for.
  model::VehicleParams<double> plant_params = params;
  plant_params.mass_kg *= world.mass_scale;
  plant_params.jxx_kgm2 *= world.inertia_scale;
  plant_params.jyy_kgm2 *= world.inertia_scale;
  plant_params.jzz_kgm2 *= world.inertia_scale;
  control::MpcConfig config = mission::controllerConfig(mission);
  config.disturbance_gain = disturbance_gain;
  if (config.controller == control::ControllerKind::kContouring) tube_frame = "path";
  if (!std::isnan(tube_weight)) config.weights.tube_weight_per_m = tube_weight;
  const app::RouteLoad load =
      use_float
          ? g_core_float.loadRoute(description, config, ctx.options.landing_tolerance_m, params)
          : g_core.loadRoute(description, config, ctx.options.landing_tolerance_m, params);
  if (load != app::RouteLoad::kOk) {
    const route::PlanError plan_error = use_float ? g_core_float.planError() : g_core.planError();
    const control::SetupError setup_error =
        use_float ? g_core_float.setupError() : g_core.setupError();
    std::cerr << "airtube-fly: " << mission.route_file << ": " << app::toString(load) << ": "
              << (load == app::RouteLoad::kPlanError ? route::toString(plan_error)
                                                     : control::toString(setup_error))
              << " (tube radius " << config.tube_radius_m << " m)\n";
    return 2;
  }
  const route::RoutePlan& g_plan = use_float ? g_core_float.plan() : g_core.plan();
  std::unique_ptr<sim::Plant> plant;
  if (plant_name == "linear") {
    plant = std::make_unique<sim::LinearPlant>(plant_params, ctx.options.period_s);
  } else {
    plant = std::make_unique<sim::NonlinearPlant>(plant_params, sim::PlantConfig{});
  }
  if (out_dir.empty()) out_dir = "runs/" + local.spec.name + "-" + plant_name + "-" + profile;

  ctx.route_name = local.spec.name;
  ctx.plant = plant_name;
  ctx.profile = profile;
  ctx.tube_frame = tube_frame;
  ctx.controller = mission.controller.controller;
  ctx.time_energy_weight = mission.controller.time_energy_weight;
  ctx.tube_radius_m = config.tube_radius_m;
  ctx.vehicle_width_m = params.vehicle_width_m;
  ctx.attitude_limit_deg = mission.attitude_limit_deg;
  ctx.iteration_cap = config.max_iterations;
  if (!quiet) {
    std::fprintf(stderr,
                 "airtube-fly: %s, %d stops, %.1f km of path, plan %.0f s; %s plant, %s profile, "
                 "tube %.1f m, attitude limit %.0f deg, %s controller\n",
                 local.spec.name.c_str(), g_plan.numStops(), g_plan.pathLengthM() / 1000,
                 g_plan.durationS(), plant_name.c_str(), profile.c_str(), config.tube_radius_m,
                 mission.attitude_limit_deg, mission.controller.controller.c_str());
  }
  const bool tty = isatty(STDERR_FILENO) != 0;
  double distance_m = 0;
  Eigen::Vector3d last_pos(g_plan.stop(0).x, g_plan.stop(0).y, 0);
  const auto wall_start = std::chrono::steady_clock::now();
  ProgressFn progress;
  if (!quiet) {
    progress = [&](const StepRecord& s, double duration_s) {
      distance_m += (s.x.head<3>() - last_pos).norm();
      last_pos = s.x.head<3>();
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      printProgress(s, duration_s, g_plan, distance_m, wall, tty);
    };
  }
  FlightLog log;
  try {
    log = use_float ? runFlight(g_core_float, ctx.options, *plant, progress)
                    : runFlight(g_core, ctx.options, *plant, progress);
  } catch (const std::invalid_argument& e) {
    std::cerr << "\nairtube-fly: the plant rejected a value: " << e.what() << "\n";
    return 3;
  }
  if (!quiet && tty) std::fprintf(stderr, "\n");
  const FlightReport report = computeReport(log, g_plan, ctx);
  try {
    writeRunFolder(out_dir, report, log, g_plan, ctx);
  } catch (const std::exception& e) {
    std::cerr << "airtube-fly: " << e.what() << "\n";
    return 3;
  }
  std::printf(
      "%s: %s after %.0f s (%d steps, %.1f km flown); max box deviation %.2f m (box %.1f m), "
      "%d tube-violation steps (%d in the path frame, %s tube), max roll %.1f / pitch %.1f deg, "
      "energy %.1f kWh, solve median "
      "%.0f us / max %.0f us (%d iterations at most), %d fallbacks, highest rung %s; after the "
      "disarm %.2f m moved, %.2f m high at most; wall %.1f s\n",
      out_dir.c_str(),
      report.crashed ? ("CRASHED: " + report.crash_reason).c_str()
                     : (report.completed ? "landed" : "NOT COMPLETED"),
      report.flight_time_s, report.steps, report.distance_flown_m / 1000,
      report.max_box_deviation_m, report.box_half_width_m, report.tube_violation_steps,
      report.path_tube_violation_steps, report.tube_frame.c_str(), report.max_roll_deg,
      report.max_pitch_deg, report.energy_kwh, report.solve_us.median, report.solve_us.max,
      report.iterations_max, report.fallbacks,
      app::toString(static_cast<app::Rung>(report.max_rung)), report.after_landing_max_distance_m,
      report.after_landing_max_height_m, report.wall_time_s);
  std::fflush(stdout);
  if (!no_plots && !drawPlots(out_dir, "airtube-fly")) return 4;
  return report.crashed ? 5 : 0;
}

}  // namespace airtube::fly
