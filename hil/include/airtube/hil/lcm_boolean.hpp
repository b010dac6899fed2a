#pragma once
/// @file
/// LCM's `boolean` is a signed byte in the generated C++ (0 or 1): the one conversion from bool.

#include <cstdint>

namespace airtube::hil {

[[nodiscard]] constexpr std::int8_t lcmBoolean(bool value) {
  return static_cast<std::int8_t>(value ? 1 : 0);
}

}  // namespace airtube::hil
