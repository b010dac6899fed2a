#pragma once
/// @file
/// The flight plan inside the firmware: a route turned into a timed reference (position and
/// velocity at any time), in fixed-capacity storage, sampled on the fly by the controller.
///
/// Shape of a plan (see docs/flying.md "The reference"): for each leg from stop i to stop i + 1
///  1. vertical take-off from the ground to the first cruise point, rest to rest;
///  2. a short hover (settle_s);
///  3. the cruise polyline (above stop i, the via points, above stop i + 1), its corners
///     rounded by circular arcs, flown rest to rest with a speed profile;
///  4. a short hover, then the vertical descent and landing, rest to rest;
///  5. the dwell on the ground (not after the last stop).
/// Every rest-to-rest piece has a trapezoidal speed profile: the speed limit of each primitive
/// (cruise speed on level lines, the climb limit on sloped and vertical ones, sqrt(a_lat r) on an
/// arc of radius r) and one acceleration limit along the track, so the reference starts and ends
/// at rest and never asks for more than the limits.
///
/// Frame: x east, y north, z up, metres; z is the height above the ground, which the simulator
/// takes as the plane z = 0.
///
/// No heap: capacities are compile-time constants; build() reports what does not fit.

#include <cstdint>

namespace airtube::route {

/// Capacities of the fixed storage.
inline constexpr int kMaxStops = 16;      ///< stops in a route
inline constexpr int kMaxViaPerLeg = 16;  ///< via points on the way to one stop
/// Lines, arcs and holds of the whole plan. A board with little RAM may build the library with
/// fewer (AIRTUBE_MAX_PLAN_PRIMITIVES): the STM32F405 image has 160 (docs/pil.md "A second flight
/// computer"); a route that needs more is refused there with kTooManyPrimitives.
#ifndef AIRTUBE_MAX_PLAN_PRIMITIVES
#define AIRTUBE_MAX_PLAN_PRIMITIVES 256
#endif
inline constexpr int kMaxPrimitives = AIRTUBE_MAX_PLAN_PRIMITIVES;
inline constexpr int kMaxStopNameLength = 47;  ///< characters (plus the terminating zero)

/// Limits and shape parameters of the reference.
struct PlanLimits {
  double cruise_altitude_m = 100;  ///< height of the cruise above the ground
  double cruise_speed_mps = 50;
  double max_accel_mps2 = 2.0;       ///< along the track, cruise pieces
  double max_climb_mps = 5.0;        ///< vertical speed limit
  double vertical_accel_mps2 = 1.0;  ///< along the track of take-off and landing
  double bank_angle_deg = 20.0;      ///< corners: radius v^2 / (g tan(bank)), a_lat = g tan
  double gravity_mps2 = 9.81;
  double settle_s = 2.0;  ///< hover between climb, cruise and descent
  double dwell_s = 30.0;  ///< on the ground at each intermediate stop
  /// The speed plan against the attitude limit (docs/flying.md "Speed plan"). The vehicle's drag
  /// per unit mass, k = 1/2 rho CdA / m (1/m): its drag acceleration is -k |v - w| (v - w). 0: no
  /// drag (the seed paper's model). The controller uses the same k and forecast for its drag
  /// feed-forward.
  double drag_per_mass_1pm = 0;
  double forecast_wind_east_mps = 0, forecast_wind_north_mps = 0;  ///< the forecast mean wind
  /// Every primitive's speed is limited so that the tilt needed against the drag (at the
  /// forecast wind), the acceleration along the track and an arc's turn stays below
  /// tilt_limit_deg - tilt_margin_deg. 0: no tilt check (the seed paper's plan).
  double tilt_limit_deg = 0;
  double tilt_margin_deg = 5;
};

/// A point in the local frame.
struct Point3 {
  double x = 0, y = 0, z = 0;
};

/// Speed below which a vehicle on a stop counts as landed (m/s).
inline constexpr double kLandedSpeedMps = 0.5;

/// True when `position_m` is within `tolerance_m` of `stop` and `velocity_mps` is slower than
/// `max_speed_mps`: the one landing test of the flight computer, the flights and the reports.
[[nodiscard]] bool landedAt(const Point3& stop, const Point3& position_m,
                            const Point3& velocity_mps, double tolerance_m,
                            double max_speed_mps = kLandedSpeedMps);

/// Height above the ground (m) below which a slow vehicle is on the ground.
inline constexpr double kTouchdownHeightM = 0.3;
/// A touchdown counts from this long before the plan's landing time (s): the reference is then
/// within about a metre of the ground, and a vehicle that a gust set down early has landed.
inline constexpr double kTouchdownEarlyS = 2.0;

/// The landing test at a stop: landedAt() within `tolerance_m`, or on the ground (below
/// kTouchdownHeightM, slower than max_speed_mps) within `box_half_m` of the stop on each
/// horizontal axis: a gust may set the vehicle down off the point but inside the tube, and it
/// has landed there. Used by the flight computer's core and the reports alike.
[[nodiscard]] bool touchedDownAt(const Point3& stop, const Point3& position_m,
                                 const Point3& velocity_mps, double tolerance_m, double box_half_m,
                                 double max_speed_mps = kLandedSpeedMps);

/// The route as the controller receives it: stops on the ground (z ignored, taken as 0) and the
/// via points (with their height) on the way to each stop.
struct RouteDescription {
  int num_stops = 0;
  Point3 stop[kMaxStops];
  char stop_name[kMaxStops][kMaxStopNameLength + 1] = {};
  int num_via[kMaxStops] = {};  ///< num_via[i]: via points on the way to stop i (i >= 1)
  Point3 via[kMaxStops][kMaxViaPerLeg];
  PlanLimits limits;
};

enum class PlanError : std::uint8_t {
  kOk = 0,
  kTooFewStops,        ///< fewer than two stops
  kTooManyStops,       ///< more than kMaxStops
  kTooManyViaPoints,   ///< more than kMaxViaPerLeg on one leg
  kNotFinite,          ///< a coordinate or limit is NaN or infinite
  kBadLimit,           ///< a speed, acceleration, altitude or time is not positive
  kDuplicateStop,      ///< two consecutive stops (or points of a leg) coincide
  kTooManyPrimitives,  ///< the plan needs more than kMaxPrimitives
  kWindTooStrong,      ///< hovering in the forecast wind already needs more than the tilt limit
};
const char* toString(PlanError error);

/// Reference at one time.
struct ReferenceSample {
  Point3 position_m;
  Point3 velocity_mps;
  int leg = 0;  ///< 0-based leg index (from stop `leg` to stop `leg + 1`)
};

enum class PrimitiveKind : std::uint8_t { kLine, kArc, kHold };

/// One timed piece of the path. Lines: start + s * dir. Arcs: center + r (-n cos(s/r) +
/// dir sin(s/r)), dir the tangent at the start and n the unit normal toward the center. Holds: at
/// `start`. Speed along it: trapezoid from v_in up to v_peak, then down to v_out.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kHold;
  std::int16_t leg = 0;
  Point3 start, dir, normal, center;
  double radius_m = 0;
  double length_m = 0;
  double t_start_s = 0, duration_s = 0;
  double v_limit_mps = 0;  ///< set while building
  double v_in_mps = 0, v_peak_mps = 0, v_out_mps = 0, accel_mps2 = 0;
  double t_accel_s = 0, t_cruise_s = 0;  ///< phase durations (decel is the rest)
};

/// The speed limit of a line or arc of a plan (0 for a hold) when its accelerations along the
/// track are planned at accel_mps2: the cruise speed, the climb limit on its vertical part, an
/// arc's lateral acceleration (the bank angle), and the tilt budget (tilt_limit_deg less its
/// margin) against the drag at the forecast wind, the acceleration and the turn. The plan's own
/// profile takes it at its full acceleration limit (v_limit_mps); a controller that plans its
/// accelerations lower may fly faster within the same tilt. -1: the wind is too strong.
double primitiveSpeedLimit(const Primitive& p, double accel_mps2, const PlanLimits& limits);

class RoutePlan {
 public:
  /// Builds the plan; on error the plan is empty and sampling returns the first stop.
  [[nodiscard]] PlanError build(const RouteDescription& route);

  /// Reference at time t_s: before the start, on the ground at the first stop; after the end,
  /// on the ground at the last stop. Binary search over the primitives: O(log kMaxPrimitives).
  ReferenceSample sample(double t_s) const;

  double durationS() const { return duration_s_; }
  int numStops() const { return num_stops_; }
  const Point3& stop(int i) const { return stops_[i]; }
  const char* stopName(int i) const { return names_[i]; }
  /// Time at which the reference lands at stop i (0 for the first stop).
  double landingTimeS(int i) const { return landing_time_s_[i]; }
  /// Time at which the reference leaves the ground at stop i (after its dwell; 0 for the first
  /// stop; the plan's end for the last).
  double takeoffTimeS(int i) const { return takeoff_time_s_[i]; }
  int numPrimitives() const { return count_; }
  const Primitive& primitive(int i) const { return primitives_[i]; }
  /// Length of the path of all primitives (m).
  double pathLengthM() const { return path_length_m_; }
  /// The limits the plan was built with (its drag and forecast wind: the controller's drag
  /// feed-forward).
  const PlanLimits& limits() const { return limits_; }

  /// Closest point of the path to p, searched among primitives whose time interval overlaps
  /// [t_from_s, t_to_s] (a window around the current reference keeps it cheap). Returns the
  /// distance in metres.
  double distanceToPath(const Point3& p, double t_from_s, double t_to_s) const;

 private:
  [[nodiscard]] PlanError addPrimitive(const Primitive& prim);
  [[nodiscard]] PlanError addHold(const Point3& at, double duration_s, int leg);
  /// A rest-to-rest piece through `points` (count >= 2) with rounded corners.
  [[nodiscard]] PlanError addPiece(const Point3* points, int count, double corner_radius_m,
                                   double accel_mps2, int leg, const PlanLimits& limits);
  void profilePiece(int first, int last, double accel_mps2);
  int findPrimitive(double t_s) const;

  Primitive primitives_[kMaxPrimitives];
  int count_ = 0;
  double duration_s_ = 0;
  double path_length_m_ = 0;
  PlanLimits limits_;
  int num_stops_ = 0;
  Point3 stops_[kMaxStops];
  char names_[kMaxStops][kMaxStopNameLength + 1] = {};
  double landing_time_s_[kMaxStops] = {};
  double takeoff_time_s_[kMaxStops] = {};
};

}  // namespace airtube::route
