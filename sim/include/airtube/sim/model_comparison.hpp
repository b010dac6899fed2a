#pragma once
/// @file
/// The paper's Fig. 2 check: one input sequence through the discrete linear model and through
/// the nonlinear plant, compared step by step.

#include <vector>

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/sim/nonlinear_plant.hpp"

namespace airtube::sim {

/// A smooth tilt manoeuvre from hover: pitch follows A sin^2(pi t / T) and roll half of that,
/// so the vehicle leans to the peak angle and back while total thrust stays at m g. The torques
/// are those that make the *linear* model follow the profile exactly (n = J d2(angle)/dt2).
struct TiltManoeuvre {
  double peak_pitch_deg = 30.0;
  double duration_s = 10.0;
  double dt_s = 0.1;  ///< input hold period, the controller's Ts
  model::Discretization discretization = model::Discretization::kZeroOrderHold;
};

/// One sample of the comparison (at the start of each hold period and at the end).
struct ComparisonSample {
  double time_s;
  State linear;
  State nonlinear;
  Forces forces_n;
  double position_error_m;    ///< |s_linear - s_nonlinear|
  double horizontal_error_m;  ///< the same in the x-y plane
  double vertical_error_m;    ///< |z_linear - z_nonlinear|
};

/// Summary of a run.
struct ComparisonSummary {
  double peak_pitch_deg;
  double max_tilt_deg;               ///< largest |roll| or |pitch| reached by the nonlinear plant
  double max_position_error_m;       ///< over the manoeuvre
  double max_horizontal_error_m;     ///< x-y part: the small-angle error of the tilt (sin vs angle)
  double max_vertical_error_m;       ///< z part: the linear model ignores the cos(tilt) thrust loss
  double displacement_m;             ///< distance between start and end of the linear trajectory
  double relative_error;             ///< max_position_error_m / displacement_m
  double relative_horizontal_error;  ///< max_horizontal_error_m / displacement_m
};

/// Builds the input sequence of a manoeuvre (one force vector per hold period).
std::vector<Forces> tiltManoeuvreInputs(const Params& params, const TiltManoeuvre& manoeuvre);

/// Runs the inputs through both models from hover at the origin (100 m up so the ground never
/// interferes). The plant integrates with RK4 at `substep_s`.
std::vector<ComparisonSample> compareModels(const Params& params, const TiltManoeuvre& manoeuvre,
                                            double substep_s = 1e-3);

/// Summarises a comparison run.
ComparisonSummary summarize(const TiltManoeuvre& manoeuvre,
                            const std::vector<ComparisonSample>& samples);

}  // namespace airtube::sim
