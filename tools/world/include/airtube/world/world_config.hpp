#pragma once
/// @file
/// The world a flight is flown in: the plant, the wind, the navigation unit, the vehicle as
/// built, and every fault (a motor that stops, a gap in the states, a navigation jump, lost,
/// late and corrupted messages). One struct and one command-line binding: every program that
/// hosts a part of the world takes that part's options under the same names, and every item
/// either works on a flight kind or is refused for it with the reason (unsupportedOn).

#include <cstdint>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/sim/motor_spread.hpp"
#include "airtube/sim/navigation.hpp"
#include "airtube/sim/wind.hpp"

namespace airtube::world {

struct WorldConfig {
  // The plant.
  std::string plant = "nonlinear";  ///< nonlinear (the simulator) or linear (the paper's)
  std::string inertia = "table1";   ///< table1 (the paper's Table 1) or point-masses
  sim::WindConfig wind;
  // The navigation unit the flight computer reads.
  std::string nav_grade = "truth";  ///< truth, gnss-ins or rtk (sim/navigation.hpp)
  std::uint64_t nav_seed = 7;
  // The vehicle as built, against the one the controller assumes.
  double mass_scale = 1, inertia_scale = 1;
  std::vector<double> motor_scale;   ///< as typed: four thrust scales, or none
  std::vector<double> motor_lag_ms;  ///< as typed: one lag for all four, four, or none
  // Faults.
  std::string stop_motor;                     ///< as typed: MOTOR@SECONDS, or empty
  double stale_from_s = -1, stale_gap_s = 0;  ///< no state reaches the flight computer
  double nav_jump_from_s = -1, nav_jump_s = 0, nav_jump_m = 0;  ///< the solution jumps east
  double drop_rate = 0;                                         ///< share of messages lost
  double latency_ms = 0;                                        ///< added to every message
  double corrupt_rate = 0;  ///< share of DShot words with one bit flipped
  std::uint64_t fault_seed = 1;

  // Resolved by finishWorld.
  sim::MotorSpreadConfig motors;
  int stopped_motor = 0;  ///< 1..4, 0: none
  double stop_at_s = 0;
  [[nodiscard]] sim::NavGrade navGrade() const { return sim::navGradeFromName(nav_grade); }
};

/// The parts of the world, by the process that hosts them in a distributed flight.
enum WorldParts : unsigned {
  kPlantPart = 1,  ///< plant, wind, navigation, the vehicle as built, state gaps, nav jumps
  kLinkPart = 2,   ///< the motor stop and the messages' loss, latency and corruption (the bridge)
  kWholeWorld = kPlantPart | kLinkPart,
};

/// Adds the options of `parts`: --plant --inertia --wind-east --wind-north --gust-std --gust-tau
/// --wind-seed --nav-grade --nav-seed --plant-mass-scale --plant-inertia-scale --motor-scale
/// --motor-lag-ms --stale-from --stale-gap --nav-jump-from --nav-jump-s --nav-jump-m
/// (the plant's); --stop-motor --drop-rate --latency-ms --corrupt-rate --seed (the link's).
void addWorldOptions(cli::CommandLine& app, WorldConfig& w, unsigned parts);

/// After parsing: the motors and the motor stop from their text, every value checked. False,
/// with `error` naming the option and the value, when one cannot be flown.
[[nodiscard]] bool finishWorld(WorldConfig& w, std::string& error);

enum class FlightKind { kInProcess, kLcm, kPil };
[[nodiscard]] const char* kindName(FlightKind kind);

/// Empty when every item of `w` can be flown on `kind`; else why the first that cannot is not
/// (the option and the reason).
[[nodiscard]] std::string unsupportedOn(const WorldConfig& w, FlightKind kind);

}  // namespace airtube::world
