#include "reference_path.hpp"

#include <algorithm>
#include <cmath>

#include "airtube/firmware/units.hpp"

namespace airtube::bench {
namespace {
constexpr double kHoverBetweenS = 2.0;
}  // namespace

ReferencePath::Profile ReferencePath::makeProfile(double length_m, double vmax_mps,
                                                  double accel_mps2) {
  Profile p{length_m, vmax_mps, accel_mps2, 0, 0, 0};
  if (length_m < vmax_mps * vmax_mps / accel_mps2) p.vmax_mps = std::sqrt(length_m * accel_mps2);
  p.t_accel_s = p.vmax_mps / accel_mps2;
  p.t_cruise_s = (length_m - p.vmax_mps * p.t_accel_s) / p.vmax_mps;
  p.duration_s = 2 * p.t_accel_s + p.t_cruise_s;
  return p;
}

void ReferencePath::Profile::distanceAt(double t_s, double& s_m, double& v_mps) const {
  const double t = std::clamp(t_s, 0.0, duration_s);
  const double s_accel = 0.5 * accel_mps2 * t_accel_s * t_accel_s;
  if (t < t_accel_s) {
    v_mps = accel_mps2 * t;
    s_m = 0.5 * accel_mps2 * t * t;
  } else if (t < t_accel_s + t_cruise_s) {
    v_mps = vmax_mps;
    s_m = s_accel + vmax_mps * (t - t_accel_s);
  } else {
    const double td = duration_s - t;
    v_mps = accel_mps2 * td;
    s_m = length_m - 0.5 * accel_mps2 * td * td;
  }
}

ReferencePath::ReferencePath(double leg_length_m, double altitude_m)
    : leg_m_(leg_length_m), altitude_m_(altitude_m) {
  radius_m_ = 50.0 * 50.0 / (9.81 * std::tan(20.0 * kPi / 180.0));
  climb_ = makeProfile(altitude_m, 5.0, 1.0);
  cruise_ = makeProfile(2 * (leg_m_ - radius_m_) + 0.5 * kPi * radius_m_, 50.0, 2.0);
  descent_ = climb_;
  t_climb_end_ = climb_.duration_s;
  t_cruise_start_ = t_climb_end_ + kHoverBetweenS;
  t_cruise_end_ = t_cruise_start_ + cruise_.duration_s;
  t_descent_start_ = t_cruise_end_ + kHoverBetweenS;
  t_end_ = t_descent_start_ + descent_.duration_s;
}

void ReferencePath::horizontalAt(double s_m, Eigen::Vector2d& pos, Eigen::Vector2d& tangent) const {
  const double straight = leg_m_ - radius_m_;
  const double arc = 0.5 * kPi * radius_m_;
  if (s_m < straight) {
    pos = {s_m, 0.0};
    tangent = {1.0, 0.0};
  } else if (s_m < straight + arc) {
    const double phi = (s_m - straight) / radius_m_;
    pos = Eigen::Vector2d(straight, radius_m_) +
          radius_m_ * Eigen::Vector2d(std::sin(phi), -std::cos(phi));
    tangent = {std::cos(phi), std::sin(phi)};
  } else {
    pos = {leg_m_, radius_m_ + (s_m - straight - arc)};
    tangent = {0.0, 1.0};
  }
}

ReferencePoint ReferencePath::at(double t_s) const {
  ReferencePoint r;
  double s = 0, v = 0;
  Eigen::Vector2d pos, tangent;
  if (t_s < t_cruise_start_) {
    climb_.distanceAt(t_s, s, v);
    r.position_m = {0.0, 0.0, s};
    r.velocity_mps = {0.0, 0.0, t_s < t_climb_end_ ? v : 0.0};
  } else if (t_s < t_descent_start_) {
    cruise_.distanceAt(t_s - t_cruise_start_, s, v);
    horizontalAt(s, pos, tangent);
    r.position_m = {pos.x(), pos.y(), altitude_m_};
    r.velocity_mps = {v * tangent.x(), v * tangent.y(), 0.0};
  } else {
    descent_.distanceAt(t_s - t_descent_start_, s, v);
    horizontalAt(cruise_.length_m, pos, tangent);
    r.position_m = {pos.x(), pos.y(), altitude_m_ - s};
    r.velocity_mps = {0.0, 0.0, t_s < t_end_ ? -v : 0.0};
  }
  return r;
}

}  // namespace airtube::bench
