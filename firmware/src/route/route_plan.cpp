#include "airtube/firmware/route/route_plan.hpp"

#include <cmath>

#include "airtube/firmware/units.hpp"
#include "point_math.hpp"

namespace airtube::route {

using namespace point_math;  // the route files' own vector helpers
namespace {

/// Points closer than this are the same point (a zero-length leg or segment).
constexpr double kSamePointM = 1.0;

/// Horizontal specific force (m/s^2) the rotors must give at ground speed s along the unit
/// direction d: against the drag of the airspeed in the forecast wind, plus the acceleration
/// along the track at its worse sign, plus s^2 * curvature sideways (an arc; added in full, an
/// upper bound whatever its direction). The tilt it needs is atan(force / g).
double horizontalForceNeeded(double s, const Point3& d, double accel_mps2, double curvature_1pm,
                             const PlanLimits& lim) {
  const double ax = s * d.x - lim.forecast_wind_east_mps;
  const double ay = s * d.y - lim.forecast_wind_north_mps;
  const double az = s * d.z;
  const double airspeed = std::sqrt(ax * ax + ay * ay + az * az);
  const double drag_x = lim.drag_per_mass_1pm * airspeed * ax;
  const double drag_y = lim.drag_per_mass_1pm * airspeed * ay;
  double worst = 0;
  for (int sign = -1; sign <= 1; sign += 2) {
    const double hx = drag_x + sign * accel_mps2 * d.x;
    const double hy = drag_y + sign * accel_mps2 * d.y;
    worst = maxOf(worst, std::sqrt(hx * hx + hy * hy));
  }
  return worst + s * s * curvature_1pm;
}

/// The highest speed up to `cap` such that every speed from rest to it keeps the tilt needed
/// (horizontalForceNeeded) within the limit less its margin: the plan passes through all of
/// them. A scan of kTiltScanSteps speeds, then bisection at the first one that fails. Returns
/// -1 when even hovering fails (the wind alone is too strong); `cap` with no tilt limit.
constexpr int kTiltScanSteps = 200;
constexpr int kTiltBisections = 40;
double tiltSpeedLimit(const Point3& d, double accel_mps2, double curvature_1pm, double cap,
                      const PlanLimits& lim) {
  if (lim.tilt_limit_deg <= 0) return cap;
  const double budget =
      lim.gravity_mps2 * std::tan((lim.tilt_limit_deg - lim.tilt_margin_deg) * kPi / 180);
  auto ok = [&](double s) {
    return horizontalForceNeeded(s, d, accel_mps2, curvature_1pm, lim) <= budget;
  };
  if (!ok(0)) return -1;
  double good = 0;
  for (int i = 1; i <= kTiltScanSteps; ++i) {
    const double s = cap * i / kTiltScanSteps;
    if (!ok(s)) {
      double bad = s;
      for (int b = 0; b < kTiltBisections; ++b) {
        const double mid = 0.5 * (good + bad);
        if (ok(mid)) {
          good = mid;
        } else {
          bad = mid;
        }
      }
      return good;
    }
    good = s;
  }
  return cap;
}

/// Speed limit of a straight piece with unit direction d: the cruise speed, the climb limit
/// on its vertical component, and the tilt limit (tiltSpeedLimit). -1: the wind is too strong.
double lineSpeedLimit(const Point3& d, double accel_mps2, const PlanLimits& limits) {
  double v = limits.cruise_speed_mps;
  const double climb_share = std::fabs(d.z);
  if (climb_share > 1e-9) v = minOf(v, limits.max_climb_mps / climb_share);
  return tiltSpeedLimit(d, accel_mps2, 0.0, v, limits);
}

/// Speed limit of an arc of radius r from tangent d1 to tangent d2: the turn's lateral
/// acceleration (the bank angle), and the tilt at both ends (tiltSpeedLimit with the turn's
/// curvature). -1: the wind is too strong.
double arcSpeedLimit(const Point3& d1, const Point3& d2, double radius_m, double accel_mps2,
                     const PlanLimits& limits) {
  const double lateral_accel = limits.gravity_mps2 * std::tan(limits.bank_angle_deg * kPi / 180);
  double v = std::sqrt(lateral_accel * radius_m);
  const Point3* tangents[2] = {&d1, &d2};
  for (const Point3* d : tangents) {
    const double v_line = lineSpeedLimit(*d, accel_mps2, limits);
    if (v_line < 0) return -1;
    v = minOf(v, tiltSpeedLimit(*d, accel_mps2, 1.0 / radius_m, v_line, limits));
  }
  return v;
}

}  // namespace

double primitiveSpeedLimit(const Primitive& p, double accel_mps2, const PlanLimits& limits) {
  if (p.kind == PrimitiveKind::kHold) return 0;
  if (p.kind == PrimitiveKind::kLine) return lineSpeedLimit(p.dir, accel_mps2, limits);
  const double sweep = p.length_m / p.radius_m;
  const Point3 end_dir = add(scale(p.dir, std::cos(sweep)), scale(p.normal, std::sin(sweep)));
  return arcSpeedLimit(p.dir, end_dir, p.radius_m, accel_mps2, limits);
}

bool landedAt(const Point3& stop, const Point3& position_m, const Point3& velocity_mps,
              double tolerance_m, double max_speed_mps) {
  return norm(sub(position_m, stop)) <= tolerance_m && norm(velocity_mps) <= max_speed_mps;
}

bool touchedDownAt(const Point3& stop, const Point3& position_m, const Point3& velocity_mps,
                   double tolerance_m, double box_half_m, double max_speed_mps) {
  if (landedAt(stop, position_m, velocity_mps, tolerance_m, max_speed_mps)) return true;
  return position_m.z <= kTouchdownHeightM && norm(velocity_mps) <= max_speed_mps &&
         std::fabs(position_m.x - stop.x) <= box_half_m &&
         std::fabs(position_m.y - stop.y) <= box_half_m;
}

const char* toString(PlanError error) {
  switch (error) {
    case PlanError::kOk:
      return "ok";
    case PlanError::kTooFewStops:
      return "a route needs at least two stops";
    case PlanError::kTooManyStops:
      return "more stops than the firmware's capacity (16)";
    case PlanError::kTooManyViaPoints:
      return "more via points on one leg than the capacity (16)";
    case PlanError::kNotFinite:
      return "a coordinate or limit is not finite";
    case PlanError::kBadLimit:
      return "a speed, acceleration, altitude or time is not positive";
    case PlanError::kDuplicateStop:
      return "two consecutive points of the route coincide";
    case PlanError::kTooManyPrimitives:
      return "the plan needs more than 256 primitives";
    case PlanError::kWindTooStrong:
      return "the forecast wind alone needs more tilt than the limit less its margin";
  }
  return "unknown plan error";
}

PlanError RoutePlan::addPrimitive(const Primitive& prim) {
  if (count_ >= kMaxPrimitives) return PlanError::kTooManyPrimitives;
  primitives_[count_++] = prim;
  return PlanError::kOk;
}

PlanError RoutePlan::addHold(const Point3& at, double duration_s, int leg) {
  if (duration_s <= 0) return PlanError::kOk;
  Primitive hold;
  hold.kind = PrimitiveKind::kHold;
  hold.leg = static_cast<std::int16_t>(leg);
  hold.start = at;
  hold.t_start_s = duration_s_;
  hold.duration_s = duration_s;
  duration_s_ += duration_s;
  return addPrimitive(hold);
}

PlanError RoutePlan::addPiece(const Point3* points, int count, double corner_radius_m,
                              double accel_mps2, int leg, const PlanLimits& limits) {
  const int first = count_;
  // Tangent length at each interior vertex (how far before it the arc starts).
  double tangent[kMaxViaPerLeg + 2] = {};
  double radius[kMaxViaPerLeg + 2] = {};
  Point3 dir[kMaxViaPerLeg + 2];
  double len[kMaxViaPerLeg + 2];
  for (int j = 0; j + 1 < count; ++j) {
    const Point3 d = sub(points[j + 1], points[j]);
    len[j] = norm(d);
    if (len[j] < kSamePointM) return PlanError::kDuplicateStop;
    dir[j] = scale(d, 1.0 / len[j]);
  }
  for (int j = 1; j + 1 < count; ++j) {
    const double c = maxOf(-1.0, minOf(1.0, dot(dir[j - 1], dir[j])));
    const double turn = std::acos(c);
    if (turn < 1e-6 || corner_radius_m <= 0) continue;
    // Half of each neighbouring segment is available to the arc, so that arcs never overlap.
    const double t_wanted = corner_radius_m * std::tan(turn / 2);
    const double t_max = 0.5 * minOf(len[j - 1], len[j]);
    tangent[j] = minOf(t_wanted, t_max);
    radius[j] = tangent[j] / std::tan(turn / 2);
  }
  for (int j = 0; j + 1 < count; ++j) {
    // The straight part of segment j.
    Primitive line;
    line.kind = PrimitiveKind::kLine;
    line.leg = static_cast<std::int16_t>(leg);
    line.dir = dir[j];
    line.start = add(points[j], scale(dir[j], tangent[j]));
    line.length_m = len[j] - tangent[j] - tangent[j + 1];
    line.v_limit_mps = lineSpeedLimit(dir[j], accel_mps2, limits);
    if (line.v_limit_mps < 0) return PlanError::kWindTooStrong;
    if (line.length_m > 1e-6) {
      const PlanError e = addPrimitive(line);
      if (e != PlanError::kOk) return e;
    }
    // The arc at vertex j + 1.
    if (j + 2 < count && tangent[j + 1] > 0) {
      const Point3& d1 = dir[j];
      const Point3& d2 = dir[j + 1];
      Point3 n = sub(d2, scale(d1, dot(d1, d2)));
      n = scale(n, 1.0 / norm(n));
      Primitive arc;
      arc.kind = PrimitiveKind::kArc;
      arc.leg = static_cast<std::int16_t>(leg);
      arc.radius_m = radius[j + 1];
      arc.dir = d1;
      arc.normal = n;
      arc.start = sub(points[j + 1], scale(d1, tangent[j + 1]));
      arc.center = add(arc.start, scale(n, arc.radius_m));
      arc.length_m = arc.radius_m * std::acos(maxOf(-1.0, minOf(1.0, dot(d1, d2))));
      // The turn's own tilt: at the arc's speed limit, v^2 / r is the bank angle's share.
      arc.v_limit_mps = arcSpeedLimit(d1, d2, arc.radius_m, accel_mps2, limits);
      if (arc.v_limit_mps < 0) return PlanError::kWindTooStrong;
      const PlanError e = addPrimitive(arc);
      if (e != PlanError::kOk) return e;
    }
  }
  profilePiece(first, count_ - 1, accel_mps2);
  return PlanError::kOk;
}

void RoutePlan::profilePiece(int first, int last, double accel_mps2) {
  // Junction speeds: zero at both ends; the lower neighbouring limit inside; then what the
  // acceleration limit allows, forward and backward.
  const int m = last - first + 1;
  double v[kMaxPrimitives + 1];
  v[0] = 0;
  v[m] = 0;
  for (int j = 1; j < m; ++j) {
    v[j] = minOf(primitives_[first + j - 1].v_limit_mps, primitives_[first + j].v_limit_mps);
  }
  for (int j = 1; j < m; ++j) {
    v[j] = minOf(v[j], std::sqrt(v[j - 1] * v[j - 1] +
                                 2 * accel_mps2 * primitives_[first + j - 1].length_m));
  }
  for (int j = m - 1; j >= 1; --j) {
    v[j] = minOf(v[j],
                 std::sqrt(v[j + 1] * v[j + 1] + 2 * accel_mps2 * primitives_[first + j].length_m));
  }
  for (int j = 0; j < m; ++j) {
    Primitive& p = primitives_[first + j];
    const double a = accel_mps2, len = p.length_m;
    p.accel_mps2 = a;
    p.v_in_mps = v[j];
    p.v_out_mps = v[j + 1];
    double peak = std::sqrt((2 * a * len + v[j] * v[j] + v[j + 1] * v[j + 1]) / 2);
    peak = minOf(peak, p.v_limit_mps);
    peak = maxOf(peak, maxOf(v[j], v[j + 1]));  // rounding only
    p.v_peak_mps = peak;
    const double s_acc = (peak * peak - v[j] * v[j]) / (2 * a);
    const double s_dec = (peak * peak - v[j + 1] * v[j + 1]) / (2 * a);
    const double s_cruise = maxOf(0.0, len - s_acc - s_dec);
    p.t_accel_s = (peak - v[j]) / a;
    p.t_cruise_s = peak > 0 ? s_cruise / peak : 0;
    p.duration_s = p.t_accel_s + p.t_cruise_s + (peak - v[j + 1]) / a;
    p.t_start_s = duration_s_;
    duration_s_ += p.duration_s;
    path_length_m_ += len;
  }
}

PlanError RoutePlan::build(const RouteDescription& route) {
  count_ = 0;
  limits_ = PlanLimits{};
  duration_s_ = 0;
  path_length_m_ = 0;
  num_stops_ = 0;
  const PlanLimits& lim = route.limits;
  if (route.num_stops < 2) return PlanError::kTooFewStops;
  if (route.num_stops > kMaxStops) return PlanError::kTooManyStops;
  const double limit_values[] = {lim.cruise_altitude_m,
                                 lim.cruise_speed_mps,
                                 lim.max_accel_mps2,
                                 lim.max_climb_mps,
                                 lim.vertical_accel_mps2,
                                 lim.bank_angle_deg,
                                 lim.gravity_mps2,
                                 lim.settle_s,
                                 lim.dwell_s,
                                 lim.drag_per_mass_1pm,
                                 lim.forecast_wind_east_mps,
                                 lim.forecast_wind_north_mps,
                                 lim.tilt_limit_deg,
                                 lim.tilt_margin_deg};
  for (double value : limit_values) {
    if (!std::isfinite(value)) return PlanError::kNotFinite;
  }
  if (lim.cruise_altitude_m <= 0 || lim.cruise_speed_mps <= 0 || lim.max_accel_mps2 <= 0 ||
      lim.max_climb_mps <= 0 || lim.vertical_accel_mps2 <= 0 || lim.bank_angle_deg <= 0 ||
      lim.bank_angle_deg >= 80 || lim.gravity_mps2 <= 0 || lim.settle_s < 0 || lim.dwell_s < 0) {
    return PlanError::kBadLimit;
  }
  // The speed plan's inputs: a drag of more than 0.1 / m (a 50 m^2 drag area on 300 kg) or a
  // forecast above 60 m/s is a mistake, not a vehicle or a weather to fly.
  const bool tilt_ok = lim.tilt_limit_deg == 0 ||
                       (lim.tilt_limit_deg > 0 && lim.tilt_limit_deg < 80 &&
                        lim.tilt_margin_deg >= 0 && lim.tilt_margin_deg < lim.tilt_limit_deg);
  if (lim.drag_per_mass_1pm < 0 || lim.drag_per_mass_1pm > 0.1 ||
      std::fabs(lim.forecast_wind_east_mps) > 60 || std::fabs(lim.forecast_wind_north_mps) > 60 ||
      !tilt_ok) {
    return PlanError::kBadLimit;
  }
  for (int i = 0; i < route.num_stops; ++i) {
    if (!finite(route.stop[i])) return PlanError::kNotFinite;
    if (route.num_via[i] < 0 || route.num_via[i] > kMaxViaPerLeg) {
      return PlanError::kTooManyViaPoints;
    }
    for (int v = 0; v < route.num_via[i]; ++v) {
      if (!finite(route.via[i][v])) return PlanError::kNotFinite;
      if (route.via[i][v].z <= 0) return PlanError::kBadLimit;
    }
  }

  const double corner_radius_m = lim.cruise_speed_mps * lim.cruise_speed_mps /
                                 (lim.gravity_mps2 * std::tan(lim.bank_angle_deg * kPi / 180));
  for (int i = 0; i + 1 < route.num_stops; ++i) {
    const Point3 ground_a{route.stop[i].x, route.stop[i].y, 0};
    const Point3 ground_b{route.stop[i + 1].x, route.stop[i + 1].y, 0};
    const Point3 top_a{ground_a.x, ground_a.y, lim.cruise_altitude_m};
    const Point3 top_b{ground_b.x, ground_b.y, lim.cruise_altitude_m};
    Point3 cruise[kMaxViaPerLeg + 2];
    int n = 0;
    cruise[n++] = top_a;
    for (int v = 0; v < route.num_via[i + 1]; ++v) cruise[n++] = route.via[i + 1][v];
    cruise[n++] = top_b;

    const Point3 climb[2] = {ground_a, top_a};
    const Point3 descent[2] = {top_b, ground_b};
    PlanError e = addPiece(climb, 2, 0, lim.vertical_accel_mps2, i, lim);
    if (e == PlanError::kOk) e = addHold(top_a, lim.settle_s, i);
    if (e == PlanError::kOk) e = addPiece(cruise, n, corner_radius_m, lim.max_accel_mps2, i, lim);
    if (e == PlanError::kOk) e = addHold(top_b, lim.settle_s, i);
    if (e == PlanError::kOk) e = addPiece(descent, 2, 0, lim.vertical_accel_mps2, i, lim);
    landing_time_s_[i + 1] = duration_s_;
    if (e == PlanError::kOk && i + 2 < route.num_stops) e = addHold(ground_b, lim.dwell_s, i);
    takeoff_time_s_[i + 1] = duration_s_;
    if (e != PlanError::kOk) {
      count_ = 0;
      duration_s_ = 0;
      path_length_m_ = 0;
      return e;
    }
  }
  num_stops_ = route.num_stops;
  limits_ = lim;
  landing_time_s_[0] = 0;
  takeoff_time_s_[0] = 0;
  for (int i = 0; i < num_stops_; ++i) {
    stops_[i] = Point3{route.stop[i].x, route.stop[i].y, 0};
    for (int c = 0; c <= kMaxStopNameLength; ++c) names_[i][c] = route.stop_name[i][c];
    names_[i][kMaxStopNameLength] = '\0';
  }
  return PlanError::kOk;
}

int RoutePlan::findPrimitive(double t_s) const {
  // The last primitive starting at or before t_s.
  int lo = 0, hi = count_ - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (primitives_[mid].t_start_s <= t_s) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

ReferenceSample RoutePlan::sample(double t_s) const {
  ReferenceSample out;
  if (count_ == 0) {
    if (num_stops_ > 0) out.position_m = stops_[0];
    return out;
  }
  if (!(t_s > 0)) t_s = 0;  // also catches NaN
  if (t_s >= duration_s_) {
    out.position_m = stops_[num_stops_ - 1];
    out.leg = num_stops_ - 2;
    return out;
  }
  const Primitive& p = primitives_[findPrimitive(t_s)];
  out.leg = p.leg;
  if (p.kind == PrimitiveKind::kHold) {
    out.position_m = p.start;
    return out;
  }
  const double tau = t_s - p.t_start_s;
  const double a = p.accel_mps2;
  double s = 0, v = 0;
  if (tau < p.t_accel_s) {
    s = p.v_in_mps * tau + 0.5 * a * tau * tau;
    v = p.v_in_mps + a * tau;
  } else if (tau < p.t_accel_s + p.t_cruise_s) {
    const double s_acc = (p.v_peak_mps * p.v_peak_mps - p.v_in_mps * p.v_in_mps) / (2 * a);
    s = s_acc + p.v_peak_mps * (tau - p.t_accel_s);
    v = p.v_peak_mps;
  } else {
    const double s_acc = (p.v_peak_mps * p.v_peak_mps - p.v_in_mps * p.v_in_mps) / (2 * a);
    const double t_dec_total = (p.v_peak_mps - p.v_out_mps) / a;
    const double td = minOf(tau - p.t_accel_s - p.t_cruise_s, t_dec_total);
    s = s_acc + p.v_peak_mps * p.t_cruise_s + p.v_peak_mps * td - 0.5 * a * td * td;
    v = p.v_peak_mps - a * td;
  }
  s = maxOf(0.0, minOf(s, p.length_m));
  v = maxOf(0.0, v);
  if (p.kind == PrimitiveKind::kLine) {
    out.position_m = add(p.start, scale(p.dir, s));
    out.velocity_mps = scale(p.dir, v);
  } else {
    const double phi = s / p.radius_m;
    const double c = std::cos(phi), sn = std::sin(phi);
    out.position_m =
        add(p.center, add(scale(p.normal, -p.radius_m * c), scale(p.dir, p.radius_m * sn)));
    out.velocity_mps = scale(add(scale(p.dir, c), scale(p.normal, sn)), v);
  }
  return out;
}

double RoutePlan::distanceToPath(const Point3& q, double t_from_s, double t_to_s) const {
  double best = -1;
  for (int i = 0; i < count_; ++i) {
    const Primitive& p = primitives_[i];
    if (p.t_start_s + p.duration_s < t_from_s || p.t_start_s > t_to_s) continue;
    double d = 0;
    if (p.kind == PrimitiveKind::kHold) {
      d = norm(sub(q, p.start));
    } else if (p.kind == PrimitiveKind::kLine) {
      const Point3 w = sub(q, p.start);
      const double s = maxOf(0.0, minOf(p.length_m, dot(w, p.dir)));
      d = norm(sub(w, scale(p.dir, s)));
    } else {
      // In the arc's plane: a along -normal (toward the start from the center), b along dir.
      const Point3 w = sub(q, p.center);
      const double a = -dot(w, p.normal), b = dot(w, p.dir);
      const Point3 in_plane = add(scale(p.normal, -a), scale(p.dir, b));
      const double h = norm(sub(w, in_plane));
      const double rho = std::sqrt(a * a + b * b);
      const double phi = std::atan2(b, a);
      const double sweep = p.length_m / p.radius_m;
      if (phi >= 0 && phi <= sweep) {
        d = std::sqrt((rho - p.radius_m) * (rho - p.radius_m) + h * h);
      } else {
        const Point3 end = add(p.center, add(scale(p.normal, -p.radius_m * std::cos(sweep)),
                                             scale(p.dir, p.radius_m * std::sin(sweep))));
        d = minOf(norm(sub(q, p.start)), norm(sub(q, end)));
      }
    }
    if (best < 0 || d < best) best = d;
  }
  return best < 0 ? norm(sub(q, sample(t_from_s).position_m)) : best;
}

}  // namespace airtube::route
