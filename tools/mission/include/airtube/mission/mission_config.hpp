#pragma once
/// @file
/// The mission: what a flight computer is told to fly (the route and its speed plan, the weight
/// profile, the tube, the controller and its settings, the limits). One struct, one command-line
/// binding (the same option names in every program that flies or reports a mission) and one
/// record binding (mission_t, the flight record's copy of it, so that airtube-report needs no
/// mission options).

#include <cmath>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/mission_t.hpp"
#include "airtube/route/controller_cli.hpp"
#include "airtube/route/flight_plan.hpp"
#include "airtube/route/speed_plan_cli.hpp"

namespace airtube::mission {

struct MissionConfig {
  std::string route_file;           ///< where the route was read from (its name in messages)
  std::string route_text;           ///< the route file's TOML, as read (what the record keeps)
  std::string profile = "default";  ///< the MPC weights: default or seed
  double tube_radius_m = NAN;       ///< NaN: the route file's
  std::string tube_frame = "world";
  route::ControllerCli controller;
  double attitude_limit_deg = 30;  ///< 0: none (and no tilt check in the speed plan)
  double landing_tolerance_m = 2;
  route::SpeedPlanCli speed;
};

/// Which options a program takes: every program that flies takes the whole mission; the
/// serial bridge's board flies its default progress settings (the link carries the controller
/// only), so it leaves out the contouring weights.
enum class MissionOptions { kAll, kWithoutProgressSettings };

/// --route --profile --tube-radius --tube-frame --controller [--time-energy-weight
/// --jerk-limit] --attitude-limit-deg --landing-tolerance and the speed plan's options.
/// `route_file` starts as the default route.
void addMissionOptions(cli::CommandLine& app, MissionConfig& m, MissionOptions which);

/// The options given on `app`'s command line (parsed into `typed`) written over `base` (a
/// record's mission): a report told what was flown believes the user. Returns the options it
/// took, e.g. {"--profile"}; with --route, `base` takes the file's name and clears its text.
std::vector<std::string> overrideWithGiven(const cli::CommandLine& app, const MissionConfig& typed,
                                           MissionConfig& base);

/// Reads the route file into `m.route_text`. Throws route::RouteError (file and problem).
void readRouteText(MissionConfig& m);

/// The mission's speed plan (the tilt check at its attitude limit).
[[nodiscard]] route::SpeedPlanOptions speedPlan(const MissionConfig& m);

/// The route of `m.route_text` projected and planned into `plan`, and the tube radius flown
/// (the option's, else the route file's) written back into `m`. Throws route::RouteError.
route::LocalRoute planMission(MissionConfig& m, route::RoutePlan& plan);
/// The same, as the firmware's description of the route (what a flight computer loads).
route::RouteDescription describeMission(MissionConfig& m, route::LocalRoute& local);

/// Reads the route file into `m.route_text` and describes it (describeMission). False, with the
/// reason (the file and the problem) in `error`, when it cannot.
[[nodiscard]] bool loadMission(MissionConfig& m, route::LocalRoute& local,
                               route::RouteDescription& out, std::string& error);

/// The flight computer's controller for `m` (once its tube radius is resolved: describeMission,
/// planMission, loadMission): the profile's weights, the tube and its frame, the attitude limit,
/// the controller and its progress settings with the speed plan's drag.
[[nodiscard]] control::MpcConfig controllerConfig(const MissionConfig& m);

/// The record's copy (utime and boot id left 0, signature unset). False, with the reason in
/// `error`, when the route text does not fit the message.
[[nodiscard]] bool toRecord(const MissionConfig& m, airtube::mission_t& out, std::string& error);
/// The mission of a record. False, with the reason, for a message that cannot be one (a text
/// length out of range, a value out of its option's range).
[[nodiscard]] bool fromRecord(const airtube::mission_t& in, MissionConfig& out, std::string& error);

}  // namespace airtube::mission
