// FlightCore<double> and the names of the core's enums (one scalar per file keeps builds
// parallel).
#include "flight_core_impl.hpp"

namespace airtube::app {

const char* toString(Phase p) {
  switch (p) {
    case Phase::kNoRoute:
      return "no route";
    case Phase::kReady:
      return "ready";
    case Phase::kFlying:
      return "flying";
    case Phase::kGroundIdle:
      return "ground idle";
    case Phase::kLanded:
      return "landed";
    case Phase::kDisarmed:
      return "disarmed";
  }
  return "unknown";
}

const char* toString(Rung r) {
  switch (r) {
    case Rung::kNominal:
      return "nominal";
    case Rung::kShiftedPlan:
      return "shifted plan";
    case Rung::kPositionHold:
      return "position hold";
    case Rung::kDescent:
      return "descent";
    case Rung::kOpenLoopDescent:
      return "open-loop descent";
    case Rung::kLanded:
      return "landed";
    case Rung::kDisarmed:
      return "disarmed";
  }
  return "unknown";
}

const char* toString(RouteLoad r) {
  switch (r) {
    case RouteLoad::kOk:
      return "ok";
    case RouteLoad::kLocked:
      return "refused: armed or airborne";
    case RouteLoad::kPlanError:
      return "the plan does not build";
    case RouteLoad::kSetupError:
      return "the controller does not set up";
    case RouteLoad::kNavConfig:
      return "the navigation filter's settings are out of range";
  }
  return "unknown";
}

template class FlightCore<double>;

}  // namespace airtube::app
