#pragma once
/// @file
/// The constants of angle units: the one definition of pi in the tree.

namespace airtube {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace airtube
