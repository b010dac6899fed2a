// The progress settings' checks and the economic speed of the time-energy weight: one copy for
// both precisions.
#include <cmath>

#include "airtube/firmware/control/progress_mpc.hpp"

namespace airtube::control {

namespace {
bool finiteIn(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}
bool positiveFinite(double v) {
  return std::isfinite(v) && v > 0;
}

/// Rotor power at the steady speed v_mps, level, in still air (W): the induced power of four
/// rotors sharing the thrust that holds the weight and the drag (momentum theory, as the flight
/// report counts it), plus the drag's power.
double cruisePowerW(const ProgressConfig& c, double mass_kg, double g, double v_mps) {
  const double drag_n = 0.5 * c.air_density_kgpm3 * c.drag_area_m2 * v_mps * v_mps;
  const double weight_n = mass_kg * g;
  const double thrust_per_rotor_n = std::sqrt(weight_n * weight_n + drag_n * drag_n) / 4;
  const double induced_w = 4 * std::pow(thrust_per_rotor_n, 1.5) /
                           std::sqrt(2 * c.air_density_kgpm3 * c.rotor_disk_area_m2);
  return induced_w + drag_n * v_mps;
}
}  // namespace

bool progressConfigValid(const ProgressConfig& c) {
  const route::ProgressLimits& l = c.limits;
  return positiveFinite(l.speed_mps) && positiveFinite(l.longitudinal_accel_mps2) &&
         positiveFinite(l.vertical_accel_mps2) && positiveFinite(l.jerk_mps3) &&
         finiteIn(c.time_energy_weight, 0, 1) && positiveFinite(c.max_lead_m) &&
         finiteIn(c.decel_share, 0.05, 1) && finiteIn(c.reference_share, 0.5, 1) &&
         positiveFinite(c.rotor_disk_area_m2) && positiveFinite(c.air_density_kgpm3) &&
         finiteIn(c.drag_area_m2, 0, 1e3) && finiteIn(c.q_speed, 1e-9, 1e6) &&
         finiteIn(c.q_accel, 0, 1e6) && finiteIn(c.r_jerk, 1e-9, 1e6) &&
         finiteIn(c.velocity_weight_scale, 1e-3, 1e3);
}

double economicSpeedMps(const ProgressConfig& c, double mass_kg, double gravity_mps2,
                        double v_cap_mps) {
  if (!(v_cap_mps > 0)) return 0;
  if (c.time_energy_weight >= 1) return v_cap_mps;
  const double w = c.time_energy_weight;
  const double lambda_w = w / (1 - w) * cruisePowerW(c, mass_kg, gravity_mps2, 0);
  // A scan, bounded to 4000 points: the cost per metre has one minimum, but its curvature is
  // small near it and a scan has no tolerance to tune.
  const double step = v_cap_mps / 4000 > 0.05 ? v_cap_mps / 4000 : 0.05;
  double best_v = v_cap_mps, best = -1;
  for (int i = 1; i <= 4000; ++i) {
    const double v = i * step;
    if (v > v_cap_mps) break;
    const double per_metre = (cruisePowerW(c, mass_kg, gravity_mps2, v) + lambda_w) / v;
    if (best < 0 || per_metre < best) {
      best = per_metre;
      best_v = v;
    }
  }
  return best_v;
}

}  // namespace airtube::control
