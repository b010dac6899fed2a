#pragma once
/// @file
/// The route over the serial link, in one place for both sides: a route description turned into
/// its ROUTE_LIMITS, ROUTE_STOP and ROUTE_VIA messages (the bridge) and those messages applied
/// to a description (the firmware), and the CRC-32 that proves both hold the same route.

#include <cstdint>

#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::link {

RouteLimitsMsg limitsMessage(const route::RouteDescription& d);
RouteStopMsg stopMessage(const route::RouteDescription& d, int stop);
RouteViaMsg viaMessage(const route::RouteDescription& d, int stop, int via);

/// Starts a transfer: the limits, and every stop and via point forgotten.
void applyLimits(const RouteLimitsMsg& m, route::RouteDescription& d);
/// False when the index is outside the firmware's capacity (the message is refused).
[[nodiscard]] bool applyStop(const RouteStopMsg& m, route::RouteDescription& d);
[[nodiscard]] bool applyVia(const RouteViaMsg& m, route::RouteDescription& d);

/// CRC-32 over the payloads of ROUTE_LIMITS, of each of the commit's stops in index order, each
/// followed by its via points in order, and of ROUTE_COMMIT with route_crc = 0. A lost, stale
/// or corrupted entry on either side changes it.
std::uint32_t routeCrc32(const route::RouteDescription& d, const RouteCommitMsg& commit);

}  // namespace airtube::link
