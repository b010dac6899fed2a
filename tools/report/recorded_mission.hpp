#pragma once
/// @file
/// The mission a flight record holds (the flight computer's MISSION messages): what
/// airtube-report reports the flight against when it is not told.

#include <string>

#include "airtube/hil/key_ring.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/mission/mission_config.hpp"

namespace airtube::report {

enum class RecordedMission {
  kFound,      ///< the first mission the receivers would have believed
  kAbsent,     ///< none (a record made before missions were recorded, or only forged ones)
  kUnreadable  ///< the log cannot be read, or its believed mission is out of range (`error`)
};

/// Reads `log_path` for the first mission message signed by the flight computer (checked with
/// `keys`; null: an insecure record, every mission message believed) and decodes it into `out`.
[[nodiscard]] RecordedMission findMission(const std::string& log_path, const hil::Channels& ch,
                                          const hil::KeyRing* keys, mission::MissionConfig& out,
                                          std::string& error);

}  // namespace airtube::report
