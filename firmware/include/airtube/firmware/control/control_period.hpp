#pragma once
/// @file
/// The one control period of the flight computer (the seed paper's 0.1 s): every default and
/// every grid of state times is written with these names.

#include <cstdint>

namespace airtube::control {

inline constexpr std::int64_t kControlPeriodUs = 100000;
/// The same period in seconds (the division is exact to the double nearest 0.1).
inline constexpr double kControlPeriodS = static_cast<double>(kControlPeriodUs) / 1e6;

}  // namespace airtube::control
