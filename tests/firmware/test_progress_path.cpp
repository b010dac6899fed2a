// The contouring controller's path: one piece a leg from the ground to the ground, parametrised
// by its length, its corners above the stops rounded within the allowed deviation, and a braking
// envelope that every limit ahead can be kept from.
#include <catch2/catch.hpp>
#include <cmath>

#include "airtube/firmware/route/path_frame.hpp"
#include "airtube/firmware/route/progress_path.hpp"
#include "test_routes.hpp"

using namespace airtube::route;

namespace {

double dist(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}
double dot3(const Point3& a, const Point3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/// The distance of p from the plan's path on leg `leg`.
double fromPlan(const RoutePlan& plan, int leg, const Point3& p) {
  PathPoint on;
  REQUIRE(closestPathPoint(plan, p, plan.takeoffTimeS(leg), plan.landingTimeS(leg + 1), on));
  return dist(on.position_m, p);
}

}  // namespace

TEST_CASE(
    "one piece a leg, from the ground at a stop to the ground at the next, arc-length "
    "parametrised and continuous",
    "[route][progress]") {
  static RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == PlanError::kOk);
  ProgressLimits limits;
  limits.blend_deviation_m = 4.0;
  static ProgressPath path;
  REQUIRE(path.build(plan, limits, 0.85));
  REQUIRE(path.numPieces() == 2);
  double total = 0;
  for (int i = 0; i < path.numPieces(); ++i) {
    const PathPiece& piece = path.piece(i);
    CHECK(piece.leg == i);
    CHECK(piece.start_stop == i);
    CHECK(piece.end_stop == i + 1);
    const Point3 start = path.sample(i, 0).position_m;
    const Point3 end = path.sample(i, piece.length_m).position_m;
    CHECK(dist(start, {plan.stop(i).x, plan.stop(i).y, 0}) < 1e-6);
    CHECK(dist(end, {plan.stop(i + 1).x, plan.stop(i + 1).y, 0}) < 1e-6);
    // Shorter than the plan's leg (the blends cut the corners), by little.
    total += piece.length_m;
    const double step = 0.5;
    Point3 last = start;
    double max_from_plan = 0;
    int hint = 0;
    for (double s = step; s <= piece.length_m; s += step) {
      const PieceSample p = path.sample(i, s);
      // A walk forward with a hint finds the same points and limits as a search from the start.
      const PieceSample hinted = path.sample(i, s, &hint);
      CHECK(hinted.position_m.x == p.position_m.x);
      CHECK(hinted.position_m.y == p.position_m.y);
      CHECK(hinted.position_m.z == p.position_m.z);
      CHECK(hinted.speed_limit_mps == p.speed_limit_mps);
      // Arc length: a chord of an element is at most its arc, and the corners are smooth.
      const double chord = dist(p.position_m, last);
      CHECK(chord <= step + 1e-6);
      CHECK(chord >= step * 0.999);
      CHECK(dot3(p.tangent, p.tangent) == Approx(1));
      // The tangent is the direction of travel.
      if (chord > 0) {
        const Point3 d{(p.position_m.x - last.x) / chord, (p.position_m.y - last.y) / chord,
                       (p.position_m.z - last.z) / chord};
        CHECK(dot3(d, p.tangent) > 0.999);
      }
      max_from_plan = std::max(max_from_plan, fromPlan(plan, i, p.position_m));
      CHECK(p.speed_limit_mps > 0);
      CHECK(p.speed_limit_mps <= 50 + 1e-9);
      last = p.position_m;
    }
    // Within the allowed deviation of the plan's path, and the corners are cut.
    CHECK(max_from_plan <= limits.blend_deviation_m + 1e-6);
    CHECK(max_from_plan > 0.5 * limits.blend_deviation_m);
  }
  CHECK(total < plan.pathLengthM());
  CHECK(total > plan.pathLengthM() - 40);
}

TEST_CASE(
    "the braking envelope: within the limits, zero at the stop, and every limit ahead "
    "reachable from it",
    "[route][progress]") {
  static RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == PlanError::kOk);
  for (double deviation : {0.0, 4.0}) {
    ProgressLimits limits;
    limits.blend_deviation_m = deviation;
    static ProgressPath path;
    const double share = 0.85;
    REQUIRE(path.build(plan, limits, share));
    const PathPiece& piece = path.piece(0);
    CHECK(path.brakingSpeedLimit(0, piece.length_m) == Approx(0).margin(1e-9));
    const double step = 0.25;
    for (double s = 0; s + step <= piece.length_m; s += step) {
      const double v1 = path.brakingSpeedLimit(0, s);
      const double v2 = path.brakingSpeedLimit(0, s + step);
      const PieceSample here = path.sample(0, s);
      CHECK(v1 <= here.speed_limit_mps + 1e-9);
      // From v1 the vehicle brakes to v2 within the step at the share of the limit.
      const double a_max =
          share * std::max(limits.longitudinal_accel_mps2, limits.vertical_accel_mps2);
      CHECK(v1 * v1 <= v2 * v2 + 2 * a_max * step + 1e-6);
    }
    // 2 cm below the top of the climb (100 m): with no blends the plan's own corner above the
    // stop is flown through rest; with them, at the blend's speed.
    const double near_top = path.brakingSpeedLimit(0, 100 - 0.02);
    if (deviation == 0) {
      CHECK(near_top <= std::sqrt(2 * share * limits.vertical_accel_mps2 * 0.02) + 1e-9);
    } else {
      CHECK(near_top > 1.0);
    }
  }
}

TEST_CASE("the path refuses limits out of range", "[route][progress]") {
  static RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == PlanError::kOk);
  static ProgressPath path;
  ProgressLimits good;
  CHECK(path.build(plan, good, 0.85));
  for (int bad = 0; bad < 6; ++bad) {
    ProgressLimits l = good;
    double share = 0.85;
    if (bad == 0) l.speed_mps = 0;
    if (bad == 1) l.longitudinal_accel_mps2 = NAN;
    if (bad == 2) l.jerk_mps3 = -1;
    if (bad == 3) l.blend_deviation_m = -1;
    if (bad == 4) share = 1.5;
    if (bad == 5) l.vertical_accel_mps2 = INFINITY;
    CHECK_FALSE(path.build(plan, l, share));
    CHECK(path.numPieces() == 0);
  }
  static RoutePlan empty;
  CHECK_FALSE(path.build(empty, good, 0.85));
}
