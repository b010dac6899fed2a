// The walk along a progress piece in the controller's precision (route/path_walker.hpp): the
// limits, points and tangents a window's stages get from it, against the double path it walks.
// In float the error stated in the header: positions within 0.1 mm of the double path, tangents
// within 1e-6, the braking envelope within 0.1 mm/s, on routes tens of kilometres from the origin.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "airtube/firmware/route/path_walker.hpp"
#include "airtube/firmware/route/progress_path.hpp"
#include "test_routes.hpp"

using namespace airtube::route;

namespace {

/// Far from the frame's origin, as the bay route's stops are (tens of km), with a turn in the
/// cruise, a climb over a hill and a short last leg.
RouteDescription farRoute() {
  RouteDescription d;
  d.num_stops = 3;
  d.stop[0] = {-21000, 14000, 0};
  d.stop[1] = {9000, -16000, 0};
  d.stop[2] = {9400, -16300, 0};
  std::strcpy(d.stop_name[0], "far west");
  std::strcpy(d.stop_name[1], "far east");
  std::strcpy(d.stop_name[2], "next door");
  d.num_via[1] = 2;
  d.via[1][0] = {-5000, 9000, 150};
  d.via[1][1] = {2000, -9000, 90};
  d.limits.cruise_speed_mps = 50;
  d.limits.dwell_s = 10;
  return d;
}

struct Errors {
  double position_m = 0, tangent = 0, v_brake_mps = 0, accel_mps2 = 0;
  int stages = 0;
};

/// Windows anchored every `anchor_step_m` along every piece, each walked over a horizon's
/// stages (forward, then one stage back), against sample() and limitsAt() in double.
template <typename Scalar>
Errors walkAgainstDouble(const ProgressPath& path, double anchor_step_m) {
  Errors e;
  for (int i = 0; i < path.numPieces(); ++i) {
    const double length = path.piece(i).length_m;
    for (double sigma0 = 0; sigma0 <= length + anchor_step_m; sigma0 += anchor_step_m) {
      PathWalker<Scalar> walk;
      REQUIRE(walk.begin(path, i, sigma0));
      const double anchor_sigma = walk.anchorSigmaM();
      // 36 stages spread over up to 140 m (a horizon at 40 m/s), then a step back.
      double ds_list[38];
      for (int k = 0; k <= 35; ++k) ds_list[k] = 4.0 * k;
      ds_list[36] = 70.0;
      ds_list[37] = -3.0;
      for (double ds : ds_list) {
        typename PathWalker<Scalar>::Vector3 position, tangent;
        Scalar v_brake = 0, accel = 0;
        walk.point(Scalar(ds), position, tangent);
        walk.limits(Scalar(ds), v_brake, accel);
        // The double path at the abscissa the walker was asked for (its own rounding of ds).
        const double sigma = anchor_sigma + double(Scalar(ds));
        const PieceSample s = path.sample(i, sigma);
        double v_ref = 0, a_ref = 0;
        path.limitsAt(i, sigma, v_ref, a_ref);
        const Point3& a = walk.anchor();
        e.position_m =
            std::max({e.position_m, std::fabs(a.x + double(position(0)) - s.position_m.x),
                      std::fabs(a.y + double(position(1)) - s.position_m.y),
                      std::fabs(a.z + double(position(2)) - s.position_m.z)});
        e.tangent = std::max({e.tangent, std::fabs(double(tangent(0)) - s.tangent.x),
                              std::fabs(double(tangent(1)) - s.tangent.y),
                              std::fabs(double(tangent(2)) - s.tangent.z)});
        e.v_brake_mps = std::max(e.v_brake_mps, std::fabs(double(v_brake) - v_ref));
        e.accel_mps2 = std::max(e.accel_mps2, std::fabs(double(accel) - a_ref));
        ++e.stages;
      }
    }
  }
  return e;
}

void checkRoute(const RouteDescription& description, double blend_deviation_m) {
  static RoutePlan plan;
  REQUIRE(plan.build(description) == PlanError::kOk);
  ProgressLimits limits;
  limits.blend_deviation_m = blend_deviation_m;
  static ProgressPath path;
  REQUIRE(path.build(plan, limits, 0.85 * 0.9));
  const Errors in_double = walkAgainstDouble<double>(path, 9.7);
  INFO("double: position " << in_double.position_m << " m, tangent " << in_double.tangent
                           << ", envelope " << in_double.v_brake_mps << " m/s over "
                           << in_double.stages << " stages");
  CHECK(in_double.stages > 1000);
  CHECK(in_double.position_m < 1e-8);
  CHECK(in_double.tangent < 1e-12);
  CHECK(in_double.v_brake_mps < 1e-9);
  CHECK(in_double.accel_mps2 < 1e-12);
  const Errors in_float = walkAgainstDouble<float>(path, 9.7);
  INFO("float: position " << in_float.position_m << " m, tangent " << in_float.tangent
                          << ", envelope " << in_float.v_brake_mps << " m/s");
  CHECK(in_float.position_m < 1e-4);
  CHECK(in_float.tangent < 1e-6);
  CHECK(in_float.v_brake_mps < 1e-4);
  CHECK(in_float.accel_mps2 < 1e-6);
}

}  // namespace

TEST_CASE(
    "the walk along a piece gives the double path's limits and points, in float within "
    "0.1 mm and 0.1 mm/s",
    "[route][progress]") {
  SECTION("the two-leg route, corners blended") {
    checkRoute(airtube::testing::twoLegTestRoute(), 4.0);
  }
  SECTION("tens of kilometres from the origin, corners blended") {
    checkRoute(farRoute(), 4.0);
  }
  SECTION("no blends: the corners above the stops flown through rest") {
    checkRoute(farRoute(), 0.0);
  }
}

TEST_CASE("the walk refuses a piece the path does not have", "[route][progress]") {
  static RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == PlanError::kOk);
  static ProgressPath path;
  PathWalker<float> walk;
  CHECK_FALSE(walk.begin(path, 0, 0.0));  // not built
  REQUIRE(path.build(plan, ProgressLimits{}, 0.85));
  CHECK(walk.begin(path, 1, 0.0));
  CHECK_FALSE(walk.begin(path, 2, 0.0));
  CHECK_FALSE(walk.begin(path, -1, 0.0));
  PathElement element;
  path.element(2, 0, element);
  CHECK(element.length_m == 0);
  CHECK(path.numElements(2) == 0);
}
