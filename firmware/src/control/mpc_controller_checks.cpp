// The controller's range check of a state and the names of its set-up errors: one copy for
// both precisions.
#include "mpc_controller_impl.hpp"

namespace airtube::control {

bool stateInRange(const Eigen::Matrix<double, 12, 1>& x) {
  if (!x.allFinite()) return false;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(x(model::kPosX + i)) > detail::kMaxPositionM) return false;
    if (std::fabs(x(model::kVelX + i)) > detail::kMaxSpeedMps) return false;
    if (std::fabs(x(model::kRoll + i)) > detail::kMaxAngleRad) return false;
    if (std::fabs(x(model::kRateP + i)) > detail::kMaxRateRadps) return false;
  }
  return true;
}

const char* toString(SetupError error) {
  switch (error) {
    case SetupError::kOk:
      return "ok";
    case SetupError::kBadParams:
      return "vehicle parameters are invalid";
    case SetupError::kBadWeights:
      return "a weight is negative or not finite (r_force must be > 0)";
    case SetupError::kBadTube:
      return "tube radius must exceed half the vehicle width, and penalty weights must be > 0";
    case SetupError::kBadPeriod:
      return "the control period must be positive";
    case SetupError::kFactorFailed:
      return "the Riccati factorisation failed";
    case SetupError::kBadProgress:
      return "a progress setting (comfort limits, time-energy weight in [0, 1]) is out of range";
    case SetupError::kBadPath:
      return "the plan does not make a path of rest-to-rest pieces for the contouring controller";
  }
  return "unknown setup error";
}

}  // namespace airtube::control
