#pragma once
/// @file
/// The route as a path to be flown by progress along it, not by a clock: one piece a leg, from
/// the ground at one stop to the ground at the next, with the speed and acceleration every point
/// allows. The contouring controller (control/progress_mpc.hpp) decides the abscissa along the
/// current piece and its rate; this file answers where that abscissa is, which way the path goes
/// there and how fast it may be flown.
///
/// A leg of the plan is three rest-to-rest pieces: the vertical take-off climb, the cruise
/// (its corners rounded by the plan's arcs), the vertical landing descent, with a settle hover
/// between them. A vehicle that decides its own progress does not need to come to rest at the top
/// of the climb to wait for a clock: here the two corners where the climb meets the cruise and the
/// cruise meets the descent are rounded too, by arcs that stay within blend_deviation_m of the
/// plan's corner, so that the leg is one piece and the vehicle rests only on the ground. The
/// holds (settle, dwell) are not part of the path.
///
/// A piece is a sequence of elements: the climb (the plan's line, its top cut off by the blend),
/// the blend arc, the cruise's lines and arcs (the first and last cut by the blends), the second
/// blend arc, the descent.
///
/// No heap: capacities are compile-time constants, every loop is bounded by them.

#include <cstdint>

#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::route {

/// Pieces of a path: one a leg.
inline constexpr int kMaxPieces = kMaxStops - 1;

/// A corner-rounding arc of the path's own (the geometry of the plan's arcs).
struct BlendArc {
  Point3 start, dir, normal;  ///< start point, tangent there, unit normal toward the centre
  double radius_m = 0;        ///< 0: no blend (the corner is flown through rest)
  double length_m = 0;
  double cut_m = 0;  ///< how much of each neighbouring line it replaces (tangent length)
  double v_limit_mps = 0;
  double accel_mps2 = 0;  ///< braking limit along it
};

/// One leg's piece: from the ground at `start_stop` to the ground at `end_stop`.
struct PathPiece {
  int climb = 0;         ///< the plan's climb line
  int first_cruise = 0;  ///< the plan's cruise primitives: first_cruise .. last_cruise
  int last_cruise = 0;
  int descent = 0;             ///< the plan's descent line
  BlendArc top_of_climb;       ///< climb -> cruise
  BlendArc top_of_descent;     ///< cruise -> descent
  double cruise_offset_m = 0;  ///< abscissa of the (uncut) first cruise primitive's start
  double length_m = 0;
  /// The braking envelope's speed at the end of the climb, of each blend and at the start of
  /// the descent (m/s): what the rest of the piece allows there (a backward pass at build).
  double exit_climb_mps = 0, exit_blend_climb_mps = 0, exit_blend_descent_mps = 0;
  double climb_accel_mps2 = 0, descent_accel_mps2 = 0;  ///< braking limits
  int leg = 0;
  int start_stop = 0, end_stop = 1;
};

/// The path at one abscissa of a piece.
struct PieceSample {
  Point3 position_m;
  Point3 tangent;               ///< unit, the direction of travel
  double speed_limit_mps = 0;   ///< the limit of the element there
  double accel_limit_mps2 = 0;  ///< along the track, from the plan's and the comfort limits
};

/// One element of a piece, whole: where it lies along the piece, its limits and its shape. What
/// sample() computes a point with, and what a walk along the piece in another precision
/// (route/path_walker.hpp) takes over.
struct PathElement {
  enum class Shape : std::uint8_t {
    kLine,   ///< origin (the line's start) + a dir
    kArc,    ///< about origin (its centre): origin - radius (cos t normal - sin t dir), t = a /
             ///< radius
    kPoint,  ///< a corner flown through rest: origin, its tangent dir
  };
  Shape shape = Shape::kPoint;
  double start_m = 0, length_m = 0;  ///< along the piece; the local abscissa s is in [0, length]
  Point3 origin, dir, normal;        ///< normal: an arc's, toward its centre at a = 0
  double radius_m = 0;
  /// The abscissa a along the line or arc at s = 0 (what a blend cut off its start), and its end:
  /// a = along0 + s, held to [0, along_end].
  double along0_m = 0, along_end_m = 0;
  double v_limit_mps = 0;
  double accel_mps2 = 0;      ///< braking limit (the decel share of its own)
  double v_exit_mps = 0;      ///< the envelope's speed at its end
  double own_accel_mps2 = 0;  ///< its acceleration limit along the track (sample()'s)
};

/// The point and unit tangent of element `el` at its local abscissa s_m (sample()'s), and for an
/// arc, when asked, its unit normal toward the centre there.
void elementPoint(const PathElement& el, double s_m, Point3& position, Point3& tangent,
                  Point3* inward = nullptr);

/// The comfort and speed limits a progress decision keeps (all > 0). The defaults are those of
/// the plan's own speed profile (PlanLimits), so that a contouring flight and a tracking flight
/// are held to the same numbers; the jerk limit is the one the plan does not have.
struct ProgressLimits {
  double speed_mps = 50;               ///< cap on every element's own limit
  double longitudinal_accel_mps2 = 2;  ///< along a level track
  double vertical_accel_mps2 = 1;      ///< along a vertical track
  double jerk_mps3 = 2;                ///< rate of change of the acceleration along the track
  /// How far a blend arc may pass from the plan's corner (m); 0: no blends (rest at every
  /// corner of the plan, as its own profile does). The controller sets it from the tube.
  double blend_deviation_m = 0;
  double blend_radius_max_m = 25;  ///< and its radius at most this
};

class ProgressPath {
 public:
  /// Makes one piece of each leg of the plan. False (and no pieces) when a limit is out of
  /// range or a leg is not the plan's climb, cruise and descent.
  [[nodiscard]] bool build(const RoutePlan& plan, const ProgressLimits& limits, double decel_share);

  int numPieces() const { return count_; }
  const PathPiece& piece(int i) const { return pieces_[i]; }
  const ProgressLimits& limits() const { return limits_; }

  /// The path at abscissa sigma_m of piece i (clamped to [0, length]).
  /// `hint` (optional): the element found last, updated; a caller walking the piece forward
  /// (the window's stages) passes the same one to every call and skips the elements behind.
  PieceSample sample(int i, double sigma_m, int* hint = nullptr) const;

  /// The highest speed at sigma_m from which the vehicle can still keep every speed limit ahead
  /// in the piece and come to rest at its end, braking at decel_share of each element's
  /// acceleration limit: within element e, min(v_e, sqrt(v_exit_e^2 + 2 a_e d)), d the distance
  /// to its end and v_exit_e what the elements after it allow (computed once, backward, at build).
  /// O(elements of the piece) to find e.
  double brakingSpeedLimit(int i, double sigma_m) const;
  /// brakingSpeedLimit() and the acceleration limit along the track (sample()'s) at once, with
  /// one search for the element and no geometry: what the progress QP asks of every stage.
  void limitsAt(int i, double sigma_m, double& v_brake_mps, double& accel_limit_mps2,
                int* hint = nullptr) const;
  /// Elements of piece i (0 when there is no such piece), and element e of it (clamped to them),
  /// as sample() and limitsAt() compute with it.
  int numElements(int i) const;
  void element(int i, int e, PathElement& out) const;
  /// The element of piece i that holds sigma_m (clamped), as sample() finds it; 0 when there is
  /// no such piece. O(elements of the piece), no geometry.
  int elementHolding(int i, double sigma_m) const;
  /// The share of the acceleration limits the braking envelope plans with (build's argument).
  double decelShare() const { return decel_share_; }

 private:
  [[nodiscard]] bool buildPieces(const RoutePlan& plan, int legs);
  /// Elements of a piece: climb, blend, the cruise primitives, blend, descent.
  static int elementCount(const PathPiece& p) { return 4 + p.last_cruise - p.first_cruise + 1; }
  /// Abscissa where element e starts, and its length (m).
  void elementSpan(const PathPiece& p, int e, double& start_m, double& length_m) const;
  /// Element e of piece p, whole (element()'s).
  void elementOf(const PathPiece& p, int e, PathElement& out) const;
  /// Element e's speed limit, braking acceleration and the envelope's speed at its end, and
  /// when asked its own acceleration limit (the braking one before the decel share).
  void elementLimits(const PathPiece& p, int e, double& v_limit, double& accel, double& v_exit,
                     double* own_accel = nullptr) const;
  /// The element holding sigma_m (clamped), and its start.
  int findElement(const PathPiece& p, double sigma_m, double& start_m, double& length_m,
                  int* hint = nullptr) const;
  /// The acceleration limit along a unit tangent: the plan's, the longitudinal one scaled by
  /// the horizontal part, the vertical one by the vertical part.
  double accelLimit(double plan_accel_mps2, const Point3& tangent) const;
  /// The arc rounding the corner at `vertex` from direction d1 to d2, within the deviation,
  /// its cut at most max_cut_m.
  BlendArc makeBlend(const Point3& vertex, const Point3& d1, const Point3& d2,
                     double max_cut_m) const;

  const RoutePlan* plan_ = nullptr;
  ProgressLimits limits_;
  PathPiece pieces_[kMaxPieces];
  int count_ = 0;
  double decel_share_ = 1;
  /// Per plan primitive of a leg: its speed limit with the accelerations planned at
  /// decel_share of the plan's (primitiveSpeedLimit, capped by the speed limit; m/s); for the
  /// cruise's, its start's abscissa from the leg's first cruise primitive (m) and the
  /// envelope's speed at its end (m/s).
  double v_limit_mps_[kMaxPrimitives] = {};
  double accel_mps2_[kMaxPrimitives] = {};      ///< each primitive's braking limit (elementLimits)
  double own_accel_mps2_[kMaxPrimitives] = {};  ///< and its own limit (limitsAt)
  double cruise_start_m_[kMaxPrimitives] = {};
  double exit_mps_[kMaxPrimitives] = {};
};

}  // namespace airtube::route
