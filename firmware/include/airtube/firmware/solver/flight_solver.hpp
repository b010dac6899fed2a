#pragma once
/// @file
/// The solver at the flight controller's sizes: 12 states, 4 motor forces, N = 35, five bounded
/// states (x, y, z position for the tube; roll and pitch for the attitude limits).

#include "airtube/firmware/solver/dual_active_set.hpp"

namespace airtube::solver {

inline constexpr int kFlightHorizon = 35;
inline constexpr int kFlightStateBounds = 5;
/// Working-set capacity: 56 bounds held with equality at once (saturated soft bounds do not
/// count). The Schur factor grows with its square (12.5 KiB in double at 56); 56 keeps solver
/// plus problem data inside the 100 KiB budget (DESIGN.md, "Memory"). A solve that needs more
/// reports kWorkingSetFull.
inline constexpr int kFlightMaxActive = 56;

template <typename Scalar>
using FlightQp = OcpQp<Scalar, 12, 4, kFlightHorizon, kFlightStateBounds>;
template <typename Scalar>
using FlightSolver =
    DualActiveSetSolver<Scalar, 12, 4, kFlightHorizon, kFlightStateBounds, kFlightMaxActive>;

extern template class RiccatiFactorization<double, 12, 4, 35>;
extern template class RiccatiFactorization<float, 12, 4, 35>;
extern template class DualActiveSetSolver<double, 12, 4, 35, 5, kFlightMaxActive>;
extern template class DualActiveSetSolver<float, 12, 4, 35, 5, kFlightMaxActive>;

}  // namespace airtube::solver
