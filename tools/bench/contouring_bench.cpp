// airtube-bench-contouring: times the controller's whole control step, the contouring one (the
// progress decision and the vehicle's QP) beside the tracking one, on a route flown with the
// linear model as the plant. A step's time is its minimum over the rounds (one flight each,
// one after the other); the table prints the median, p99 and worst step and the worst as a
// share of the 100 ms period.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/cli/data_files.hpp"
#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/route/controller_cli.hpp"
#include "airtube/route/flight_plan.hpp"
#include "airtube/route/speed_plan_cli.hpp"

namespace {

using namespace airtube;
constexpr double kTs = 0.1;

struct Result {
  std::string controller;
  int steps = 0, rounds = 0, not_optimal = 0;
  double median_us = 0, p99_us = 0, max_us = 0, flight_s = 0;
  double vehicle_passes_mean = 0, progress_passes_mean = 0;
  int progress_passes_max = 0;
  bool completed = false;
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size() - 1) + 0.5))];
}

control::MpcController<double> g_controller;  // static: about 200 KB

/// One flight: every step's time (us) into `times` (its minimum with what is there).
bool fly(const route::RoutePlan& plan, const control::MpcConfig& config, std::vector<double>& times,
         Result& r) {
  const model::VehicleParams<double> params;
  if (g_controller.setup(params, config) != control::SetupError::kOk ||
      g_controller.prepareRoute(plan) != control::SetupError::kOk) {
    return false;
  }
  const auto lin = model::discretize(model::continuousLinearModel(params), kTs,
                                     model::Discretization::kForwardEuler);
  g_controller.restartProgress(0);
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  x(0) = plan.stop(0).x;
  x(1) = plan.stop(0).y;
  const bool contouring = g_controller.contouring();
  const int max_steps = static_cast<int>(plan.durationS() * (contouring ? 2.0 : 1.0) / kTs);
  const int last = plan.numStops() - 1;
  double dwell_until_s = -1;
  int next_stop = 1;
  long vehicle_passes = 0, progress_passes = 0;
  std::size_t step = 0;
  for (int k = 0; k < max_steps; ++k) {
    const double t = k * kTs;
    if (contouring && dwell_until_s > t) continue;  // on the ground at a stop (the core's idle)
    if (contouring && next_stop <= last && g_controller.arrivingAt(next_stop) && x(2) < 0.3) {
      if (next_stop == last) {
        r.completed = true;
        break;
      }
      dwell_until_s = t + plan.limits().dwell_s;
      g_controller.scheduleDeparture(next_stop, dwell_until_s);
      g_controller.reset();  // the core's cold start after the spool-up
      ++next_stop;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const control::ControlOutput out = g_controller.step(x, t, plan);
    const auto t1 = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    if (step >= times.size()) times.push_back(us);
    times[step] = std::min(times[step], us);
    ++step;
    if (out.status != solver::SolveStatus::kOptimal) ++r.not_optimal;
    vehicle_passes += out.iterations;
    progress_passes += out.progress_iterations;
    r.progress_passes_max = std::max(r.progress_passes_max, out.progress_iterations);
    x = lin.a * x + lin.b * out.motor_force_n + lin.c;
    r.flight_s = t;
  }
  if (!contouring) r.completed = true;  // the plan's clock ends the flight
  r.steps = static_cast<int>(step);
  r.vehicle_passes_mean = step > 0 ? double(vehicle_passes) / double(step) : 0;
  r.progress_passes_mean = step > 0 ? double(progress_passes) / double(step) : 0;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-bench-contouring: the controller's whole control step (the progress decision and "
      "the vehicle's QP) on a route, contouring beside tracking, linear model as the plant; "
      "median, p99 and worst step against the 100 ms period"};
  std::string route_file = airtube::cli::dataFile("routes/short_test.toml");
  app.add_option("--route", route_file, "route file (TOML)")
      ->check(airtube::cli::ExistingFile)
      ->capture_default_str();
  int rounds = 3;
  app.add_option("--rounds", rounds, "flights of each controller; a step's time is its minimum")
      ->check(airtube::cli::Range(1, 100))
      ->capture_default_str();
  double tube_radius_m = 10;
  app.add_option("--tube-radius", tube_radius_m, "m")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  route::ControllerCli controller_options;
  app.add_option("--time-energy-weight", controller_options.time_energy_weight,
                 "contouring: 0 = minimum energy, 1 = minimum time")
      ->check(airtube::cli::Range(0.0, 1.0))
      ->capture_default_str();
  std::string json_file;
  app.add_option("--json", json_file, "also write the results as JSON");
  route::SpeedPlanCli speed_options;
  route::addSpeedPlanOptions(app, speed_options);
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;

  static route::RoutePlan plan;
  route::RouteDescription description;
  const route::SpeedPlanOptions speed = route::toSpeedPlan(speed_options, 30.0);
  try {
    route::LocalRoute local;
    description = route::loadRouteDescription(route_file, local, speed);
  } catch (const route::RouteError& e) {
    std::cerr << "airtube-bench-contouring: " << e.what() << "\n";
    return 2;
  }
  if (plan.build(description) != route::PlanError::kOk) {
    std::cerr << "airtube-bench-contouring: " << route_file << ": the plan does not build\n";
    return 2;
  }
  std::vector<Result> results;
  for (const char* name : {"tracking", "contouring"}) {
    control::MpcConfig config;
    config.tube_radius_m = tube_radius_m;
    controller_options.controller = name;
    route::applyControllerOptions(controller_options, speed.drag_area_m2, speed.air_density_kgpm3,
                                  config);
    Result r;
    r.controller = name;
    std::vector<double> times;
    for (int round = 0; round < rounds; ++round) {
      std::fprintf(stderr, "airtube-bench-contouring: %s, round %d of %d\n", name, round + 1,
                   rounds);
      Result one;
      if (!fly(plan, config, times, one)) {
        std::cerr << "airtube-bench-contouring: the " << name << " controller does not set up\n";
        return 2;
      }
      one.rounds = round + 1;
      r = one;
      r.controller = name;
    }
    times.resize(static_cast<std::size_t>(r.steps));
    r.median_us = percentile(times, 0.5);
    r.p99_us = percentile(times, 0.99);
    r.max_us = percentile(times, 1.0);
    results.push_back(r);
  }
  std::printf(
      "controller  steps  median_us  p99_us  max_us  max/period  vehicle QP direction passes "
      "(mean)  progress QP direction passes (mean / max)  not optimal  completed\n");
  for (const Result& r : results) {
    std::printf("%-10s %6d %10.1f %7.1f %7.1f %10.5f %34.2f %36.2f / %-4d %11d  %s\n",
                r.controller.c_str(), r.steps, r.median_us, r.p99_us, r.max_us,
                r.max_us * 1e-6 / kTs, r.vehicle_passes_mean, r.progress_passes_mean,
                r.progress_passes_max, r.not_optimal, r.completed ? "yes" : "NO");
  }
  if (!json_file.empty()) {
    std::ofstream out(json_file);
    out << "{\"route\": \"" << route_file << "\", \"period_s\": " << kTs << ", \"results\": [";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      out << (i ? ", " : "") << "{\"controller\": \"" << r.controller
          << "\", \"steps\": " << r.steps << ", \"rounds\": " << r.rounds
          << ", \"median_us\": " << r.median_us << ", \"p99_us\": " << r.p99_us
          << ", \"max_us\": " << r.max_us << ", \"max_over_period\": " << r.max_us * 1e-6 / kTs
          << ", \"vehicle_passes_mean\": " << r.vehicle_passes_mean
          << ", \"progress_passes_mean\": " << r.progress_passes_mean
          << ", \"progress_passes_max\": " << r.progress_passes_max
          << ", \"not_optimal\": " << r.not_optimal
          << ", \"completed\": " << (r.completed ? "true" : "false") << "}";
    }
    out << "]}\n";
    if (!out) {
      std::cerr << "airtube-bench-contouring: cannot write " << json_file << "\n";
      return 3;
    }
  }
  return 0;
}
