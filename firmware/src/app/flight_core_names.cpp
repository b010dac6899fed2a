// The names of the flight core's phases, rungs and route-load results (for logs and status
// text): one copy for both precisions.
#include "airtube/firmware/app/flight_core.hpp"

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

}  // namespace airtube::app
