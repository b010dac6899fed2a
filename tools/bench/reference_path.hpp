#pragma once
/// @file
/// The benchmark's documented flight: take-off from rest, vertical climb to 100 m, a cruise leg
/// east at up to 50 m/s, a 90 degree turn north rounded to the radius of a 20 degree banked turn
/// at cruise speed (v^2 / (g tan 20 deg) = 700 m), a cruise leg north, stop, vertical descent and
/// landing. Each of the three pieces is flown rest to rest with a trapezoidal speed profile
/// (climb and descent: 5 m/s, 1 m/s^2; cruise: 50 m/s, 2 m/s^2) with a 2 s hover between them.

#include <Eigen/Core>

namespace airtube::bench {

struct ReferencePoint {
  Eigen::Vector3d position_m;
  Eigen::Vector3d velocity_mps;
};

class ReferencePath {
 public:
  explicit ReferencePath(double leg_length_m = 4000.0, double altitude_m = 100.0);
  /// Reference at time t_s (before the start: on the ground; after the end: landed).
  ReferencePoint at(double t_s) const;
  double durationS() const { return t_end_; }
  double cornerRadiusM() const { return radius_m_; }

 private:
  struct Profile {
    double length_m, vmax_mps, accel_mps2, t_accel_s, t_cruise_s, duration_s;
    void distanceAt(double t_s, double& s_m, double& v_mps) const;
  };
  static Profile makeProfile(double length_m, double vmax_mps, double accel_mps2);
  void horizontalAt(double s_m, Eigen::Vector2d& pos, Eigen::Vector2d& tangent) const;

  double leg_m_, altitude_m_, radius_m_;
  Profile climb_, cruise_, descent_;
  double t_climb_end_, t_cruise_start_, t_cruise_end_, t_descent_start_, t_end_;
};

}  // namespace airtube::bench
