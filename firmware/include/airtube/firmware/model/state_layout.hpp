#pragma once
/// @file
/// Index layout of the vehicle state and input vectors (seed paper, section 3).

namespace airtube::model {

/// Number of states: position (3), velocity (3), ZYX Euler angles (3), body rates (3).
inline constexpr int kNumStates = 12;
/// Number of inputs: the four motor forces, each along the body 3-axis.
inline constexpr int kNumInputs = 4;

/// State indices. Positions in m (x east, y north, z up), velocities in m/s, angles in rad,
/// body rates in rad/s.
enum StateIndex : int {
  kPosX = 0,
  kPosY = 1,
  kPosZ = 2,
  kVelX = 3,
  kVelY = 4,
  kVelZ = 5,
  kRoll = 6,
  kPitch = 7,
  kYaw = 8,
  kRateP = 9,
  kRateQ = 10,
  kRateR = 11,
};

}  // namespace airtube::model
