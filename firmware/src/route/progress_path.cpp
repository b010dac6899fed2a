#include "airtube/firmware/route/progress_path.hpp"

#include <cmath>

#include "point_math.hpp"

namespace airtube::route {

using namespace point_math;  // the route files' own vector helpers
namespace {

bool positiveFinite(double v) {
  return std::isfinite(v) && v > 0;
}

Point3 lineEnd(const Primitive& p) {
  return add(p.start, scale(p.dir, p.length_m));
}

/// A vertical line of the plan: up (+1) or down (-1).
bool verticalLine(const Primitive& p, double sign) {
  return p.kind == PrimitiveKind::kLine && p.dir.z * sign > 1 - 1e-9;
}

}  // namespace

double ProgressPath::accelLimit(double plan_accel_mps2, const Point3& t) const {
  const double horizontal = std::sqrt(t.x * t.x + t.y * t.y);
  const double vertical = std::fabs(t.z);
  double a = plan_accel_mps2 > 0 ? plan_accel_mps2 : limits_.longitudinal_accel_mps2;
  if (horizontal > 1e-9) a = minOf(a, limits_.longitudinal_accel_mps2 / horizontal);
  if (vertical > 1e-9) a = minOf(a, limits_.vertical_accel_mps2 / vertical);
  return a;
}

BlendArc ProgressPath::makeBlend(const Point3& vertex, const Point3& d1, const Point3& d2,
                                 double max_cut_m) const {
  BlendArc b;
  const double c = maxOf(-1.0, minOf(1.0, dot(d1, d2)));
  const double turn = std::acos(c);
  if (!(limits_.blend_deviation_m > 0) || turn < 1e-6 || turn > 3.1 || !(max_cut_m > 0)) return b;
  // The arc tangent to both lines passes within r (1 - cos(turn / 2)) of them.
  double r =
      minOf(limits_.blend_radius_max_m, limits_.blend_deviation_m / (1 - std::cos(turn / 2)));
  double cut = r * std::tan(turn / 2);
  if (cut > max_cut_m) {
    cut = max_cut_m;
    r = cut / std::tan(turn / 2);
  }
  Point3 n = sub(d2, scale(d1, c));
  n = scale(n, 1.0 / norm(n));
  b.radius_m = r;
  b.cut_m = cut;
  b.dir = d1;
  b.normal = n;
  b.start = sub(vertex, scale(d1, cut));
  b.length_m = r * turn;
  // Its turn is a normal acceleration v^2 / r: held to the smaller of the two comfort limits,
  // since the arc turns from vertical to level travel.
  const double a_normal = minOf(limits_.longitudinal_accel_mps2, limits_.vertical_accel_mps2);
  b.v_limit_mps = minOf(limits_.speed_mps, std::sqrt(a_normal * r));
  b.accel_mps2 = decel_share_ * minOf(accelLimit(0, d1), accelLimit(0, d2));
  return b;
}

bool ProgressPath::build(const RoutePlan& plan, const ProgressLimits& limits, double decel_share) {
  count_ = 0;
  plan_ = nullptr;
  if (!positiveFinite(limits.speed_mps) || !positiveFinite(limits.longitudinal_accel_mps2) ||
      !positiveFinite(limits.vertical_accel_mps2) || !positiveFinite(limits.jerk_mps3) ||
      !std::isfinite(limits.blend_deviation_m) || limits.blend_deviation_m < 0 ||
      !positiveFinite(limits.blend_radius_max_m) || !std::isfinite(decel_share) ||
      !(decel_share > 0) || decel_share > 1) {
    return false;
  }
  limits_ = limits;
  decel_share_ = decel_share;
  const int legs = plan.numStops() - 1;
  if (legs < 1 || legs > kMaxPieces) return false;
  plan_ = &plan;  // the element accessors below read it
  const bool ok = buildPieces(plan, legs);
  if (!ok) {
    count_ = 0;
    plan_ = nullptr;
  }
  return ok;
}

bool ProgressPath::buildPieces(const RoutePlan& plan, int legs) {
  int next = 0;  // the next primitive to look at
  for (int leg = 0; leg < legs; ++leg) {
    // The leg's lines and arcs: its climb, its cruise, its descent (the holds between skipped).
    int first = -1, last = -1;
    for (int i = next; i < plan.numPrimitives() && plan.primitive(i).leg <= leg; ++i) {
      if (plan.primitive(i).leg != leg || plan.primitive(i).kind == PrimitiveKind::kHold) continue;
      if (first < 0) first = i;
      last = i;
      next = i + 1;
    }
    if (first < 0 || last - first < 2) return false;
    PathPiece& p = pieces_[leg];
    p = PathPiece{};
    p.leg = leg;
    p.start_stop = leg;
    p.end_stop = leg + 1;
    p.climb = first;
    p.descent = last;
    // Between them only the cruise's lines and arcs (no hold inside a cruise).
    p.first_cruise = first + 1;
    while (plan.primitive(p.first_cruise).kind == PrimitiveKind::kHold) ++p.first_cruise;
    p.last_cruise = last - 1;
    while (plan.primitive(p.last_cruise).kind == PrimitiveKind::kHold) --p.last_cruise;
    const Primitive& climb = plan.primitive(p.climb);
    const Primitive& descent = plan.primitive(p.descent);
    const Primitive& c0 = plan.primitive(p.first_cruise);
    const Primitive& c1 = plan.primitive(p.last_cruise);
    if (!verticalLine(climb, 1) || !verticalLine(descent, -1) || p.first_cruise > p.last_cruise) {
      return false;
    }
    double cruise_length = 0;
    for (int j = p.climb; j <= p.descent; ++j) {
      const Primitive& q = plan.primitive(j);
      if (q.kind == PrimitiveKind::kHold) {
        if (j >= p.first_cruise && j <= p.last_cruise) return false;  // none inside a cruise
        continue;
      }
      // Accelerations planned at the share of the limit leave more of the tilt budget to the
      // drag: the same tilt limit allows a higher speed than the plan's own profile's.
      const double v = primitiveSpeedLimit(q, decel_share_ * q.accel_mps2, plan.limits());
      v_limit_mps_[j] = minOf(v < 0 ? q.v_limit_mps : v, limits_.speed_mps);
      // The braking limit along it, asked for every stage of every period: computed once.
      accel_mps2_[j] = decel_share_ * accelLimit(q.accel_mps2, q.dir);
      own_accel_mps2_[j] = accel_mps2_[j] / decel_share_;  // limitsAt's, computed as it would
      if (j < p.first_cruise || j > p.last_cruise) continue;
      cruise_start_m_[j] = cruise_length;
      cruise_length += q.length_m;
    }
    // The corners: only where a line meets a line (a cruise that starts or ends in an arc is
    // flown through rest there).
    const bool single = p.first_cruise == p.last_cruise;
    if (c0.kind == PrimitiveKind::kLine) {
      const double room = minOf(0.5 * climb.length_m, single ? 0.5 * c0.length_m : c0.length_m);
      p.top_of_climb = makeBlend(c0.start, climb.dir, c0.dir, room);
    }
    if (c1.kind == PrimitiveKind::kLine) {
      const double room = minOf(0.5 * descent.length_m, single ? 0.5 * c1.length_m : c1.length_m);
      p.top_of_descent = makeBlend(lineEnd(c1), c1.dir, descent.dir, room);
    }
    p.top_of_climb.v_limit_mps = minOf(p.top_of_climb.v_limit_mps,
                                       minOf(v_limit_mps_[p.climb], v_limit_mps_[p.first_cruise]));
    p.top_of_descent.v_limit_mps = minOf(
        p.top_of_descent.v_limit_mps, minOf(v_limit_mps_[p.descent], v_limit_mps_[p.last_cruise]));
    p.climb_accel_mps2 = decel_share_ * accelLimit(climb.accel_mps2, climb.dir);
    p.descent_accel_mps2 = decel_share_ * accelLimit(descent.accel_mps2, descent.dir);
    const double cut_a = p.top_of_climb.cut_m, cut_b = p.top_of_descent.cut_m;
    p.cruise_offset_m = climb.length_m - cut_a + p.top_of_climb.length_m - cut_a;
    p.length_m = p.cruise_offset_m + cruise_length - cut_b + p.top_of_descent.length_m +
                 descent.length_m - cut_b;
    // The braking envelope, backward from rest on the ground: each element's exit speed is what
    // the elements after it allow (the lower of their limit and their own braking reach).
    const int elements = elementCount(p);
    double v_after = 0;  // at the end of the element after the current one
    for (int e = elements - 1; e >= 0; --e) {
      double start = 0, length = 0;
      elementSpan(p, e, start, length);
      double v_limit = 0, accel = 0, unused = 0;
      elementLimits(p, e, v_limit, accel, unused);
      // Record this element's exit speed, then carry the envelope to its start.
      if (e == 0) p.exit_climb_mps = v_after;
      if (e == 1) p.exit_blend_climb_mps = v_after;
      if (e == elements - 2) p.exit_blend_descent_mps = v_after;
      if (e >= 2 && e <= elements - 3) exit_mps_[p.first_cruise + e - 2] = v_after;
      const double reach = std::sqrt(v_after * v_after + 2 * accel * length);
      // A blend of no length (no blend) is a corner flown through rest.
      const bool corner = (e == 1 || e == elements - 2) && length <= 0;
      v_after = corner ? 0.0 : minOf(v_limit, reach);
    }
    ++count_;
  }
  return true;
}

void ProgressPath::elementSpan(const PathPiece& p, int e, double& start_m, double& length_m) const {
  const int elements = elementCount(p);
  const Primitive& climb = plan_->primitive(p.climb);
  const double cut_a = p.top_of_climb.cut_m, cut_b = p.top_of_descent.cut_m;
  if (e == 0) {
    start_m = 0;
    length_m = climb.length_m - cut_a;
  } else if (e == 1) {
    start_m = climb.length_m - cut_a;
    length_m = p.top_of_climb.length_m;
  } else if (e < elements - 2) {
    const int j = p.first_cruise + e - 2;
    const double head = j == p.first_cruise ? cut_a : 0.0;
    const double tail = j == p.last_cruise ? cut_b : 0.0;
    start_m = p.cruise_offset_m + cruise_start_m_[j] + head;
    length_m = plan_->primitive(j).length_m - head - tail;
  } else if (e == elements - 2) {
    const Primitive& c1 = plan_->primitive(p.last_cruise);
    start_m = p.cruise_offset_m + cruise_start_m_[p.last_cruise] + c1.length_m - cut_b;
    length_m = p.top_of_descent.length_m;
  } else {
    start_m = p.length_m - (plan_->primitive(p.descent).length_m - cut_b);
    length_m = plan_->primitive(p.descent).length_m - cut_b;
  }
}

void ProgressPath::elementLimits(const PathPiece& p, int e, double& v_limit, double& accel,
                                 double& v_exit, double* own_accel) const {
  const int elements = elementCount(p);
  if (e == 0 || e == elements - 1) {
    v_limit = v_limit_mps_[e == 0 ? p.climb : p.descent];
    accel = e == 0 ? p.climb_accel_mps2 : p.descent_accel_mps2;
    v_exit = e == 0 ? p.exit_climb_mps : 0.0;
  } else if (e == 1 || e == elements - 2) {
    const BlendArc& b = e == 1 ? p.top_of_climb : p.top_of_descent;
    v_limit = b.v_limit_mps;
    accel = b.accel_mps2;
    v_exit = e == 1 ? p.exit_blend_climb_mps : p.exit_blend_descent_mps;
  } else {
    const int j = p.first_cruise + e - 2;
    v_limit = v_limit_mps_[j];
    accel = accel_mps2_[j];
    v_exit = exit_mps_[j];
    if (own_accel != nullptr) *own_accel = own_accel_mps2_[j];
    return;
  }
  if (own_accel != nullptr) *own_accel = accel / decel_share_;
}

int ProgressPath::numElements(int i) const {
  return plan_ != nullptr && i >= 0 && i < count_ ? elementCount(pieces_[i]) : 0;
}

void ProgressPath::element(int i, int e, PathElement& out) const {
  const int elements = numElements(i);
  if (elements == 0) {
    out = PathElement{};
    return;
  }
  elementOf(pieces_[i], e < 0 ? 0 : e >= elements ? elements - 1 : e, out);
}

void ProgressPath::elementOf(const PathPiece& p, int e, PathElement& out) const {
  out = PathElement{};
  const int elements = elementCount(p);
  elementSpan(p, e, out.start_m, out.length_m);
  elementLimits(p, e, out.v_limit_mps, out.accel_mps2, out.v_exit_mps, &out.own_accel_mps2);
  if (e == 1 || e == elements - 2) {
    const BlendArc& b = e == 1 ? p.top_of_climb : p.top_of_descent;
    if (b.radius_m > 0) {
      out.shape = PathElement::Shape::kArc;
      out.origin = add(b.start, scale(b.normal, b.radius_m));
      out.dir = b.dir;
      out.normal = b.normal;
      out.radius_m = b.radius_m;
      out.along_end_m = b.length_m;
      return;
    }
    // No blend: the corner itself (the end of the line before it).
    const Primitive& q = plan_->primitive(e == 1 ? p.climb : p.last_cruise);
    out.shape = PathElement::Shape::kPoint;
    out.origin = lineEnd(q);
    out.dir = q.dir;
    return;
  }
  // A line or arc of the plan, its start cut by a blend where one rounds the corner before it.
  int j = p.climb;
  if (e == elements - 1) {
    j = p.descent;
    out.along0_m = p.top_of_descent.cut_m;
  } else if (e >= 2) {
    j = p.first_cruise + e - 2;
    if (j == p.first_cruise) out.along0_m = p.top_of_climb.cut_m;
  }
  const Primitive& q = plan_->primitive(j);
  out.dir = q.dir;
  out.along_end_m = q.length_m;
  if (q.kind == PrimitiveKind::kLine) {
    out.shape = PathElement::Shape::kLine;
    out.origin = q.start;
  } else {
    out.shape = PathElement::Shape::kArc;
    out.origin = add(q.start, scale(q.normal, q.radius_m));
    out.normal = q.normal;
    out.radius_m = q.radius_m;
  }
}

void elementPoint(const PathElement& el, double s_m, Point3& position, Point3& tangent,
                  Point3* inward) {
  if (el.shape == PathElement::Shape::kPoint) {
    position = el.origin;
    tangent = el.dir;
    return;
  }
  const double along = maxOf(0.0, minOf(el.along_end_m, el.along0_m + s_m));
  if (el.shape == PathElement::Shape::kLine) {
    position = add(el.origin, scale(el.dir, along));
    tangent = el.dir;
    return;
  }
  const double angle = along / el.radius_m;
  const double c = std::cos(angle), sn = std::sin(angle);
  position =
      add(el.origin, add(scale(el.normal, -el.radius_m * c), scale(el.dir, el.radius_m * sn)));
  tangent = add(scale(el.normal, sn), scale(el.dir, c));
  if (inward != nullptr) *inward = sub(scale(el.normal, c), scale(el.dir, sn));
}

int ProgressPath::elementHolding(int i, double sigma_m) const {
  if (numElements(i) == 0) return 0;
  const PathPiece& p = pieces_[i];
  double start = 0, length = 0;
  return findElement(p, maxOf(0.0, minOf(p.length_m, sigma_m)), start, length);
}

int ProgressPath::findElement(const PathPiece& p, double sigma_m, double& start_m, double& length_m,
                              int* hint) const {
  const int elements = elementCount(p);
  // The elements are contiguous: at or past the start of the hinted one, none before it holds
  // the point, and the search may begin there (the same element as from the first).
  int first = 0;
  if (hint != nullptr && *hint > 0 && *hint < elements) {
    elementSpan(p, *hint, start_m, length_m);
    if (sigma_m >= start_m) first = *hint;
  }
  for (int e = first; e < elements; ++e) {
    elementSpan(p, e, start_m, length_m);
    // At an element's end (within 1 mm) the next one holds the point: a corner flown through
    // rest is left from its far side, where the envelope allows a speed again.
    if (sigma_m < start_m + length_m - 1e-3 || e + 1 == elements) {
      if (hint != nullptr) *hint = e;
      return e;
    }
  }
  return elements - 1;  // not reached: the loop returns at its last element
}

PieceSample ProgressPath::sample(int i, double sigma_m, int* hint) const {
  PieceSample out;
  if (plan_ == nullptr || i < 0 || i >= count_) return out;
  const PathPiece& p = pieces_[i];
  const double sigma = maxOf(0.0, minOf(p.length_m, sigma_m));
  double start = 0, length = 0;
  PathElement el;
  elementOf(p, findElement(p, sigma, start, length, hint), el);
  elementPoint(el, maxOf(0.0, minOf(length, sigma - start)), out.position_m, out.tangent);
  out.speed_limit_mps = el.v_limit_mps;
  out.accel_limit_mps2 = el.own_accel_mps2;
  return out;
}

double ProgressPath::brakingSpeedLimit(int i, double sigma_m) const {
  double v_brake = 0, accel_limit = 0;
  limitsAt(i, sigma_m, v_brake, accel_limit);
  return v_brake;
}

void ProgressPath::limitsAt(int i, double sigma_m, double& v_brake_mps, double& accel_limit_mps2,
                            int* hint) const {
  v_brake_mps = accel_limit_mps2 = 0;
  if (plan_ == nullptr || i < 0 || i >= count_) return;
  const PathPiece& p = pieces_[i];
  const double sigma = maxOf(0.0, minOf(p.length_m, sigma_m));
  double start = 0, length = 0;
  const int e = findElement(p, sigma, start, length, hint);
  double v_limit = 0, accel = 0, v_exit = 0;
  elementLimits(p, e, v_limit, accel, v_exit, &accel_limit_mps2);  // its own: sample()'s
  const double to_end = maxOf(0.0, start + length - sigma);
  const double reach_squared = v_exit * v_exit + 2 * accel * to_end;
  // Far from the element's end the braking bound is well above the element's limit: the square
  // root (software on a float board) is skipped only where the margin puts the minimum beyond
  // doubt, so the result is the same to the bit.
  v_brake_mps = v_limit * v_limit < reach_squared * (1 - 1e-9)
                    ? v_limit
                    : minOf(v_limit, std::sqrt(reach_squared));
}

}  // namespace airtube::route
