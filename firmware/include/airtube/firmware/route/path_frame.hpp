#pragma once
/// @file
/// The path's own frame (the seed paper's future work, section 7): a point of the route described
/// by its curvilinear abscissa along the path and its displacement across it, instead of its
/// distance from a timed reference point.
///
/// The frame at a path point: the unit tangent t (the direction of travel), the normal n, and
/// the binormal b = t x n. The Serret-Frenet normal (toward the centre of curvature) is not
/// defined on the plan's straight lines and flips sign between left and right turns, so the
/// normal used here is the horizontal one to the left of the travel, n = normalise(z x t): on a
/// level arc it is the Frenet normal up to its sign, on a line it continues it, and b is then
/// "up" across the path. On a vertical segment (take-off, landing) the horizontal plane is the
/// normal plane: n is east and b = t x n, so lateral is east and vertical is north there.
/// Holds (a vehicle resting or hovering at a point) have no direction and no frame.

#include <cmath>

#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::route {

/// The path point closest to a query, with the frame there.
struct PathPoint {
  double s_m = 0;  ///< abscissa: path length from the start of the route to this point
  int primitive = -1;
  Point3 position_m, tangent, normal, binormal;
};

/// A point's coordinates in a path point's frame.
struct PathOffset {
  double along_m = 0;     ///< along the tangent (about 0 at the closest point of a primitive)
  double lateral_m = 0;   ///< along the normal: left of the travel positive
  double vertical_m = 0;  ///< along the binormal: above the path positive on level flight
};

/// The closest point to `q_m` on the lines and arcs of `plan` whose time interval overlaps
/// [t_from_s, t_to_s] (a window around the current reference: the route may pass the same place
/// twice; where two are equally close, the one flown nearest the window's middle). False when no
/// line or arc is in the window. O(primitives), bounded by kMaxPrimitives.
[[nodiscard]] bool closestPathPoint(const RoutePlan& plan, const Point3& q_m, double t_from_s,
                                    double t_to_s, PathPoint& out);

/// The normal and binormal of the frame of a unit tangent (as described above).
void frameForTangent(const Point3& tangent, Point3& normal, Point3& binormal);

/// Below this speed (m/s) a reference point has no direction of travel: the route holds there.
inline constexpr double kTravelFrameMinSpeedMps = 1e-3;
/// Below this horizontal length of the tangent a segment counts as vertical.
inline constexpr double kVerticalTangent = 1e-6;

/// A direction in the precision T: the frame's formulas below are written once and compiled
/// in double (the plan, the simulator, the reports) and in float (the controller of a float
/// board, whose FPU has no double).
template <typename T>
struct Direction3 {
  T x, y, z;
};

/// frameForTangent in the precision T.
template <typename T>
void frameForTangentIn(const Direction3<T>& t, Direction3<T>& normal, Direction3<T>& binormal) {
  const T h = std::sqrt(t.x * t.x + t.y * t.y);
  normal = h > T(kVerticalTangent) ? Direction3<T>{-t.y / h, t.x / h, T(0)}
                                   : Direction3<T>{T(1), T(0), T(0)};
  const Direction3<T>& n = normal;
  binormal = {t.y * n.z - t.z * n.y, t.z * n.x - t.x * n.z, t.x * n.y - t.y * n.x};
}

/// travelFrame in the precision T.
template <typename T>
[[nodiscard]] bool travelFrameIn(const Direction3<T>& velocity_mps, Direction3<T>& tangent,
                                 Direction3<T>& normal, Direction3<T>& binormal) {
  const Direction3<T>& v = velocity_mps;
  const T speed = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  if (!(speed > T(kTravelFrameMinSpeedMps))) {
    normal = {T(1), T(0), T(0)};
    binormal = {T(0), T(1), T(0)};
    tangent = {T(0), T(0), T(1)};
    return false;
  }
  const T inverse = T(1) / speed;
  tangent = {v.x * inverse, v.y * inverse, v.z * inverse};
  frameForTangentIn(tangent, normal, binormal);
  return true;
}

/// The frame of the direction of travel at a reference velocity (the MPC's path-frame tube).
/// False, and east, north, up as normal, binormal, tangent, when the speed is below
/// kTravelFrameMinSpeedMps.
[[nodiscard]] bool travelFrame(const Point3& velocity_mps, Point3& tangent, Point3& normal,
                               Point3& binormal);

/// `q_m` in the frame of `p`.
PathOffset offsetInFrame(const PathPoint& p, const Point3& q_m);

}  // namespace airtube::route
