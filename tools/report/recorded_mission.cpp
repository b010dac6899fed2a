#include "recorded_mission.hpp"

#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <optional>

#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission_t.hpp"

namespace airtube::report {

RecordedMission findMission(const std::string& log_path, const hil::Channels& ch,
                            const hil::KeyRing* keys, mission::MissionConfig& out,
                            std::string& error) {
  lcm::LogFile log(log_path, "r");
  if (!log.good()) {
    error = "cannot read the LCM log";
    return RecordedMission::kUnreadable;
  }
  std::optional<hil::LogVerifier> verifier;
  if (keys != nullptr) verifier.emplace(*keys, ch);
  const auto m = std::make_unique<airtube::mission_t>();  // 8 KiB of route text
  for (const lcm::LogEvent* ev = log.readNextEvent(); ev != nullptr; ev = log.readNextEvent()) {
    // Either flight computer's (a hot standby's B flies the same mission; A may have died
    // before its first one reached the record).
    if ((ev->channel != ch.mission() && ev->channel != ch.mission(hil::Computer::kB)) ||
        ev->data == nullptr) {
      continue;
    }
    if (verifier && verifier->check(ev->channel, static_cast<const std::uint8_t*>(ev->data),
                                    static_cast<std::size_t>(ev->datalen),
                                    ev->timestamp) != link::AuthVerdict::kAccepted) {
      continue;  // forged, replayed or broken: not the flight computer's
    }
    if (m->decode(ev->data, 0, ev->datalen) != ev->datalen) continue;
    if (!mission::fromRecord(*m, out, error)) return RecordedMission::kUnreadable;
    return RecordedMission::kFound;
  }
  return RecordedMission::kAbsent;
}

}  // namespace airtube::report
