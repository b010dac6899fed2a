#include "airtube/mission/mission_config.hpp"

#include "airtube/firmware/link/serial_frame.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "airtube/route/local_route.hpp"
#include "airtube/route/route_spec.hpp"
#include "airtube/route/tube_frame_cli.hpp"

namespace airtube::mission {

namespace {
constexpr int kRouteTextCapacity = airtube::mission_t::ROUTE_TEXT_CAPACITY;
static_assert(sizeof(airtube::mission_t{}.route_text) == kRouteTextCapacity,
              "mission_t.lcm: ROUTE_TEXT_CAPACITY is route_text's size");

bool inRange(double value, double low, double high) {
  return value >= low && value <= high;
}
}  // namespace

void addMissionOptions(cli::CommandLine& app, MissionConfig& m, MissionOptions which) {
  app.add_option("--route", m.route_file, "route file (TOML)")
      ->check(cli::ExistingFile)
      ->capture_default_str();
  app.add_option("--profile", m.profile, "the MPC weights: default or seed")
      ->check(cli::IsMember({"default", "seed"}))
      ->capture_default_str();
  app.add_option("--tube-radius", m.tube_radius_m, "tube radius in m (default: the route file's)")
      ->check(cli::PositiveNumber);
  route::addTubeFrameOption(app, m.tube_frame, "the tube flown");
  if (which == MissionOptions::kAll) {
    route::addControllerOptions(app, m.controller);
  } else {
    route::addControllerChoice(app, m.controller.controller,
                               "tracking or contouring (the board's default progress settings: "
                               "minimum time, its comfort limits; the tube in the path's frame)");
  }
  app.add_option("--attitude-limit-deg", m.attitude_limit_deg,
                 "|roll|, |pitch| limit in degrees; 0 turns it off")
      ->check(cli::Range(0.0, 89.0))
      ->capture_default_str();
  app.add_option("--landing-tolerance", m.landing_tolerance_m,
                 "landed when within this many metres of the stop")
      ->check(cli::PositiveNumber)
      ->capture_default_str();
  route::addSpeedPlanOptions(app, m.speed);
}

std::vector<std::string> overrideWithGiven(const cli::CommandLine& app, const MissionConfig& typed,
                                           MissionConfig& base) {
  std::vector<std::string> taken;
  auto take = [&](const char* name, auto& field, const auto& value) {
    if (!app.given(name)) return;
    field = value;
    taken.emplace_back(name);
  };
  take("--route", base.route_file, typed.route_file);
  if (app.given("--route")) base.route_text.clear();
  take("--profile", base.profile, typed.profile);
  take("--tube-radius", base.tube_radius_m, typed.tube_radius_m);
  take("--tube-frame", base.tube_frame, typed.tube_frame);
  take("--controller", base.controller.controller, typed.controller.controller);
  take("--time-energy-weight", base.controller.time_energy_weight,
       typed.controller.time_energy_weight);
  take("--jerk-limit", base.controller.jerk_limit_mps3, typed.controller.jerk_limit_mps3);
  take("--attitude-limit-deg", base.attitude_limit_deg, typed.attitude_limit_deg);
  take("--landing-tolerance", base.landing_tolerance_m, typed.landing_tolerance_m);
  take("--drag", base.speed.drag, typed.speed.drag);
  take("--drag-area", base.speed.speed.drag_area_m2, typed.speed.speed.drag_area_m2);
  take("--forecast-wind-east", base.speed.speed.forecast_wind_east_mps,
       typed.speed.speed.forecast_wind_east_mps);
  take("--forecast-wind-north", base.speed.speed.forecast_wind_north_mps,
       typed.speed.speed.forecast_wind_north_mps);
  take("--tilt-margin-deg", base.speed.speed.tilt_margin_deg, typed.speed.speed.tilt_margin_deg);
  take("--no-tilt-check", base.speed.no_tilt_check, typed.speed.no_tilt_check);
  return taken;
}

void readRouteText(MissionConfig& m) {
  std::ifstream in(m.route_file, std::ios::binary);
  if (!in) throw route::RouteError(m.route_file + ": cannot open the route file");
  std::ostringstream text;
  text << in.rdbuf();
  m.route_text = text.str();
}

route::SpeedPlanOptions speedPlan(const MissionConfig& m) {
  return route::toSpeedPlan(m.speed, m.attitude_limit_deg);
}

namespace {
route::LocalRoute projectMission(MissionConfig& m) {
  route::LocalRoute local = route::projectRoute(route::parseRoute(m.route_text, m.route_file));
  if (std::isnan(m.tube_radius_m)) m.tube_radius_m = local.spec.tube_radius_m;
  return local;
}
}  // namespace

route::LocalRoute planMission(MissionConfig& m, route::RoutePlan& plan) {
  route::LocalRoute local = projectMission(m);
  route::buildPlan(local, m.route_file, plan, speedPlan(m));
  return local;
}

route::RouteDescription describeMission(MissionConfig& m, route::LocalRoute& local) {
  local = projectMission(m);
  return route::makeRouteDescription(local, m.route_file, speedPlan(m));
}

bool loadMission(MissionConfig& m, route::LocalRoute& local, route::RouteDescription& out,
                 std::string& error) {
  try {
    readRouteText(m);
    out = describeMission(m, local);
  } catch (const route::RouteError& e) {
    error = e.what();
    return false;
  }
  return true;
}

control::MpcConfig controllerConfig(const MissionConfig& m) {
  const route::SpeedPlanOptions speed = speedPlan(m);
  control::MpcConfig config;
  config.weights = m.profile == "seed" ? control::seedWeights() : control::defaultWeights();
  config.tube_radius_m = m.tube_radius_m;
  config.attitude_limit_deg = m.attitude_limit_deg;
  config.tube_frame = route::tubeFrameFromName(m.tube_frame);
  route::applyControllerOptions(m.controller, speed.drag_area_m2, speed.air_density_kgpm3, config);
  return config;
}

bool toRecord(const MissionConfig& m, airtube::mission_t& out, std::string& error) {
  if (m.route_text.empty() || m.route_text.size() > static_cast<std::size_t>(kRouteTextCapacity)) {
    error = m.route_file + ": the route file has " + std::to_string(m.route_text.size()) +
            " bytes; the flight record's copy holds 1 to " + std::to_string(kRouteTextCapacity);
    return false;
  }
  out = airtube::mission_t{};
  out.profile = m.profile == "seed" ? 1 : 0;
  out.tube_frame = m.tube_frame == "path" ? 1 : 0;
  out.controller = m.controller.controller == "contouring" ? 1 : 0;
  out.tube_radius_m = m.tube_radius_m;
  out.attitude_limit_deg = m.attitude_limit_deg;
  out.landing_tolerance_m = m.landing_tolerance_m;
  out.time_energy_weight = m.controller.time_energy_weight;
  out.jerk_limit_mps3 = m.controller.jerk_limit_mps3;
  out.drag = m.speed.drag == "on" ? 1 : 0;
  out.drag_area_m2 = m.speed.speed.drag_area_m2;
  out.tilt_check = m.speed.no_tilt_check ? 0 : 1;
  out.tilt_margin_deg = m.speed.speed.tilt_margin_deg;
  const auto& east = m.speed.speed.forecast_wind_east_mps;
  const auto& north = m.speed.speed.forecast_wind_north_mps;
  out.forecast_wind_given = static_cast<std::int8_t>((east ? 1 : 0) | (north ? 2 : 0));
  out.forecast_wind_east_mps = east.value_or(0.0);
  out.forecast_wind_north_mps = north.value_or(0.0);
  out.route_text_bytes = static_cast<std::int32_t>(m.route_text.size());
  std::copy(m.route_text.begin(), m.route_text.end(), out.route_text);
  out.route_text_crc32 = static_cast<std::int32_t>(
      link::crc32(reinterpret_cast<const std::uint8_t*>(m.route_text.data()), m.route_text.size()));
  return true;
}

bool fromRecord(const airtube::mission_t& in, MissionConfig& out, std::string& error) {
  auto refuse = [&error](const std::string& field, double value) {
    error = "the record's mission: " + field + " = " + std::to_string(value) + " is out of range";
    return false;
  };
  if (in.route_text_bytes < 1 || in.route_text_bytes > kRouteTextCapacity) {
    return refuse("route_text_bytes", in.route_text_bytes);
  }
  const std::pair<const char*, std::int8_t> flags[] = {{"profile", in.profile},
                                                       {"tube_frame", in.tube_frame},
                                                       {"controller", in.controller},
                                                       {"drag", in.drag},
                                                       {"tilt_check", in.tilt_check}};
  for (const auto& [field, value] : flags) {
    if (value != 0 && value != 1) return refuse(field, value);
  }
  if ((in.forecast_wind_given & ~3) != 0)
    return refuse("forecast_wind_given", in.forecast_wind_given);
  // The options' own ranges (addMissionOptions and the speed plan's).
  if (!(in.tube_radius_m > 0)) return refuse("tube_radius_m", in.tube_radius_m);
  if (!inRange(in.attitude_limit_deg, 0, 89))
    return refuse("attitude_limit_deg", in.attitude_limit_deg);
  if (!(in.landing_tolerance_m > 0)) return refuse("landing_tolerance_m", in.landing_tolerance_m);
  if (!inRange(in.time_energy_weight, 0, 1))
    return refuse("time_energy_weight", in.time_energy_weight);
  if (!inRange(in.jerk_limit_mps3, 0.1, 20)) return refuse("jerk_limit_mps3", in.jerk_limit_mps3);
  if (!inRange(in.drag_area_m2, 0.1, 50)) return refuse("drag_area_m2", in.drag_area_m2);
  if (!inRange(in.tilt_margin_deg, 0, 20)) return refuse("tilt_margin_deg", in.tilt_margin_deg);
  if (!inRange(in.forecast_wind_east_mps, -60, 60)) {
    return refuse("forecast_wind_east_mps", in.forecast_wind_east_mps);
  }
  if (!inRange(in.forecast_wind_north_mps, -60, 60)) {
    return refuse("forecast_wind_north_mps", in.forecast_wind_north_mps);
  }
  MissionConfig m;
  m.route_file = "the flight record's route";
  m.route_text.assign(reinterpret_cast<const char*>(in.route_text),
                      static_cast<std::size_t>(in.route_text_bytes));
  const auto crc = static_cast<std::int32_t>(
      link::crc32(reinterpret_cast<const std::uint8_t*>(m.route_text.data()), m.route_text.size()));
  if (crc != in.route_text_crc32) return refuse("route_text_crc32", in.route_text_crc32);
  m.profile = in.profile == 1 ? "seed" : "default";
  m.tube_radius_m = in.tube_radius_m;
  m.tube_frame = in.tube_frame == 1 ? "path" : "world";
  m.controller.controller = in.controller == 1 ? "contouring" : "tracking";
  m.controller.time_energy_weight = in.time_energy_weight;
  m.controller.jerk_limit_mps3 = in.jerk_limit_mps3;
  m.attitude_limit_deg = in.attitude_limit_deg;
  m.landing_tolerance_m = in.landing_tolerance_m;
  m.speed.drag = in.drag == 1 ? "on" : "off";
  m.speed.speed.drag_area_m2 = in.drag_area_m2;
  m.speed.no_tilt_check = in.tilt_check == 0;
  m.speed.speed.tilt_margin_deg = in.tilt_margin_deg;
  if ((in.forecast_wind_given & 1) != 0)
    m.speed.speed.forecast_wind_east_mps = in.forecast_wind_east_mps;
  if ((in.forecast_wind_given & 2) != 0) {
    m.speed.speed.forecast_wind_north_mps = in.forecast_wind_north_mps;
  }
  out = std::move(m);
  return true;
}

}  // namespace airtube::mission
