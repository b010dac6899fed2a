#pragma once
/// @file
/// A rogue publisher for the tests (airtube-lcm-forge): it listens to a flight, then sends
/// well-formed hostile messages, each kind in a burst a number of real states apart. The kinds
/// are listed at the top of lcm_forger.cpp. Every receiver must drop and count all of them and
/// keep flying.

#include <string>
#include <vector>

#include "airtube/hil/key_ring.hpp"

namespace airtube::hil {

struct ForgeOptions {
  std::string url, prefix;
  std::vector<std::string> kinds;  ///< in order; parseForgeKinds
  long after = 300, every = 60;    ///< real states before the first kind, and between two
  double timeout_s = 120;          ///< give up after this many wall seconds
  double flood_rate_hz = 20000, flood_s = 5;  ///< the flood kind
  std::string capture_file;  ///< at the end: the signed messages captured, for another run
  std::string replay_file;   ///< before the flight: another run's capture, played back
};

/// "all", or kinds separated by commas. False, naming the unknown kind, for one that is not.
[[nodiscard]] bool parseForgeKinds(const std::string& text, std::vector<std::string>& out,
                                   std::string& error);

/// Runs the forger on `o`; `vehicle_key` (may be null) is an insider's key ring. The exit code:
/// 0, 2 for an unreadable replay file, 3 on an LCM error, 4 when the flight did not come.
[[nodiscard]] int runForger(const ForgeOptions& o, const KeyRing* vehicle_key);

}  // namespace airtube::hil
