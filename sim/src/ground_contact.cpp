#include "airtube/sim/ground_contact.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "airtube/firmware/model/state_layout.hpp"
#include "airtube/firmware/units.hpp"

namespace airtube::sim {

std::string GroundContact::crashReason() const {
  std::string reason;
  char part[64];
  auto add = [&](const char* text) {
    if (!reason.empty()) reason += ", ";
    reason += text;
  };
  if (down_mps > kCrashDownMps) {
    std::snprintf(part, sizeof part, "%.1f m/s down (limit %.1f)", down_mps, kCrashDownMps);
    add(part);
  }
  if (across_mps > kCrashAcrossMps) {
    std::snprintf(part, sizeof part, "%.1f m/s across (limit %.1f)", across_mps, kCrashAcrossMps);
    add(part);
  }
  const double tilt_deg = std::max(std::fabs(roll_deg), std::fabs(pitch_deg));
  if (tilt_deg > kCrashTiltDeg) {
    std::snprintf(part, sizeof part, "tilted %.0f deg (limit %.0f)", tilt_deg, kCrashTiltDeg);
    add(part);
  }
  return reason;
}

GroundContact contactOf(const State& x, double t_s) {
  GroundContact c;
  c.t_s = t_s;
  c.down_mps = std::max(0.0, -x(model::kVelZ));
  c.across_mps = std::hypot(x(model::kVelX), x(model::kVelY));
  // The attitude as the ground sees it: wrapped to (-180, 180] so that inverted reads 180.
  auto wrapDeg = [](double rad) { return std::remainder(rad, 2 * kPi) * 180 / kPi; };
  c.roll_deg = wrapDeg(x(model::kRoll));
  c.pitch_deg = wrapDeg(x(model::kPitch));
  c.x_m = x(model::kPosX);
  c.y_m = x(model::kPosY);
  return c;
}

std::vector<GroundContact> contactsOfSamples(const std::vector<State>& states, double period_s) {
  std::vector<GroundContact> contacts;
  for (std::size_t i = 1; i < states.size(); ++i) {
    if (states[i](model::kPosZ) <= 0.0 && states[i - 1](model::kPosZ) > 0.0) {
      contacts.push_back(contactOf(states[i - 1], static_cast<double>(i) * period_s));
    }
  }
  return contacts;
}

const GroundContact* worstContact(const std::vector<GroundContact>& contacts) {
  const GroundContact* worst = nullptr;
  for (const GroundContact& c : contacts) {
    if (worst == nullptr || (c.crashed() && !worst->crashed()) ||
        (c.crashed() == worst->crashed() && c.down_mps > worst->down_mps)) {
      worst = &c;
    }
  }
  return worst;
}

std::string describeContacts(const std::vector<GroundContact>& contacts) {
  const GroundContact* worst = worstContact(contacts);
  if (worst == nullptr) return "no ground contact from the air";
  char line[256];
  const std::string reason = worst->crashReason();
  if (reason.empty()) {
    std::snprintf(line, sizeof line,
                  "%zu ground contact(s), all landings; the hardest at %.1f s: %.2f m/s down, "
                  "%.2f m/s across, tilted %.1f deg",
                  contacts.size(), worst->t_s, worst->down_mps, worst->across_mps,
                  std::max(std::fabs(worst->roll_deg), std::fabs(worst->pitch_deg)));
  } else {
    std::snprintf(line, sizeof line, "%zu ground contact(s); CRASHED at %.1f s: %s",
                  contacts.size(), worst->t_s, reason.c_str());
  }
  return line;
}

}  // namespace airtube::sim
