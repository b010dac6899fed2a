#pragma once
/// @file
/// The solver at the flight controller's sizes: the vehicle's 12 states and 4 motor forces,
/// N = 35, five bounded states (x, y, z position for the tube; roll and pitch for the attitude
/// limits). The sizes are named once here; every template argument and message size that must
/// agree with them is written with these names or checked against them by a static_assert.

#include "airtube/firmware/model/state_layout.hpp"
#include "airtube/firmware/solver/dual_active_set.hpp"

namespace airtube::solver {

inline constexpr int kFlightStates = model::kNumStates;
inline constexpr int kFlightInputs = model::kNumInputs;
inline constexpr int kFlightHorizon = 35;
/// The predicted trajectory has the horizon's stages and the present: kFlightHorizon + 1 points.
inline constexpr int kFlightTrajectoryPoints = kFlightHorizon + 1;
inline constexpr int kFlightStateBounds = 5;
/// Working-set capacity: 56 bounds held with equality at once (saturated soft bounds do not
/// count). The Schur factor grows with its square (12.5 KiB in double at 56); 56 keeps solver
/// plus problem data inside the 100 KiB budget (DESIGN.md, "Memory"). A solve that needs more
/// reports kWorkingSetFull.
inline constexpr int kFlightMaxActive = 56;

template <typename Scalar>
using FlightQp = OcpQp<Scalar, kFlightStates, kFlightInputs, kFlightHorizon, kFlightStateBounds>;
template <typename Scalar>
using FlightSolver = DualActiveSetSolver<Scalar, kFlightStates, kFlightInputs, kFlightHorizon,
                                         kFlightStateBounds, kFlightMaxActive>;
template <typename Scalar>
using FlightFactorization =
    RiccatiFactorization<Scalar, kFlightStates, kFlightInputs, kFlightHorizon>;

// Compiled once each, in firmware/src/solver/flight_solver_{double,float}.cpp.
extern template class RiccatiFactorization<double, kFlightStates, kFlightInputs, kFlightHorizon>;
extern template class RiccatiFactorization<float, kFlightStates, kFlightInputs, kFlightHorizon>;
extern template class DualActiveSetSolver<double, kFlightStates, kFlightInputs, kFlightHorizon,
                                          kFlightStateBounds, kFlightMaxActive>;
extern template class DualActiveSetSolver<float, kFlightStates, kFlightInputs, kFlightHorizon,
                                          kFlightStateBounds, kFlightMaxActive>;

}  // namespace airtube::solver
