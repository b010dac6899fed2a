#include "airtube/firmware/route/path_frame.hpp"

#include <cmath>

#include "point_math.hpp"

namespace airtube::route {

using namespace point_math;  // the route files' own vector helpers
namespace {

/// Closest points this close count as equally close (m).
constexpr double kSameDistanceM = 1e-3;

/// How far (s) time t lies outside primitive p's interval (0 inside it).
double timeGap(const Primitive& p, double t) {
  const double end = p.t_start_s + p.duration_s;
  return t < p.t_start_s ? p.t_start_s - t : (t > end ? t - end : 0.0);
}

/// The closest point of one line or arc to q: its distance along the primitive and the point.
/// Lines: start + s dir. Arcs: center + r (-n cos(s/r) + dir sin(s/r)).
void closestOn(const Primitive& p, const Point3& q, double& s_along, Point3& point,
               Point3& tangent) {
  if (p.kind == PrimitiveKind::kLine) {
    s_along = maxOf(0.0, minOf(p.length_m, dot(sub(q, p.start), p.dir)));
    point = add(p.start, scale(p.dir, s_along));
    tangent = p.dir;
    return;
  }
  const Point3 w = sub(q, p.center);
  const double a = -dot(w, p.normal), b = dot(w, p.dir);  // in the arc's plane
  const double sweep = p.length_m / p.radius_m;
  auto at = [&](double angle) {
    return add(p.center, add(scale(p.normal, -p.radius_m * std::cos(angle)),
                             scale(p.dir, p.radius_m * std::sin(angle))));
  };
  double phi = std::atan2(b, a);
  if (phi < 0 || phi > sweep) {  // outside the arc's angle: the nearer of its two ends
    phi = norm(sub(q, p.start)) <= norm(sub(q, at(sweep))) ? 0.0 : sweep;
  }
  s_along = phi * p.radius_m;
  point = at(phi);
  tangent = add(scale(p.normal, std::sin(phi)), scale(p.dir, std::cos(phi)));
}

}  // namespace

bool closestPathPoint(const RoutePlan& plan, const Point3& q_m, double t_from_s, double t_to_s,
                      PathPoint& out) {
  double best = -1, best_gap = 0, s_before = 0;
  for (int i = 0; i < plan.numPrimitives(); ++i) {
    const Primitive& p = plan.primitive(i);
    const double s_start = s_before;
    s_before += p.length_m;
    if (p.kind == PrimitiveKind::kHold) continue;
    if (p.t_start_s + p.duration_s < t_from_s || p.t_start_s > t_to_s) continue;
    double s_along = 0;
    Point3 point, tangent;
    closestOn(p, q_m, s_along, point, tangent);
    const double d = norm(sub(q_m, point));
    // Ties (the same place twice: a stop's landing descent and its take-off climb are one
    // vertical line) go to the primitive flown nearest the window's middle.
    const double t_gap = timeGap(p, 0.5 * (t_from_s + t_to_s));
    if (best < 0 || d < best - kSameDistanceM || (d <= best + kSameDistanceM && t_gap < best_gap)) {
      best = d;
      best_gap = t_gap;
      out.s_m = s_start + s_along;
      out.primitive = i;
      out.position_m = point;
      out.tangent = tangent;
      frameForTangent(tangent, out.normal, out.binormal);
    }
  }
  return best >= 0;
}

void frameForTangent(const Point3& tangent, Point3& normal, Point3& binormal) {
  Direction3<double> n, b;
  frameForTangentIn<double>({tangent.x, tangent.y, tangent.z}, n, b);
  normal = {n.x, n.y, n.z};
  binormal = {b.x, b.y, b.z};
}

bool travelFrame(const Point3& velocity_mps, Point3& tangent, Point3& normal, Point3& binormal) {
  Direction3<double> t, n, b;
  const bool moving =
      travelFrameIn<double>({velocity_mps.x, velocity_mps.y, velocity_mps.z}, t, n, b);
  tangent = {t.x, t.y, t.z};
  normal = {n.x, n.y, n.z};
  binormal = {b.x, b.y, b.z};
  return moving;
}

PathOffset offsetInFrame(const PathPoint& p, const Point3& q_m) {
  const Point3 d = sub(q_m, p.position_m);
  return {dot(d, p.tangent), dot(d, p.normal), dot(d, p.binormal)};
}

}  // namespace airtube::route
