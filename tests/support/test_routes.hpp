#pragma once
/// @file
/// Routes the firmware tests share, in the firmware's own description (no route file, no heap).

#include <cstring>

#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::testing {

/// Two legs: A -> (via, a 90 deg corner) -> B, then B -> C straight; 50 m/s cruise, 10 s dwell.
inline route::RouteDescription twoLegTestRoute() {
  route::RouteDescription d;
  d.num_stops = 3;
  d.stop[0] = {0, 0, 0};
  d.stop[1] = {3000, 3000, 0};
  d.stop[2] = {6000, 3000, 0};
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  std::strcpy(d.stop_name[2], "C");
  d.num_via[1] = 1;
  d.via[1][0] = {0, 3000, 100};
  d.limits.cruise_speed_mps = 50;
  d.limits.dwell_s = 10;
  return d;
}

}  // namespace airtube::testing
