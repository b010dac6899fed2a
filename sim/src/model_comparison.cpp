#include "airtube/sim/model_comparison.hpp"

#include <algorithm>
#include <cmath>

#include "airtube/firmware/model/mixer.hpp"
#include "airtube/firmware/units.hpp"

namespace airtube::sim {
namespace {
constexpr double kStartAltitudeM = 100.0;
}  // namespace

std::vector<Forces> tiltManoeuvreInputs(const Params& params, const TiltManoeuvre& manoeuvre) {
  const int steps = static_cast<int>(std::lround(manoeuvre.duration_s / manoeuvre.dt_s));
  const double omega = 2.0 * kPi / manoeuvre.duration_s;
  const double peak_rad = manoeuvre.peak_pitch_deg * kDegToRad;
  std::vector<Forces> inputs;
  inputs.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    // A sin^2(pi t / T) = A/2 (1 - cos(omega t)); its second derivative A/2 omega^2 cos(omega t),
    // taken at the middle of the hold period.
    const double t_mid = (k + 0.5) * manoeuvre.dt_s;
    const double pitch_acc = 0.5 * peak_rad * omega * omega * std::cos(omega * t_mid);
    const double roll_acc = 0.5 * pitch_acc;
    Eigen::Vector4d wrench(params.mass_kg * params.gravity_mps2, params.jxx_kgm2 * roll_acc,
                           params.jyy_kgm2 * pitch_acc, 0.0);
    inputs.push_back(model::wrenchToForces(params, wrench));
  }
  return inputs;
}

std::vector<ComparisonSample> compareModels(const Params& params, const TiltManoeuvre& manoeuvre,
                                            double substep_s) {
  const auto linear_model = model::discretize(model::continuousLinearModel(params), manoeuvre.dt_s,
                                              manoeuvre.discretization);
  NonlinearPlant plant(params, PlantConfig{substep_s, false});
  AeroConfig paper_model;  // the paper's Fig. 2 compares the two models without drag
  paper_model.airspeed_drag = false;
  plant.setAero(paper_model);
  State start = State::Zero();
  start(model::kPosZ) = kStartAltitudeM;
  plant.reset(start);
  State linear = start;

  const std::vector<Forces> inputs = tiltManoeuvreInputs(params, manoeuvre);
  std::vector<ComparisonSample> samples;
  samples.reserve(inputs.size() + 1);
  auto record = [&](double t, const Forces& f) {
    const Eigen::Vector3d diff = linear.head<3>() - plant.state().head<3>();
    samples.push_back(ComparisonSample{t, linear, plant.state(), f, diff.norm(),
                                       diff.head<2>().norm(), std::abs(diff(2))});
  };
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    record(static_cast<double>(k) * manoeuvre.dt_s, inputs[k]);
    linear = linear_model.a * linear + linear_model.b * inputs[k] + linear_model.c;
    plant.advance(inputs[k], manoeuvre.dt_s);
  }
  record(static_cast<double>(inputs.size()) * manoeuvre.dt_s, inputs.back());
  return samples;
}

ComparisonSummary summarize(const TiltManoeuvre& manoeuvre,
                            const std::vector<ComparisonSample>& samples) {
  ComparisonSummary s{manoeuvre.peak_pitch_deg, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (const auto& sample : samples) {
    const double tilt = std::max(std::abs(sample.nonlinear(model::kRoll)),
                                 std::abs(sample.nonlinear(model::kPitch)));
    s.max_tilt_deg = std::max(s.max_tilt_deg, tilt / kDegToRad);
    s.max_position_error_m = std::max(s.max_position_error_m, sample.position_error_m);
    s.max_horizontal_error_m = std::max(s.max_horizontal_error_m, sample.horizontal_error_m);
    s.max_vertical_error_m = std::max(s.max_vertical_error_m, sample.vertical_error_m);
  }
  if (!samples.empty()) {
    s.displacement_m = (samples.back().linear.head<3>() - samples.front().linear.head<3>()).norm();
  }
  if (s.displacement_m > 0) {
    s.relative_error = s.max_position_error_m / s.displacement_m;
    s.relative_horizontal_error = s.max_horizontal_error_m / s.displacement_m;
  }
  return s;
}

}  // namespace airtube::sim
