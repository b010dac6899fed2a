#pragma once
/// @file
/// Every definition of DualActiveSetSolver, for the units that instantiate a size (the flight
/// sizes in firmware/src/solver, the contouring controller's, the tests'). Everything else
/// includes dual_active_set.hpp and an extern template declaration of its size.
///
/// The definitions by responsibility:
/// - dual_active_set_rows_impl.hpp: a row's bounds, weights, value, target and multiplier box;
///   the problem check; the scan for the most violated row;
/// - dual_active_set_passes_impl.hpp: the Riccati passes (the iterate, a response);
/// - dual_active_set_working_set_impl.hpp: rows leaving or changing stretch, the refinement;
/// - dual_active_set_warm_start_impl.hpp: the warm start and the shift between periods;
/// - dual_active_set_kkt_impl.hpp: the ending and the KKT report;
/// - dual_active_set_solve_impl.hpp: setup and solve in its named steps.

#include "airtube/firmware/solver/dual_active_set_solve_impl.hpp"
