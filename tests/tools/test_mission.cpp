// The mission (tools/mission): its record round-trips every field, out-of-range records are
// refused, options given on a command line override a record's, and the report finds the
// flight computer's mission in a log and believes no forged one.
#include <catch2/catch.hpp>
#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission/mission_config.hpp"
#include "recorded_mission.hpp"
#include "test_key_ring.hpp"

using namespace airtube;

namespace {

mission::MissionConfig shortRouteMission() {
  mission::MissionConfig m;
  m.route_file = std::string(AIRTUBE_SOURCE_DIR) + "/tools/routes/short_test.toml";
  mission::readRouteText(m);
  m.profile = "seed";
  m.tube_radius_m = 7;
  m.tube_frame = "path";
  m.controller.controller = "contouring";
  m.controller.time_energy_weight = 0.25;
  m.controller.jerk_limit_mps3 = 3.5;
  m.attitude_limit_deg = 25;
  m.landing_tolerance_m = 3;
  m.speed.drag = "off";
  m.speed.speed.drag_area_m2 = 1.8;
  m.speed.no_tilt_check = true;
  m.speed.speed.tilt_margin_deg = 4;
  m.speed.speed.forecast_wind_east_mps = -2.5;  // north left to the route file
  return m;
}

void requireSameMission(const mission::MissionConfig& a, const mission::MissionConfig& b) {
  CHECK(a.route_text == b.route_text);
  CHECK(a.profile == b.profile);
  CHECK(a.tube_radius_m == b.tube_radius_m);
  CHECK(a.tube_frame == b.tube_frame);
  CHECK(a.controller.controller == b.controller.controller);
  CHECK(a.controller.time_energy_weight == b.controller.time_energy_weight);
  CHECK(a.controller.jerk_limit_mps3 == b.controller.jerk_limit_mps3);
  CHECK(a.attitude_limit_deg == b.attitude_limit_deg);
  CHECK(a.landing_tolerance_m == b.landing_tolerance_m);
  CHECK(a.speed.drag == b.speed.drag);
  CHECK(a.speed.speed.drag_area_m2 == b.speed.speed.drag_area_m2);
  CHECK(a.speed.no_tilt_check == b.speed.no_tilt_check);
  CHECK(a.speed.speed.tilt_margin_deg == b.speed.speed.tilt_margin_deg);
  CHECK(a.speed.speed.forecast_wind_east_mps == b.speed.speed.forecast_wind_east_mps);
  CHECK(a.speed.speed.forecast_wind_north_mps == b.speed.speed.forecast_wind_north_mps);
}

/// The bytes a SignedBus publishes on `channel` (over memq://), as a log would hold them.
struct Published {
  std::vector<std::uint8_t> bytes;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    const auto* data = static_cast<const std::uint8_t*>(rbuf->data);
    bytes.assign(data, data + rbuf->data_size);
  }
};

std::vector<std::uint8_t> signedMission(const airtube::mission_t& m, const hil::KeyRing* ring,
                                        link::SenderId as, const hil::Channels& ch) {
  lcm::LCM lcm("memq://");
  Published out;
  lcm.subscribe(ch.mission(), &Published::on, &out);
  hil::SignedBus bus(lcm, ring, as);
  bus.publish(ch.mission(), m);
  lcm.handleTimeout(10);
  return out.bytes;
}

void writeLog(const std::string& path, const std::string& channel,
              const std::vector<std::vector<std::uint8_t>>& messages) {
  lcm::LogFile log(path, "w");
  REQUIRE(log.good());
  for (const auto& bytes : messages) {
    lcm::LogEvent ev{};
    ev.timestamp = hil::wallUtime();
    ev.channel = channel;
    ev.datalen = static_cast<std::int32_t>(bytes.size());
    ev.data = const_cast<std::uint8_t*>(bytes.data());
    REQUIRE(log.writeEvent(&ev) == 0);
  }
}

}  // namespace

TEST_CASE("a mission's record gives back every field", "[mission]") {
  const mission::MissionConfig m = shortRouteMission();
  const auto record = std::make_unique<airtube::mission_t>();
  std::string error;
  REQUIRE(mission::toRecord(m, *record, error));
  CHECK(record->forecast_wind_given == 1);
  mission::MissionConfig back;
  REQUIRE(mission::fromRecord(*record, back, error));
  requireSameMission(m, back);
  CHECK_FALSE(back.speed.speed.forecast_wind_north_mps.has_value());
}

TEST_CASE("a record that cannot be a mission is refused, naming the field", "[mission]") {
  const mission::MissionConfig m = shortRouteMission();
  const auto good = std::make_unique<airtube::mission_t>();
  std::string error;
  REQUIRE(mission::toRecord(m, *good, error));
  struct Case {
    const char* field;
    void (*spoil)(airtube::mission_t&);
  };
  const Case cases[] = {
      {"route_text_bytes", [](airtube::mission_t& r) { r.route_text_bytes = 0; }},
      {"route_text_bytes", [](airtube::mission_t& r) { r.route_text_bytes = 9000; }},
      {"profile", [](airtube::mission_t& r) { r.profile = 2; }},
      {"tube_radius_m", [](airtube::mission_t& r) { r.tube_radius_m = NAN; }},
      {"tube_radius_m", [](airtube::mission_t& r) { r.tube_radius_m = -1; }},
      {"attitude_limit_deg", [](airtube::mission_t& r) { r.attitude_limit_deg = 95; }},
      {"drag_area_m2", [](airtube::mission_t& r) { r.drag_area_m2 = INFINITY; }},
      {"forecast_wind_given", [](airtube::mission_t& r) { r.forecast_wind_given = 4; }},
      // The route's text with one bit changed (a handover's copy damaged): its CRC-32 says so.
      {"route_text_crc32", [](airtube::mission_t& r) { r.route_text[10] ^= 1; }},
      {"route_text_crc32", [](airtube::mission_t& r) { r.route_text_crc32 ^= 1; }},
  };
  for (const Case& c : cases) {
    const auto bad = std::make_unique<airtube::mission_t>(*good);
    c.spoil(*bad);
    mission::MissionConfig out;
    error.clear();
    CHECK_FALSE(mission::fromRecord(*bad, out, error));
    CHECK(error.find(c.field) != std::string::npos);
  }
  mission::MissionConfig too_long = m;
  too_long.route_text.assign(airtube::mission_t::ROUTE_TEXT_CAPACITY + 1, '#');
  CHECK_FALSE(mission::toRecord(too_long, *good, error));
  CHECK(error.find("holds 1 to 8192") != std::string::npos);
}

TEST_CASE("options given on the command line override a record's mission, no others", "[mission]") {
  cli::CommandLine app{"test"};
  mission::MissionConfig typed;
  mission::addMissionOptions(app, typed, mission::MissionOptions::kAll);
  const char* args[] = {"test", "--profile", "default", "--tube-radius", "9", "--drag", "on"};
  REQUIRE_FALSE(app.parse(7, const_cast<char**>(args)).has_value());
  mission::MissionConfig base = shortRouteMission();
  const mission::MissionConfig before = base;
  const std::vector<std::string> taken = mission::overrideWithGiven(app, typed, base);
  CHECK(taken == std::vector<std::string>{"--profile", "--tube-radius", "--drag"});
  CHECK(base.profile == "default");
  CHECK(base.tube_radius_m == 9);
  CHECK(base.speed.drag == "on");
  CHECK(base.route_text == before.route_text);  // everything else is the record's
  CHECK(base.attitude_limit_deg == before.attitude_limit_deg);
  CHECK(base.controller.controller == before.controller.controller);
  CHECK(base.speed.speed.forecast_wind_east_mps == before.speed.speed.forecast_wind_east_mps);
}

TEST_CASE("the report believes the flight computer's mission in a log, never a forged one",
          "[mission]") {
  const hil::Channels ch{"TEST_MISSION_"};
  const mission::MissionConfig real = shortRouteMission();
  const auto record = std::make_unique<airtube::mission_t>();
  std::string error;
  REQUIRE(mission::toRecord(real, *record, error));
  const auto forged = std::make_unique<airtube::mission_t>(*record);
  forged->tube_radius_m = 50;
  forged->profile = 0;
  const hil::KeyRing rogue = hil::KeyRing::fromMaster(test::otherKey());
  const std::string log = std::string(AIRTUBE_TEST_OUTPUT_DIR) + "/mission.lcmlog";
  const hil::KeyRing& ring = test::testRing();

  // Before the real one: unsigned, another key, the vehicle's key as the wrong sender.
  writeLog(log, ch.mission(),
           {signedMission(*forged, nullptr, link::SenderId::kFlightComputer, ch),
            signedMission(*forged, &rogue, link::SenderId::kFlightComputer, ch),
            signedMission(*forged, &ring, link::SenderId::kSimulator, ch),
            signedMission(*record, &ring, link::SenderId::kFlightComputer, ch)});
  mission::MissionConfig found;
  REQUIRE(report::findMission(log, ch, &ring, found, error) == report::RecordedMission::kFound);
  requireSameMission(real, found);
  // Read as an insecure record, the first message is taken: the check is what skipped them.
  REQUIRE(report::findMission(log, ch, nullptr, found, error) == report::RecordedMission::kFound);
  CHECK(found.tube_radius_m == 50);

  writeLog(log, ch.mission(),
           {signedMission(*forged, &rogue, link::SenderId::kFlightComputer, ch)});
  CHECK(report::findMission(log, ch, &ring, found, error) == report::RecordedMission::kAbsent);

  const auto broken = std::make_unique<airtube::mission_t>(*record);
  broken->profile = 7;
  writeLog(log, ch.mission(), {signedMission(*broken, &ring, link::SenderId::kFlightComputer, ch)});
  CHECK(report::findMission(log, ch, &ring, found, error) == report::RecordedMission::kUnreadable);
  CHECK(error.find("profile") != std::string::npos);

  CHECK(report::findMission(log + ".missing", ch, &ring, found, error) ==
        report::RecordedMission::kUnreadable);
}
