// airtube-fleet-frame: puts routes and flights into one frame for the fleet planner
// (tools/fleet). Every route has a frame of its own (a transverse Mercator through its own
// middle, from its first stop: local_route.hpp); a fleet needs one frame for all of them: the
// same projection (GeographicLib, WGS84, scale 1) on the fleet's central meridian, from the
// fleet's origin. Heights stay above ground.
//   --reference OUT: the flight computer's reference path of ROUTE (the plan airtube-fc builds
//   with the default speed-plan options), sampled every --dt-s, in the fleet frame.
//   --trajectory IN --out OUT: a flight's trajectory.csv (route frame) in the fleet frame.
#include <GeographicLib/Constants.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/route/flight_plan.hpp"
#include "airtube/route/local_route.hpp"
#include "airtube/route/speed_plan_cli.hpp"

namespace {

using namespace airtube;

/// The fleet's frame: x east, y north from (origin_lat, origin_lon), on its central meridian.
class FleetFrame {
 public:
  FleetFrame(double origin_lat_deg, double origin_lon_deg)
      : tm_(GeographicLib::Constants::WGS84_a(), GeographicLib::Constants::WGS84_f(), 1.0),
        lon0_deg_(origin_lon_deg) {
    tm_.Forward(lon0_deg_, origin_lat_deg, origin_lon_deg, x0_m_, y0_m_);
  }
  void toFrame(double lat_deg, double lon_deg, double& x_m, double& y_m) const {
    tm_.Forward(lon0_deg_, lat_deg, lon_deg, x_m, y_m);
    x_m -= x0_m_;
    y_m -= y0_m_;
  }

 private:
  GeographicLib::TransverseMercator tm_;
  double lon0_deg_;
  double x0_m_ = 0, y0_m_ = 0;
};

bool parseOrigin(const std::string& text, double& lat, double& lon) {
  char comma = 0;
  std::istringstream in(text);
  return static_cast<bool>(in >> lat >> comma >> lon) && comma == ',' && in.peek() == EOF &&
         std::abs(lat) <= 90 && std::abs(lon) <= 180;
}

}  // namespace

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-fleet-frame: a route's reference path, or a flight's trajectory, in the fleet's "
      "common frame (for tools/fleet)."};
  std::string route_file, origin_text, reference_out, trajectory_in, out;
  double dt_s = 0.5, attitude_limit_deg = 30;
  app.add_option("--route", route_file, "the route file")
      ->required()
      ->check(airtube::cli::ExistingFile);
  app.add_option("--origin", origin_text, "the fleet frame's origin LAT,LON (degrees)")->required();
  app.add_option("--reference", reference_out, "write the reference path here (CSV)");
  app.add_option("--dt-s", dt_s, "reference sample period (s)")
      ->check(airtube::cli::Range(0.01, 10.0))
      ->capture_default_str();
  app.add_option("--attitude-limit-deg", attitude_limit_deg, "as flown (the speed plan's tilt)")
      ->check(airtube::cli::Range(0.0, 89.0))
      ->capture_default_str();
  route::SpeedPlanCli speed;  // the forecast must be the flight's, so the plan is the same
  route::addSpeedPlanOptions(app, speed);
  app.add_option("--trajectory", trajectory_in, "a flight's trajectory.csv to convert")
      ->check(airtube::cli::ExistingFile);
  app.add_option("--out", out, "where the converted trajectory goes (CSV)");
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  double lat0 = 0, lon0 = 0;
  if (!parseOrigin(origin_text, lat0, lon0)) {
    std::cerr << "airtube-fleet-frame: --origin wants LAT,LON in degrees, got '" << origin_text
              << "'\n";
    return 2;
  }
  if (reference_out.empty() == (trajectory_in.empty() || out.empty())) {
    std::cerr << "airtube-fleet-frame: give either --reference OUT or --trajectory IN --out OUT\n";
    return 2;
  }
  const FleetFrame frame(lat0, lon0);
  route::RoutePlan plan;
  route::LocalRoute local;
  try {
    local = route::loadRoute(route_file, plan, route::toSpeedPlan(speed, attitude_limit_deg));
  } catch (const route::RouteError& e) {
    std::cerr << "airtube-fleet-frame: " << e.what() << "\n";
    return 2;
  }
  auto convert = [&](double x, double y, double& fx, double& fy) {
    double lat = 0, lon = 0;
    route::localToGeodetic(local, x, y, lat, lon);
    frame.toFrame(lat, lon, fx, fy);
  };

  if (!reference_out.empty()) {
    std::FILE* f = std::fopen(reference_out.c_str(), "w");
    if (f == nullptr) {
      std::cerr << "airtube-fleet-frame: cannot write " << reference_out << "\n";
      return 2;
    }
    std::fprintf(f, "t_s,x_m,y_m,z_m,leg\n");
    const double end_s = plan.durationS();
    const long n = static_cast<long>(std::ceil(end_s / dt_s));
    for (long i = 0; i <= n; ++i) {
      const double t = std::min(end_s, i * dt_s);
      const auto s = plan.sample(t);
      double x = 0, y = 0;
      convert(s.position_m.x, s.position_m.y, x, y);
      std::fprintf(f, "%.3f,%.3f,%.3f,%.3f,%d\n", t, x, y, s.position_m.z, s.leg);
    }
    return std::fclose(f) == 0 ? 0 : 2;
  }

  std::ifstream in(trajectory_in);
  std::string header;
  std::getline(in, header);
  // The columns t_s, x_m, y_m, z_m by name: the trajectory's other columns are left behind.
  std::vector<std::string> names;
  {
    std::istringstream h(header);
    for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  }
  auto column = [&](const char* name) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int ct = column("t_s"), cx = column("x_m"), cy = column("y_m"), cz = column("z_m");
  if (ct < 0 || cx < 0 || cy < 0 || cz < 0) {
    std::cerr << "airtube-fleet-frame: " << trajectory_in << ":1: no t_s, x_m, y_m, z_m columns\n";
    return 2;
  }
  std::FILE* f = std::fopen(out.c_str(), "w");
  if (f == nullptr) {
    std::cerr << "airtube-fleet-frame: cannot write " << out << "\n";
    return 2;
  }
  std::fprintf(f, "t_s,x_m,y_m,z_m\n");
  long line_no = 1;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    std::vector<double> v;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    if (static_cast<int>(v.size()) != static_cast<int>(names.size())) {
      std::cerr << "airtube-fleet-frame: " << trajectory_in << ":" << line_no << ": " << v.size()
                << " fields, the header has " << names.size() << "\n";
      std::fclose(f);
      return 2;
    }
    double x = 0, y = 0;
    convert(v[cx], v[cy], x, y);
    std::fprintf(f, "%.3f,%.3f,%.3f,%.3f\n", v[ct], x, y, v[cz]);
  }
  return std::fclose(f) == 0 ? 0 : 2;
}
