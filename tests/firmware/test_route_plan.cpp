// The firmware flight plan: shape, limits and continuity of the reference, capacities, errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "airtube/firmware/route/route_plan.hpp"
#include "airtube/firmware/units.hpp"
#include "test_routes.hpp"

using namespace airtube::route;

namespace {

double dist(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}
double speed(const Point3& v) {
  return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

}  // namespace

TEST_CASE("the plan starts and ends at rest on the ground at the stops", "[route]") {
  static RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == PlanError::kOk);
  const ReferenceSample start = plan.sample(0);
  CHECK(dist(start.position_m, {0, 0, 0}) < 1e-9);
  CHECK(speed(start.velocity_mps) == 0);
  const ReferenceSample end = plan.sample(plan.durationS());
  CHECK(dist(end.position_m, {6000, 3000, 0}) < 1e-9);
  CHECK(speed(end.velocity_mps) == 0);
  // Landed at B at its landing time, and still there through the dwell.
  const double tb = plan.landingTimeS(1);
  CHECK(dist(plan.sample(tb).position_m, {3000, 3000, 0}) < 1e-6);
  CHECK(dist(plan.sample(tb + 9.9).position_m, {3000, 3000, 0}) < 1e-9);
  CHECK(plan.sample(tb + 10.5).position_m.z > 0);  // the next take-off has begun
  CHECK(plan.sample(tb - 1).leg == 0);
  CHECK(plan.sample(tb + 11).leg == 1);
  CHECK(std::string(plan.stopName(2)) == "C");
}

TEST_CASE("the reference is continuous and within the speed and acceleration limits", "[route]") {
  static RoutePlan plan;
  RouteDescription d = airtube::testing::twoLegTestRoute();
  REQUIRE(plan.build(d) == PlanError::kOk);
  const double dt = 0.01;
  ReferenceSample prev = plan.sample(0);
  double max_speed = 0, max_climb = 0, max_jump = 0, max_accel = 0;
  Point3 prev_v = prev.velocity_mps;
  for (double t = dt; t <= plan.durationS() + 1; t += dt) {
    const ReferenceSample s = plan.sample(t);
    max_speed = std::max(max_speed, speed(s.velocity_mps));
    max_climb = std::max(max_climb, std::fabs(s.velocity_mps.z));
    // Position moves by v dt (within the acceleration term): no jumps anywhere.
    max_jump = std::max(max_jump, dist(s.position_m, prev.position_m) - speed(s.velocity_mps) * dt);
    const Point3 dv{s.velocity_mps.x - prev_v.x, s.velocity_mps.y - prev_v.y,
                    s.velocity_mps.z - prev_v.z};
    max_accel = std::max(max_accel, speed(dv) / dt);
    prev = s;
    prev_v = s.velocity_mps;
  }
  CHECK(max_speed <= d.limits.cruise_speed_mps + 1e-9);
  CHECK(max_speed > 0.99 * d.limits.cruise_speed_mps);  // the long legs reach cruise speed
  CHECK(max_climb <= d.limits.max_climb_mps + 1e-9);
  CHECK(max_jump < 0.01);
  // Along-track 2 m/s^2, and on the corner arc the centripetal v^2/r = g tan(20 deg) = 3.57.
  CHECK(max_accel <= std::hypot(d.limits.max_accel_mps2, 9.81 * std::tan(20 * M_PI / 180)) + 0.05);
}

TEST_CASE("corners are rounded to the banked-turn radius", "[route]") {
  static RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == PlanError::kOk);
  int arcs = 0;
  for (int i = 0; i < plan.numPrimitives(); ++i) {
    const Primitive& p = plan.primitive(i);
    if (p.kind != PrimitiveKind::kArc) continue;
    ++arcs;
    // v^2 / (g tan 20 deg) = 2500 / 3.5705 = 700.2 m, and the arc's speed fits its radius.
    CHECK(p.radius_m == Approx(2500 / (9.81 * std::tan(20 * M_PI / 180))).epsilon(1e-9));
    CHECK(p.v_peak_mps * p.v_peak_mps / p.radius_m <= 9.81 * std::tan(20 * M_PI / 180) + 1e-9);
    CHECK(p.length_m == Approx(p.radius_m * M_PI / 2).epsilon(1e-9));  // a 90 deg turn
  }
  CHECK(arcs == 1);
  // Every sampled reference point lies on the path.
  for (double t = 0; t < plan.durationS(); t += 1.7) {
    const ReferenceSample s = plan.sample(t);
    CHECK(plan.distanceToPath(s.position_m, t - 1, t + 1) < 1e-6);
  }
  // A point 30 m off the first cruise line is 30 m from the path.
  CHECK(plan.distanceToPath({30, 1000, 100}, 0, plan.durationS()) == Approx(30).epsilon(1e-9));
}

TEST_CASE("bad routes are refused with their error", "[route]") {
  static RoutePlan plan;
  RouteDescription d = airtube::testing::twoLegTestRoute();
  d.num_stops = 1;
  CHECK(plan.build(d) == PlanError::kTooFewStops);
  CHECK(plan.numPrimitives() == 0);
  d = airtube::testing::twoLegTestRoute();
  d.num_stops = kMaxStops + 1;
  CHECK(plan.build(d) == PlanError::kTooManyStops);
  d = airtube::testing::twoLegTestRoute();
  d.stop[1].x = NAN;
  CHECK(plan.build(d) == PlanError::kNotFinite);
  d = airtube::testing::twoLegTestRoute();
  d.limits.cruise_speed_mps = -5;
  CHECK(plan.build(d) == PlanError::kBadLimit);
  d = airtube::testing::twoLegTestRoute();
  d.stop[2] = d.stop[1];
  CHECK(plan.build(d) == PlanError::kDuplicateStop);
  d = airtube::testing::twoLegTestRoute();
  d.num_via[1] = kMaxViaPerLeg + 1;
  CHECK(plan.build(d) == PlanError::kTooManyViaPoints);
  CHECK(std::string(toString(PlanError::kDuplicateStop)).find("coincide") != std::string::npos);
  // An empty plan samples the first stop instead of reading garbage.
  CHECK(plan.sample(5).position_m.x == 0);
}

TEST_CASE("a plan that needs more primitives than the capacity is refused", "[route]") {
  static RoutePlan plan;
  RouteDescription d;
  d.num_stops = kMaxStops;
  for (int i = 0; i < kMaxStops; ++i) {
    d.stop[i] = {i * 10000.0, 0, 0};
    d.num_via[i] = i == 0 ? 0 : kMaxViaPerLeg;
    for (int v = 0; v < kMaxViaPerLeg; ++v) {
      d.via[i][v] = {(i - 1) * 10000.0 + (v + 1) * 500.0, (v % 2) * 300.0, 100};
    }
  }
  CHECK(plan.build(d) == PlanError::kTooManyPrimitives);
}

TEST_CASE("a plan exactly at the capacity is built; one primitive more is refused", "[route]") {
  // Sixteen stops, eight zig-zag via points a leg, and on the first leg a few more: each one
  // more adds one primitive, so the first route refused needs exactly one past the capacity.
  static RoutePlan plan;
  auto route = [](int extra) {
    RouteDescription d;
    d.num_stops = kMaxStops;
    for (int i = 0; i < kMaxStops; ++i) {
      d.stop[i] = {i * 10000.0, 0, 0};
      d.num_via[i] = i == 0 ? 0 : 8 + (i == 1 ? extra : 0);
      for (int v = 0; v < d.num_via[i]; ++v) {
        d.via[i][v] = {(i - 1) * 10000.0 + (v + 1) * 500.0, (v % 2) * 300.0, 100};
      }
    }
    return d;
  };
  int last_built = -1;
  int extra = 0;
  for (; extra <= kMaxViaPerLeg - 8; ++extra) {
    if (plan.build(route(extra)) != PlanError::kOk) break;
    if (last_built >= 0) CHECK(plan.numPrimitives() == last_built + 1);
    last_built = plan.numPrimitives();
  }
  REQUIRE(extra <= kMaxViaPerLeg - 8);  // the capacity was reached
  CHECK(last_built == kMaxPrimitives);
  CHECK(plan.build(route(extra)) == PlanError::kTooManyPrimitives);
  CHECK(plan.numPrimitives() == 0);
}

TEST_CASE("landed: within the tolerance of the stop and slower than 0.5 m/s", "[route]") {
  const Point3 stop{100, 200, 0};
  CHECK(landedAt(stop, {101, 200, 0.5}, {0.1, 0, 0}, 2.0));
  CHECK_FALSE(landedAt(stop, {102, 201, 0}, {0, 0, 0}, 2.0));     // 2.24 m away
  CHECK_FALSE(landedAt(stop, {100, 200, 0}, {0, 0, -0.6}, 2.0));  // still sinking
  CHECK(landedAt(stop, {100, 200, 0}, {0, 0, -0.6}, 2.0, 1.0));
}

// --- the speed plan against the attitude limit (docs/flying.md "Speed plan")
// ----------------------------

namespace {

using airtube::kDegToRad;
constexpr double kDragPerMass = 0.5 * 1.225 * 1.5 / 800;  // the default vehicle

/// One leg, 10 km due east, with drag and the 30 deg limit less 5 deg.
RouteDescription eastLeg(double forecast_east_mps, double forecast_north_mps) {
  RouteDescription d;
  d.num_stops = 2;
  d.stop[1] = {10000, 0, 0};
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  d.limits.drag_per_mass_1pm = kDragPerMass;
  d.limits.forecast_wind_east_mps = forecast_east_mps;
  d.limits.forecast_wind_north_mps = forecast_north_mps;
  d.limits.tilt_limit_deg = 30;
  d.limits.tilt_margin_deg = 5;
  return d;
}

double cruisePeak(const RoutePlan& plan) {
  double peak = 0;
  for (int i = 0; i < plan.numPrimitives(); ++i) {
    const Primitive& p = plan.primitive(i);
    if (p.kind == PrimitiveKind::kLine && std::fabs(p.dir.z) < 1e-9)
      peak = std::max(peak, p.v_peak_mps);
  }
  return peak;
}

}  // namespace

TEST_CASE("speed plan: a headwind leg slows so that drag plus acceleration fit 25 deg",
          "[route][speed]") {
  static RoutePlan plan;
  // Without drag or tilt limit the leg cruises at 50 m/s.
  RouteDescription none = eastLeg(-15, 0);
  none.limits.drag_per_mass_1pm = 0;
  none.limits.tilt_limit_deg = 0;
  REQUIRE(plan.build(none) == PlanError::kOk);
  CHECK(cruisePeak(plan) == Approx(50));
  const double t_no_drag = plan.durationS();
  // A 15 m/s headwind: accelerating at 2 m/s^2 into k (s + 15)^2 of drag at 25 deg gives
  // s = sqrt((g tan 25 - 2) / k) - 15, about 32.4 m/s. The old plan at 50 m/s would need
  // atan((k 65^2 + 2) / g) = 36 deg.
  REQUIRE(plan.build(eastLeg(-15, 0)) == PlanError::kOk);
  const double expected = std::sqrt((9.81 * std::tan(25 * kDegToRad) - 2) / kDragPerMass) - 15;
  CHECK(cruisePeak(plan) == Approx(expected).margin(1e-3));
  CHECK(std::atan((kDragPerMass * 65 * 65 + 2) / 9.81) / kDegToRad > 30);
  CHECK(plan.durationS() > t_no_drag + 60);
  // The plan holds its own limits: its drag and forecast for the controller's feed-forward.
  CHECK(plan.limits().drag_per_mass_1pm == kDragPerMass);
  CHECK(plan.limits().forecast_wind_east_mps == -15);
}

TEST_CASE("speed plan: a tailwind leg is not faster than the cruise speed", "[route][speed]") {
  static RoutePlan plan;
  REQUIRE(plan.build(eastLeg(15, 0)) == PlanError::kOk);
  CHECK(cruisePeak(plan) == Approx(50));  // k 35^2 + 2 fits 25 deg; the cruise speed caps it
  // Still air: k s^2 + 2 = g tan 25 at 47.4 m/s, below the cruise speed.
  REQUIRE(plan.build(eastLeg(0, 0)) == PlanError::kOk);
  CHECK(cruisePeak(plan) ==
        Approx(std::sqrt((9.81 * std::tan(25 * kDegToRad) - 2) / kDragPerMass)).margin(1e-3));
}

TEST_CASE("speed plan: every primitive's speeds need no more than the limit less the margin",
          "[route][speed]") {
  // An independent check of the plan's invariant over winds from every side, on the two-leg
  // route with a corner: at every sampled time, the horizontal force per mass the reference
  // needs (its acceleration, from finite differences, plus the drag at the forecast wind) stays
  // within g tan 25 deg.
  static RoutePlan plan;
  const double budget = 9.81 * std::tan(25 * kDegToRad);
  for (int side = 0; side < 8; ++side) {
    RouteDescription d = airtube::testing::twoLegTestRoute();
    const double angle = side * 45 * kDegToRad;
    d.limits.drag_per_mass_1pm = kDragPerMass;
    d.limits.forecast_wind_east_mps = 12 * std::cos(angle);
    d.limits.forecast_wind_north_mps = 12 * std::sin(angle);
    d.limits.tilt_limit_deg = 30;
    d.limits.tilt_margin_deg = 5;
    REQUIRE(plan.build(d) == PlanError::kOk);
    double worst = 0;
    const double dt = 0.05;
    for (double t = dt; t + dt < plan.durationS(); t += dt) {
      const Point3 v0 = plan.sample(t - dt).velocity_mps, v1 = plan.sample(t + dt).velocity_mps;
      const Point3 v = plan.sample(t).velocity_mps;
      const double ax = (v1.x - v0.x) / (2 * dt), ay = (v1.y - v0.y) / (2 * dt);
      const double wx = v.x - d.limits.forecast_wind_east_mps;
      const double wy = v.y - d.limits.forecast_wind_north_mps;
      const double air = std::sqrt(wx * wx + wy * wy + v.z * v.z);
      const double fx = ax + kDragPerMass * air * wx, fy = ay + kDragPerMass * air * wy;
      worst = std::max(worst, std::sqrt(fx * fx + fy * fy));
    }
    INFO("wind toward " << side * 45 << " deg from east: worst " << worst << " m/s^2");
    // (Finite differences across a switch of the profile's phase smear the acceleration: the
    // check allows 1 %.)
    CHECK(worst <= budget * 1.01);
    CHECK(worst > 0.5 * budget);  // the plan uses the room it has
  }
}

TEST_CASE("speed plan: bad inputs and a wind too strong to hover in are refused",
          "[route][speed]") {
  static RoutePlan plan;
  RouteDescription d = eastLeg(0, 0);
  d.limits.drag_per_mass_1pm = 0.004;     // a draggy vehicle ...
  d.limits.forecast_wind_north_mps = 40;  // ... in a storm: k w^2 = 6.4 m/s^2 > g tan 25
  CHECK(plan.build(d) == PlanError::kWindTooStrong);
  CHECK(plan.numPrimitives() == 0);
  d = eastLeg(0, 0);
  d.limits.tilt_margin_deg = 30;  // no room at all
  CHECK(plan.build(d) == PlanError::kBadLimit);
  d = eastLeg(0, 0);
  d.limits.drag_per_mass_1pm = -1e-3;
  CHECK(plan.build(d) == PlanError::kBadLimit);
  d = eastLeg(0, 0);
  d.limits.forecast_wind_east_mps = NAN;
  CHECK(plan.build(d) == PlanError::kNotFinite);
  d = eastLeg(0, 0);
  d.limits.forecast_wind_east_mps = 61;
  CHECK(plan.build(d) == PlanError::kBadLimit);
}
