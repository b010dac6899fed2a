#pragma once
// Vector arithmetic on Point3 for the route code (private to firmware/src/route/): the plan and
// the path frame share it.
#include <cmath>

#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::route::point_math {

inline Point3 add(const Point3& a, const Point3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Point3 sub(const Point3& a, const Point3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Point3 scale(const Point3& a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline double dot(const Point3& a, const Point3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Point3 cross(const Point3& a, const Point3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Point3& a) {
  return std::sqrt(dot(a, a));
}
[[nodiscard]] inline bool finite(const Point3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
inline double minOf(double a, double b) {
  return a < b ? a : b;
}
inline double maxOf(double a, double b) {
  return a > b ? a : b;
}

}  // namespace airtube::route::point_math
