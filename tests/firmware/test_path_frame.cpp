// The path frame: orthonormal frames that turn with the path, abscissas that grow with the
// reference, and points placed at a known lateral and vertical offset found there again.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "airtube/firmware/route/path_frame.hpp"

using namespace airtube::route;

namespace {

/// A -> (a via point: a 90 deg left corner, rounded) -> B.
RouteDescription cornerRoute() {
  RouteDescription d;
  d.num_stops = 2;
  d.stop[0] = {0, 0, 0};
  d.stop[1] = {-3000, 3000, 0};
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  d.num_via[1] = 1;
  d.via[1][0] = {0, 3000, 100};
  d.limits.cruise_speed_mps = 50;
  d.limits.dwell_s = 10;
  return d;
}

double dot3(const Point3& a, const Point3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
Point3 plus(const Point3& p, const Point3& a, double ka, const Point3& b, double kb) {
  return {p.x + ka * a.x + kb * b.x, p.y + ka * a.y + kb * b.y, p.z + ka * a.z + kb * b.z};
}

}  // namespace

TEST_CASE("path frames are orthonormal, turn with the path and their abscissa grows",
          "[route][path_frame]") {
  static RoutePlan plan;
  REQUIRE(plan.build(cornerRoute()) == PlanError::kOk);
  double last_s = -1;
  int arcs_seen = 0;
  for (double t = 1; t < plan.durationS() - 1; t += 0.5) {
    const ReferenceSample ref = plan.sample(t);
    PathPoint p;
    REQUIRE(closestPathPoint(plan, ref.position_m, t - 5, t + 5, p));
    // The reference is on the path: its closest path point is itself.
    CHECK(
        std::hypot(std::hypot(p.position_m.x - ref.position_m.x, p.position_m.y - ref.position_m.y),
                   p.position_m.z - ref.position_m.z) < 1e-6);
    for (const Point3* v : {&p.tangent, &p.normal, &p.binormal}) CHECK(dot3(*v, *v) == Approx(1));
    CHECK(std::abs(dot3(p.tangent, p.normal)) < 1e-12);
    CHECK(std::abs(dot3(p.tangent, p.binormal)) < 1e-12);
    CHECK(std::abs(dot3(p.normal, p.binormal)) < 1e-12);
    // The tangent is the direction of travel where the reference moves.
    const double v = std::sqrt(dot3(ref.velocity_mps, ref.velocity_mps));
    if (v > 1) CHECK(dot3(p.tangent, ref.velocity_mps) / v == Approx(1).margin(1e-6));
    // The abscissa never decreases along the flight, whatever the window.
    CHECK(p.s_m >= last_s - 1e-9);
    last_s = p.s_m;
    if (plan.primitive(p.primitive).kind == PrimitiveKind::kArc) {
      ++arcs_seen;
      // On a level left turn the normal points to the centre: the Frenet normal.
      const Primitive& arc = plan.primitive(p.primitive);
      const Point3 to_centre{arc.center.x - p.position_m.x, arc.center.y - p.position_m.y, 0};
      if (std::abs(p.tangent.z) < 1e-9) CHECK(dot3(to_centre, p.normal) > 0);
    }
  }
  CHECK(arcs_seen > 0);
  CHECK(last_s == Approx(plan.pathLengthM()).margin(2.0));  // the last sample is 1 s before the end
}

TEST_CASE("a point at a known offset across the path is found at that offset",
          "[route][path_frame]") {
  static RoutePlan plan;
  REQUIRE(plan.build(cornerRoute()) == PlanError::kOk);
  int checked = 0;
  for (double t = 40; t < plan.durationS() - 40; t += 3.7) {
    const ReferenceSample ref = plan.sample(t);
    PathPoint on;
    REQUIRE(closestPathPoint(plan, ref.position_m, t - 5, t + 5, on));
    // 6 m to the left and 4 m below: well inside any arc's radius, so the closest point stays.
    const Point3 q = plus(on.position_m, on.normal, 6.0, on.binormal, -4.0);
    PathPoint p;
    REQUIRE(closestPathPoint(plan, q, t - 5, t + 5, p));
    const PathOffset o = offsetInFrame(p, q);
    CHECK(o.lateral_m == Approx(6.0).margin(1e-6));
    CHECK(o.vertical_m == Approx(-4.0).margin(1e-6));
    CHECK(std::abs(o.along_m) < 1e-6);
    CHECK(p.s_m == Approx(on.s_m).margin(1e-6));
    ++checked;
  }
  CHECK(checked > 10);
}

TEST_CASE("no line or arc in the window: no path point", "[route][path_frame]") {
  static RoutePlan plan;
  REQUIRE(plan.build(cornerRoute()) == PlanError::kOk);
  PathPoint p;
  // Before the start only the first stop's hold exists: a hold has no frame.
  CHECK_FALSE(closestPathPoint(plan, {0, 0, 0}, -100, -50, p));
  CHECK(closestPathPoint(plan, {0, 0, 0}, 0, plan.durationS(), p));
}

TEST_CASE("the frame of a reference velocity: the MPC's path-frame tube rows",
          "[route][path_frame]") {
  Point3 t, n, b;
  // East at 30 m/s: tangent east, normal north (left of the travel), binormal up.
  REQUIRE(travelFrame({30, 0, 0}, t, n, b));
  CHECK(t.x == Approx(1));
  CHECK(n.y == Approx(1));
  CHECK(b.z == Approx(1));
  // Climbing north-west: an orthonormal, right-handed frame with a horizontal normal.
  REQUIRE(travelFrame({-3, 4, 2}, t, n, b));
  CHECK(dot3(t, t) == Approx(1));
  CHECK(dot3(n, n) == Approx(1));
  CHECK(dot3(b, b) == Approx(1));
  CHECK(dot3(t, n) == Approx(0).margin(1e-12));
  CHECK(dot3(t, b) == Approx(0).margin(1e-12));
  CHECK(dot3(n, b) == Approx(0).margin(1e-12));
  CHECK(n.z == 0);
  CHECK(b.z > 0);                               // up across the path
  CHECK(t.x * n.y - t.y * n.x == Approx(b.z));  // b = t x n
  // At rest (a hold) there is no direction of travel: east, north, up, and false.
  CHECK_FALSE(travelFrame({0, 0, 1e-4}, t, n, b));
  CHECK(n.x == 1);
  CHECK(b.y == 1);
  CHECK(t.z == 1);
  CHECK_FALSE(travelFrame({NAN, 0, 0}, t, n, b));  // a broken velocity gives the world box
}

TEST_CASE(
    "the travel frame in float, as a float board's controller builds it, is the double "
    "frame within 1e-6 on every axis",
    "[route][path_frame]") {
  // Velocities of every direction and of speeds from a crawl to 80 m/s, the vertical ones too.
  double worst = 0;
  int moving = 0;
  for (int i = 0; i < 24; ++i) {
    for (int j = -6; j <= 6; ++j) {
      for (const double speed : {2e-3, 0.3, 5.0, 31.7, 80.0}) {
        const double heading = i * 2 * 3.14159265358979 / 24, climb = j * 3.14159265358979 / 12;
        const airtube::route::Point3 v{speed * std::cos(climb) * std::cos(heading),
                                       speed * std::cos(climb) * std::sin(heading),
                                       speed * std::sin(climb)};
        airtube::route::Point3 t, n, b;
        const bool moving_d = airtube::route::travelFrame(v, t, n, b);
        airtube::route::Direction3<float> tf, nf, bf;
        const bool moving_f = airtube::route::travelFrameIn<float>(
            {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)}, tf, nf,
            bf);
        REQUIRE(moving_f == moving_d);
        moving += moving_d ? 1 : 0;
        const double errors[] = {t.x - tf.x, t.y - tf.y, t.z - tf.z, n.x - nf.x, n.y - nf.y,
                                 n.z - nf.z, b.x - bf.x, b.y - bf.y, b.z - bf.z};
        for (const double e : errors) worst = std::fmax(worst, std::fabs(e));
      }
    }
  }
  INFO("largest difference " << worst);
  CHECK(moving == 24 * 13 * 5);
  CHECK(worst < 1e-6);
}
