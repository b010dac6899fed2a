#pragma once
/// @file
/// Handing a route to a board over the serial link: the mission's commit with the route's
/// CRC-32, every frame of one transfer in order (limits, each stop and its via points, the
/// commit), and what the board's acknowledgement means (taken, send it again, or refused for
/// good). No I/O: the serial bridge sends what transfer() gives and resends on kResend.

#include <cstdint>

#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/firmware/link/route_transfer.hpp"
#include "airtube/firmware/route/route_plan.hpp"
#include "airtube/mission_t.hpp"

namespace airtube::hil {

class RouteHandover {
 public:
  /// The route as the flight computer holds it and the mission it flies (its profile, tube,
  /// controller and limits go into the commit, and so under the CRC).
  RouteHandover(const route::RouteDescription& route, const airtube::mission_t& mission);

  [[nodiscard]] const link::RouteCommitMsg& commit() const { return commit_; }
  [[nodiscard]] std::uint32_t crc() const { return commit_.route_crc; }
  [[nodiscard]] const route::RouteDescription& route() const { return route_; }

  /// Every message of one transfer, in order, to `send` (called with each message).
  template <typename Send>
  void transfer(Send&& send) const {
    send(link::limitsMessage(route_));
    for (int i = 0; i < route_.num_stops; ++i) {
      send(link::stopMessage(route_, i));
      for (int v = 0; v < route_.num_via[i]; ++v) send(link::viaMessage(route_, i, v));
    }
    send(commit_);
  }

  enum class Answer : std::uint8_t {
    kAccepted,  ///< the board holds this route (its CRC is ours) and flies it
    kResend,    ///< what it received differs from what was sent: send it again
    kLocked,    ///< refused: the board is armed or airborne, and keeps its route
    kRefused,   ///< refused for good: the plan or the controller cannot be set up
  };
  [[nodiscard]] Answer answer(const link::RouteAckMsg& ack) const;

 private:
  route::RouteDescription route_;
  link::RouteCommitMsg commit_;
};

}  // namespace airtube::hil
