#pragma once
/// @file
/// A walk along one piece of the progress path (route/progress_path.hpp) in the controller's own
/// precision. The progress decision asks the path, every period, for the limits at each of its
/// N stages and for the point and tangent at each of its N + 1: ProgressPath answers in double,
/// which a single-precision FPU computes in software. The walker takes over the element a stage
/// lies in once, in double, relative to the path's point at the window's start (the anchor), and
/// then answers each stage in Scalar: the stages are within a horizon's reach of the anchor, so
/// float keeps them within 0.1 mm of the double path (test_path_walker.cpp checks it on routes
/// tens of kilometres from the origin).
///
/// The stages are asked in order of abscissa, as a window walks the piece forward; a stage behind
/// the element held steps back. Each step is one element: the loops are bounded by the piece's
/// element count.

#include <Eigen/Core>
#include <cmath>

#include "airtube/firmware/route/progress_path.hpp"

namespace airtube::route {

template <typename Scalar>
class PathWalker {
 public:
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  /// At abscissa sigma0_m of piece `piece` (clamped to it). False when there is no such piece.
  [[nodiscard]] bool begin(const ProgressPath& path, int piece, double sigma0_m) {
    path_ = &path;
    piece_ = piece;
    elements_ = path.numElements(piece);
    if (elements_ == 0) return false;
    const double length = path.piece(piece).length_m;
    sigma0_m_ = sigma0_m < 0 ? 0.0 : sigma0_m > length ? length : sigma0_m;
    ds_min_ = Scalar(-sigma0_m_);
    ds_max_ = Scalar(length - sigma0_m_);
    const PieceSample here = path.sample(piece, sigma0_m_);
    anchor_ = here.position_m;
    // The element holding the anchor, found by its span alone (a walk from the piece's start
    // would take every element before it over, arcs' trigonometry and all).
    load(path.elementHolding(piece, sigma0_m_));
    return true;
  }

  /// The path's point at the window's start: the origin of position().
  const Point3& anchor() const { return anchor_; }
  double anchorSigmaM() const { return sigma0_m_; }

  /// At the anchor's abscissa plus ds_m: the braking envelope's speed (m/s) and the acceleration
  /// limit along the track (m/s^2), as ProgressPath::limitsAt gives them.
  void limits(Scalar ds_m, Scalar& v_brake_mps, Scalar& accel_limit_mps2) {
    const Scalar ds = seek(ds_m);
    Scalar to_end = end_ds_ - ds;
    if (to_end < Scalar(0)) to_end = Scalar(0);
    const Scalar reach = std::sqrt(v_exit_ * v_exit_ + Scalar(2) * accel_ * to_end);
    v_brake_mps = reach < v_limit_ ? reach : v_limit_;
    accel_limit_mps2 = own_accel_;
  }

  /// At the anchor's abscissa plus ds_m: the position relative to the anchor (m) and the unit
  /// tangent, as ProgressPath::sample gives them.
  void point(Scalar ds_m, Vector3& position_m, Vector3& tangent) {
    // From the origin's point, within the element (both ends precomputed in double: a long
    // element's start may be kilometres behind, too far for float to subtract from).
    Scalar u = seek(ds_m) - origin_ds_;
    if (u < u_min_) u = u_min_;
    if (u > u_max_) u = u_max_;
    if (shape_ == PathElement::Shape::kLine) {
      position_m = origin_ + dir_ * u;
      tangent = dir_;
    } else if (shape_ == PathElement::Shape::kArc) {
      // Turned by the angle from the origin's point: dir_ and normal_ are its tangent and its
      // normal toward the centre, and 1 - cos is written 2 sin^2 of the half angle, so that
      // every term is as small as the turn.
      const Scalar half = u / (Scalar(2) * radius_);
      const Scalar sin_half = std::sin(half), cos_half = std::cos(half);
      const Scalar sin_turn = Scalar(2) * sin_half * cos_half;
      const Scalar versine = Scalar(2) * sin_half * sin_half;  // 1 - cos(turn)
      position_m = origin_ + (dir_ * sin_turn + normal_ * versine) * radius_;
      tangent = dir_ * (Scalar(1) - versine) + normal_ * sin_turn;
    } else {  // a corner flown through rest
      position_m = origin_;
      tangent = dir_;
    }
  }

 private:
  /// Takes over element e: its span relative to the anchor, its limits and its shape.
  void load(int e) {
    PathElement el;
    path_->element(piece_, e, el);
    element_ = e;
    shape_ = el.shape;
    end_ds_ = Scalar(el.start_m + el.length_m - sigma0_m_);
    // Within 1 mm of its end the next element holds a stage (ProgressPath::findElement): this
    // one holds from 1 mm before its start to 1 mm before its end.
    enter_ds_ = e > 0 ? Scalar(el.start_m - 1e-3 - sigma0_m_) : ds_min_;
    next_ds_ = e + 1 < elements_ ? Scalar(el.start_m + el.length_m - 1e-3 - sigma0_m_) : ds_max_;
    v_limit_ = Scalar(el.v_limit_mps);
    accel_ = Scalar(el.accel_mps2);
    v_exit_ = Scalar(el.v_exit_mps);
    own_accel_ = Scalar(el.own_accel_mps2);
    radius_ = Scalar(el.radius_m);
    // The origin: the element's point nearest the anchor, so that what is added to it stays as
    // small as the stages' distance from the anchor (an arc's centre may be kilometres away).
    double s = sigma0_m_ - el.start_m;
    s = s < 0 ? 0.0 : s > el.length_m ? el.length_m : s;
    origin_ds_ = Scalar(el.start_m + s - sigma0_m_);
    u_min_ = Scalar(-s);
    u_max_ = Scalar(el.length_m - s);
    Point3 origin, dir, normal;
    elementPoint(el, s, origin, dir, &normal);
    origin_ << Scalar(origin.x - anchor_.x), Scalar(origin.y - anchor_.y),
        Scalar(origin.z - anchor_.z);
    dir_ << Scalar(dir.x), Scalar(dir.y), Scalar(dir.z);
    normal_ << Scalar(normal.x), Scalar(normal.y), Scalar(normal.z);
  }

  /// ds_m clamped to the piece, with the element holding it loaded.
  Scalar seek(Scalar ds_m) {
    const Scalar ds = ds_m < ds_min_ ? ds_min_ : ds_m > ds_max_ ? ds_max_ : ds_m;
    for (int steps = 0; steps < elements_; ++steps) {
      if (ds >= next_ds_ && element_ + 1 < elements_) {
        load(element_ + 1);
      } else if (ds < enter_ds_ && element_ > 0) {
        load(element_ - 1);
      } else {
        break;
      }
    }
    return ds;
  }

  const ProgressPath* path_ = nullptr;
  int piece_ = 0, elements_ = 0, element_ = 0;
  double sigma0_m_ = 0;
  Point3 anchor_;
  Scalar ds_min_ = 0, ds_max_ = 0;
  PathElement::Shape shape_ = PathElement::Shape::kPoint;
  Scalar end_ds_ = 0, enter_ds_ = 0, next_ds_ = 0;
  Scalar v_limit_ = 0, accel_ = 0, v_exit_ = 0, own_accel_ = 0;
  Scalar radius_ = 0, origin_ds_ = 0, u_min_ = 0, u_max_ = 0;
  Vector3 origin_ = Vector3::Zero(), dir_ = Vector3::Zero(), normal_ = Vector3::Zero();
};

}  // namespace airtube::route
