#include "airtube/firmware/link/route_transfer.hpp"

namespace airtube::link {

RouteLimitsMsg limitsMessage(const route::RouteDescription& d) {
  RouteLimitsMsg m;
  m.cruise_altitude_m = d.limits.cruise_altitude_m;
  m.cruise_speed_mps = d.limits.cruise_speed_mps;
  m.max_accel_mps2 = d.limits.max_accel_mps2;
  m.max_climb_mps = d.limits.max_climb_mps;
  m.dwell_s = d.limits.dwell_s;
  m.drag_per_mass_1pm = d.limits.drag_per_mass_1pm;
  m.forecast_wind_east_mps = d.limits.forecast_wind_east_mps;
  m.forecast_wind_north_mps = d.limits.forecast_wind_north_mps;
  m.tilt_limit_deg = d.limits.tilt_limit_deg;
  m.tilt_margin_deg = d.limits.tilt_margin_deg;
  return m;
}

RouteStopMsg stopMessage(const route::RouteDescription& d, int stop) {
  RouteStopMsg m;
  m.index = static_cast<std::uint8_t>(stop);
  m.x_m = d.stop[stop].x;
  m.y_m = d.stop[stop].y;
  for (int c = 0; c < 47; ++c) m.name[c] = d.stop_name[stop][c];
  m.name[47] = '\0';
  return m;
}

RouteViaMsg viaMessage(const route::RouteDescription& d, int stop, int via) {
  RouteViaMsg m;
  m.stop = static_cast<std::uint8_t>(stop);
  m.via = static_cast<std::uint8_t>(via);
  m.x_m = d.via[stop][via].x;
  m.y_m = d.via[stop][via].y;
  m.z_m = d.via[stop][via].z;
  return m;
}

void applyLimits(const RouteLimitsMsg& m, route::RouteDescription& d) {
  d.limits.cruise_altitude_m = m.cruise_altitude_m;
  d.limits.cruise_speed_mps = m.cruise_speed_mps;
  d.limits.max_accel_mps2 = m.max_accel_mps2;
  d.limits.max_climb_mps = m.max_climb_mps;
  d.limits.dwell_s = m.dwell_s;
  d.limits.drag_per_mass_1pm = m.drag_per_mass_1pm;
  d.limits.forecast_wind_east_mps = m.forecast_wind_east_mps;
  d.limits.forecast_wind_north_mps = m.forecast_wind_north_mps;
  d.limits.tilt_limit_deg = m.tilt_limit_deg;
  d.limits.tilt_margin_deg = m.tilt_margin_deg;
  d.num_stops = 0;
  for (int i = 0; i < route::kMaxStops; ++i) {
    d.num_via[i] = 0;
    d.stop[i] = route::Point3{};
    d.stop_name[i][0] = '\0';
  }
}

bool applyStop(const RouteStopMsg& m, route::RouteDescription& d) {
  if (m.index >= route::kMaxStops) return false;
  d.stop[m.index] = route::Point3{m.x_m, m.y_m, 0};
  static_assert(RouteStopMsg::kNameBytes == route::kMaxStopNameLength + 1,
                "a stop's name fits the route description's buffer");
  for (int c = 0; c < RouteStopMsg::kNameBytes; ++c) d.stop_name[m.index][c] = m.name[c];
  d.num_via[m.index] = 0;
  return true;
}

bool applyVia(const RouteViaMsg& m, route::RouteDescription& d) {
  if (m.stop >= route::kMaxStops || m.via >= route::kMaxViaPerLeg) return false;
  d.via[m.stop][m.via] = route::Point3{m.x_m, m.y_m, m.z_m};
  if (d.num_via[m.stop] < m.via + 1) d.num_via[m.stop] = m.via + 1;
  return true;
}

std::uint32_t routeCrc32(const route::RouteDescription& d, const RouteCommitMsg& commit) {
  std::uint8_t buf[kMaxPayload];
  std::uint32_t crc = 0;
  auto add = [&](std::size_t n) { crc = crc32(buf, n, crc); };
  add(limitsMessage(d).encode(buf, sizeof buf));
  const int stops = commit.num_stops < route::kMaxStops ? commit.num_stops : route::kMaxStops;
  for (int i = 0; i < stops; ++i) {
    add(stopMessage(d, i).encode(buf, sizeof buf));
    for (int v = 0; v < d.num_via[i] && v < route::kMaxViaPerLeg; ++v) {
      add(viaMessage(d, i, v).encode(buf, sizeof buf));
    }
  }
  RouteCommitMsg c = commit;
  c.route_crc = 0;
  add(c.encode(buf, sizeof buf));
  return crc;
}

}  // namespace airtube::link
