#pragma once
/// @file
/// Every time the plant's vehicle meets the ground from the air, and whether that was a landing
/// or a crash. The limits are the one place that says what a crash is (docs/flight-core.md
/// "Outcomes"): faster than kCrashDownMps down, kCrashAcrossMps across, or tilted past
/// kCrashTiltDeg at the moment of contact. Every summary, report, campaign and fleet takes its
/// verdict from here.

#include <string>
#include <vector>

#include "airtube/sim/nonlinear_dynamics.hpp"

namespace airtube::sim {

/// A contact faster than this downward (m/s) is a crash: skids and gear are built for less.
inline constexpr double kCrashDownMps = 3.0;
/// A contact faster than this across the ground (m/s) is a crash: the skids catch and it tips.
inline constexpr double kCrashAcrossMps = 1.5;
/// A contact tilted past this in roll or pitch (deg) is a crash: a rotor or an arm meets the
/// ground first.
inline constexpr double kCrashTiltDeg = 15.0;

/// The vehicle at the moment it met the ground.
struct GroundContact {
  double t_s = 0;         ///< plant time of the contact
  double down_mps = 0;    ///< vertical speed, downward positive
  double across_mps = 0;  ///< horizontal speed
  double roll_deg = 0;    ///< at the contact
  double pitch_deg = 0;
  double x_m = 0, y_m = 0;  ///< where

  /// Empty for a landing; otherwise every limit the contact broke, e.g. "43.0 m/s down".
  [[nodiscard]] std::string crashReason() const;
  [[nodiscard]] bool crashed() const { return !crashReason().empty(); }
};

/// The contact of a vehicle whose state `x` has just met the ground at time t_s (its velocity
/// and attitude still those of the air).
[[nodiscard]] GroundContact contactOf(const State& x, double t_s);

/// The contacts of a sequence of sampled states (a flight's record, one a period): each step on
/// the ground (z <= 0) after one in the air, with the velocity and attitude of the last step in
/// the air. What a report read back from a log can know; a plant records contacts exactly.
[[nodiscard]] std::vector<GroundContact> contactsOfSamples(const std::vector<State>& states,
                                                           double period_s);

/// The worst contact (a crash before a landing, then the fastest downward); nullptr for none.
[[nodiscard]] const GroundContact* worstContact(const std::vector<GroundContact>& contacts);

/// One line for a summary: how many contacts, and the worst with its verdict, e.g.
/// "2 ground contacts, the worst CRASHED at 412.3 s: 43.0 m/s down (limit 3.0), tilted 178 deg".
[[nodiscard]] std::string describeContacts(const std::vector<GroundContact>& contacts);

}  // namespace airtube::sim
