#include "airtube/sim/navigation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "airtube/firmware/model/state_layout.hpp"
#include "airtube/firmware/units.hpp"

namespace airtube::sim {
namespace {
constexpr double kDeg = kDegToRad;
}  // namespace

NavGrade navGradeFromName(const std::string& name) {
  if (name == "truth") return NavGrade::kTruth;
  if (name == "gnss-ins") return NavGrade::kGnssIns;
  if (name == "rtk") return NavGrade::kRtk;
  throw std::invalid_argument("navigation grade must be truth, gnss-ins or rtk, got '" + name +
                              "'");
}

const char* navGradeName(NavGrade grade) {
  switch (grade) {
    case NavGrade::kTruth:
      return "truth";
    case NavGrade::kGnssIns:
      return "gnss-ins";
    case NavGrade::kRtk:
      return "rtk";
  }
  return "unknown";
}

NavErrorLevels navErrorLevels(NavGrade grade) {
  NavErrorLevels l;
  switch (grade) {
    case NavGrade::kTruth:
      break;
    case NavGrade::kGnssIns:
      l = {0.6,        1.0,         0.10,        0.03,  0.02, 0.10 * kDeg,
           0.3 * kDeg, 0.02 * kDeg, 0.05 * kDeg, 120.0, 0.050};
      break;
    case NavGrade::kRtk:
      l = {0.015,      0.025,       0.01,        0.01,  0.01, 0.05 * kDeg,
           0.1 * kDeg, 0.01 * kDeg, 0.05 * kDeg, 300.0, 0.020};
      break;
  }
  return l;
}

NavigationUnit::NavigationUnit(NavGrade grade, std::uint64_t seed)
    : grade_(grade), levels_(navErrorLevels(grade)), rng_(seed) {
  using namespace model;
  const NavErrorLevels& l = levels_;
  bias_std_ << l.position_bias_h_m, l.position_bias_h_m, l.position_bias_v_m, l.velocity_bias_mps,
      l.velocity_bias_mps, l.velocity_bias_mps, l.attitude_bias_rad, l.attitude_bias_rad,
      l.yaw_bias_rad, 0, 0, 0;
  noise_std_ << l.position_noise_m, l.position_noise_m, l.position_noise_m, l.velocity_noise_mps,
      l.velocity_noise_mps, l.velocity_noise_mps, l.attitude_noise_rad, l.attitude_noise_rad,
      l.attitude_noise_rad, l.rate_noise_radps, l.rate_noise_radps, l.rate_noise_radps;
  // The biases start from their stationary distribution: a flight begins with the error the
  // unit has, not with a perfect fix.
  for (int i = 0; i < kNumStates; ++i) bias_(i) = bias_std_(i) * normal_(rng_);
}

State NavigationUnit::measure(const State& truth, double dt_s) {
  if (grade_ == NavGrade::kTruth) return truth;
  const double phi = std::exp(-dt_s / levels_.bias_tau_s);
  const double drive = std::sqrt(1 - phi * phi);
  State out = truth;
  for (int i = 0; i < model::kNumStates; ++i) {
    bias_(i) = phi * bias_(i) + drive * bias_std_(i) * normal_(rng_);
    out(i) += bias_(i) + noise_std_(i) * normal_(rng_);
  }
  // The altimeter near the ground: the vertical bias fades out (see the header).
  const double share = std::clamp(
      (truth(model::kPosZ) - kAltimeterOnlyM) / (kAltimeterFullM - kAltimeterOnlyM), 0.0, 1.0);
  out(model::kPosZ) -= (1 - share) * bias_(model::kPosZ);
  return out;
}

State advanceAndMeasure(Plant& plant, NavigationUnit& unit, const Forces& forces_n, double period_s,
                        State& error) {
  const double latency_s = unit.levels().latency_s;
  plant.advance(forces_n, latency_s > 0 ? period_s - latency_s : period_s);
  const State solution = unit.measure(plant.state(), period_s);
  error = solution - plant.state();
  if (latency_s > 0) plant.advance(forces_n, latency_s);
  return solution;
}

}  // namespace airtube::sim
