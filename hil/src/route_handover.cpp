#include "airtube/hil/route_handover.hpp"

namespace airtube::hil {

RouteHandover::RouteHandover(const route::RouteDescription& route,
                             const airtube::mission_t& mission)
    : route_(route) {
  commit_.num_stops = static_cast<std::uint8_t>(route.num_stops);
  commit_.profile = static_cast<std::uint8_t>(mission.profile == 1 ? 1 : 0);
  commit_.tube_frame = static_cast<std::uint8_t>(mission.tube_frame == 1 ? 1 : 0);
  commit_.controller = static_cast<std::uint8_t>(mission.controller == 1 ? 1 : 0);
  commit_.tube_radius_m = mission.tube_radius_m;
  commit_.attitude_limit_deg = mission.attitude_limit_deg;
  commit_.landing_tolerance_m = mission.landing_tolerance_m;
  commit_.route_crc = link::routeCrc32(route_, commit_);
}

RouteHandover::Answer RouteHandover::answer(const link::RouteAckMsg& ack) const {
  switch (ack.result) {
    case link::RouteAckMsg::kAccepted:
      // Accepted, but not what was sent (a frame changed on the way): not this route.
      return ack.route_crc == commit_.route_crc ? Answer::kAccepted : Answer::kResend;
    case link::RouteAckMsg::kCrcMismatch:
      return Answer::kResend;
    case link::RouteAckMsg::kLocked:
      return Answer::kLocked;
    default:
      return Answer::kRefused;
  }
}

}  // namespace airtube::hil
