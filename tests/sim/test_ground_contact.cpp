// The plant's record of every contact with the ground, and the one verdict of landing or crash:
// a free fall from a known height meets the ground at sqrt(2 g h); a slow descent is a landing;
// each limit is a crash just past it and a landing at it; inverted reads as tilted 180 deg.
#include <catch2/catch.hpp>
#include <cmath>

#include "airtube/firmware/model/state_layout.hpp"
#include "airtube/sim/ground_contact.hpp"
#include "airtube/sim/linear_plant.hpp"
#include "airtube/sim/nonlinear_plant.hpp"

using namespace airtube;

namespace {
sim::GroundContact contactAt(double down_mps, double across_mps, double roll_deg) {
  sim::GroundContact c;
  c.down_mps = down_mps;
  c.across_mps = across_mps;
  c.roll_deg = roll_deg;
  return c;
}
}  // namespace

TEST_CASE("the crash limits: a landing at each limit, a crash just past it", "[sim][contact]") {
  CHECK_FALSE(contactAt(sim::kCrashDownMps, 0, 0).crashed());
  CHECK(contactAt(sim::kCrashDownMps + 0.01, 0, 0).crashed());
  CHECK_FALSE(contactAt(0, sim::kCrashAcrossMps, 0).crashed());
  CHECK(contactAt(0, sim::kCrashAcrossMps + 0.01, 0).crashed());
  CHECK_FALSE(contactAt(0, 0, sim::kCrashTiltDeg).crashed());
  CHECK(contactAt(0, 0, -sim::kCrashTiltDeg - 0.1).crashed());
  sim::GroundContact pitched;
  pitched.pitch_deg = 20;
  CHECK(pitched.crashed());
  const std::string all = contactAt(43, 2, 178).crashReason();
  CHECK(all.find("43.0 m/s down") != std::string::npos);
  CHECK(all.find("2.0 m/s across") != std::string::npos);
  CHECK(all.find("tilted 178 deg") != std::string::npos);
}

TEST_CASE("a free fall from 20 m meets the ground at sqrt(2 g h), a crash", "[sim][contact]") {
  sim::NonlinearPlant plant(sim::Params{}, sim::PlantConfig{});
  sim::AeroConfig vacuum;  // no drag: the fall is exact
  vacuum.airspeed_drag = false;
  vacuum.drag_area_m2 = 0;
  plant.setAero(vacuum);
  sim::State x = sim::State::Zero();
  x(model::kPosZ) = 20;
  x(model::kRoll) = M_PI;  // inverted: reads 180 deg, not -180 or 3.14
  plant.reset(x);
  for (int i = 0; i < 40; ++i) plant.advance(sim::Forces::Zero(), 0.1);
  REQUIRE(plant.groundContacts().size() == 1);
  const sim::GroundContact& c = plant.groundContacts()[0];
  CHECK(c.down_mps == Approx(std::sqrt(2 * 9.81 * 20)).margin(0.05));
  CHECK(c.t_s == Approx(std::sqrt(2 * 20 / 9.81)).margin(0.003));
  CHECK(std::fabs(c.roll_deg) == Approx(180).margin(1e-6));
  CHECK(c.crashed());
  CHECK(sim::describeContacts(plant.groundContacts()).find("CRASHED") != std::string::npos);
  // Resting on the ground afterwards is no further contact.
  for (int i = 0; i < 10; ++i) plant.advance(sim::Forces::Zero(), 0.1);
  CHECK(plant.groundContacts().size() == 1);
  plant.reset(sim::State::Zero());
  CHECK(plant.groundContacts().empty());
}

TEST_CASE("a slow descent is a landing on both plants", "[sim][contact]") {
  const sim::Params params;
  // 1 m up, sinking at 0.5 m/s with thrust balancing the weight.
  sim::State x = sim::State::Zero();
  x(model::kPosZ) = 1;
  x(model::kVelZ) = -0.5;
  const sim::Forces hover = sim::Forces::Constant(params.hoverForcePerMotorN());
  sim::NonlinearPlant nonlinear(params, sim::PlantConfig{});
  nonlinear.reset(x);
  sim::LinearPlant linear(params, 0.1);
  linear.reset(x);
  for (int i = 0; i < 40; ++i) {
    nonlinear.advance(hover, 0.1);
    linear.advance(hover, 0.1);
  }
  for (const sim::Plant* p :
       {static_cast<const sim::Plant*>(&nonlinear), static_cast<const sim::Plant*>(&linear)}) {
    INFO(p->name());
    REQUIRE(p->groundContacts().size() == 1);
    CHECK(p->groundContacts()[0].down_mps == Approx(0.5).margin(0.01));  // the drag slows it
    CHECK_FALSE(p->groundContacts()[0].crashed());
  }
  CHECK(sim::describeContacts(linear.groundContacts()).find("all landings") != std::string::npos);
}

TEST_CASE("contacts found in sampled states: the last state in the air", "[sim][contact]") {
  std::vector<sim::State> states(4, sim::State::Zero());
  states[0](model::kPosZ) = 2;
  states[1](model::kPosZ) = 1;
  states[1](model::kVelZ) = -10;
  states[1](model::kVelX) = 3;
  // states[2], [3]: on the ground
  const auto contacts = sim::contactsOfSamples(states, 0.1);
  REQUIRE(contacts.size() == 1);
  CHECK(contacts[0].down_mps == 10);
  CHECK(contacts[0].across_mps == 3);
  CHECK(contacts[0].t_s == Approx(0.2));
  CHECK(contacts[0].crashed());
  CHECK(sim::worstContact({}) == nullptr);
}
