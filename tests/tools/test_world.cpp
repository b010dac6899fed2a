// The world (tools/world): its options resolved into the motors and the motor stop, bad values
// refused naming the option, and each flight kind's refusals with their reasons.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/world/world_config.hpp"

using namespace airtube;

namespace {

/// Parses `args` (after the program's name) into a world of `parts`; false when CLI11 refused.
bool parse(std::vector<const char*> args, world::WorldConfig& w, unsigned parts) {
  cli::CommandLine app{"test"};
  world::addWorldOptions(app, w, parts);
  args.insert(args.begin(), "test");
  return !app.parse(static_cast<int>(args.size()), const_cast<char**>(args.data())).has_value();
}

}  // namespace

TEST_CASE("the world's options resolve into the motors and the motor stop", "[world]") {
  world::WorldConfig w;
  REQUIRE(parse({"--motor-scale", "0.95,1,1.03,0.97", "--motor-lag-ms", "40", "--stop-motor",
                 "3@12.5", "--plant-mass-scale", "1.1", "--nav-grade", "rtk"},
                w, world::kWholeWorld));
  std::string error;
  REQUIRE(world::finishWorld(w, error));
  CHECK(w.motors.thrust_scale(2) == 1.03);
  for (int i = 0; i < 4; ++i) CHECK(w.motors.lag_s(i) == Approx(0.04));
  CHECK(w.motors.active());
  CHECK(w.stopped_motor == 3);
  CHECK(w.stop_at_s == 12.5);
  CHECK(w.mass_scale == 1.1);
  CHECK(w.navGrade() == sim::NavGrade::kRtk);
  world::WorldConfig plain;
  REQUIRE(world::finishWorld(plain, error));
  CHECK_FALSE(plain.motors.active());
  CHECK(plain.stopped_motor == 0);
}

TEST_CASE("a world that cannot be flown is refused, naming the option", "[world]") {
  for (const char* bad : {"5@3", "0@3", "2@-1", "2", "2@3x", "two@3"}) {
    world::WorldConfig w;
    REQUIRE(parse({"--stop-motor", bad}, w, world::kLinkPart));
    std::string error;
    CHECK_FALSE(world::finishWorld(w, error));
    CHECK(error.find("--stop-motor") != std::string::npos);
  }
  world::WorldConfig lag;
  REQUIRE(parse({"--motor-lag-ms", "10,20"}, lag, world::kPlantPart));
  std::string error;
  CHECK_FALSE(world::finishWorld(lag, error));
  CHECK(error.find("--motor-lag-ms wants one value or four") != std::string::npos);
  world::WorldConfig scale;
  REQUIRE(parse({"--motor-scale", "0.4,1,1,1"}, scale, world::kPlantPart));
  CHECK_FALSE(world::finishWorld(scale, error));
  // CLI11's own ranges: refused at parsing.
  world::WorldConfig range;
  CHECK_FALSE(parse({"--plant-mass-scale", "2"}, range, world::kPlantPart));
  CHECK_FALSE(parse({"--drop-rate", "0.9"}, range, world::kLinkPart));
  // A part's options only: the plant's part has no --drop-rate.
  CHECK_FALSE(parse({"--drop-rate", "0.1"}, range, world::kPlantPart));
}

TEST_CASE("each flight kind flies what it can and says why it cannot fly the rest", "[world]") {
  using world::FlightKind;
  world::WorldConfig w;
  for (FlightKind k : {FlightKind::kInProcess, FlightKind::kLcm, FlightKind::kPil}) {
    CHECK(world::unsupportedOn(w, k).empty());
  }
  world::WorldConfig late;
  late.latency_ms = 5;
  CHECK(world::unsupportedOn(late, FlightKind::kInProcess).find("--latency-ms") == 0);
  CHECK(world::unsupportedOn(late, FlightKind::kLcm).empty());
  world::WorldConfig corrupt;
  corrupt.corrupt_rate = 0.01;
  CHECK(world::unsupportedOn(corrupt, FlightKind::kInProcess).find("--corrupt-rate") == 0);
  CHECK(world::unsupportedOn(corrupt, FlightKind::kPil).empty());
  world::WorldConfig gap;
  gap.stale_from_s = 30;
  gap.stale_gap_s = 1;
  CHECK(world::unsupportedOn(gap, FlightKind::kInProcess).empty());
  const std::string why = world::unsupportedOn(gap, FlightKind::kLcm);
  CHECK(why.find("--stale-from on the LCM flight") == 0);
  CHECK(why.find("--state-fault") != std::string::npos);  // where to go instead
  CHECK_FALSE(world::unsupportedOn(gap, FlightKind::kPil).empty());
  world::WorldConfig linear;
  linear.plant = "linear";
  CHECK(world::unsupportedOn(linear, FlightKind::kInProcess).empty());
  CHECK(world::unsupportedOn(linear, FlightKind::kLcm).find("--plant linear") == 0);
  linear.nav_grade = "gnss-ins";  // a latency the linear plant cannot sample
  CHECK(world::unsupportedOn(linear, FlightKind::kInProcess).find("--nav-grade gnss-ins") == 0);
  world::WorldConfig built;  // the vehicle as built and the jump fly everywhere
  built.mass_scale = 1.1;
  built.motor_scale = {0.95, 1, 1.03, 0.97};
  built.nav_jump_from_s = 60;
  built.stop_motor = "1@40";
  built.drop_rate = 0.05;
  for (FlightKind k : {FlightKind::kInProcess, FlightKind::kLcm, FlightKind::kPil}) {
    CHECK(world::unsupportedOn(built, k).empty());
  }
}
