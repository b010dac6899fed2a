#include "airtube/firmware/app/dead_reckoning.hpp"

namespace airtube::app {

void DeadReckoning::setup(const model::VehicleParams<double>& params, double period_s) {
  period_model_ = model::discretize(model::continuousLinearModel(params), period_s,
                                    model::Discretization::kZeroOrderHold);
  period_s_ = period_s;
  anchored_ = false;
}

void DeadReckoning::anchor(const State& x, double t_s, const Eigen::Vector4d& force_n) {
  predicted_ = x;
  predicted_t_s_ = t_s;
  force_n_ = force_n;
  anchored_ = true;
}

const DeadReckoning::State& DeadReckoning::predictAt(double t_s) {
  // Half a period of slack: mission times are multiples of the period, computed in double.
  for (int i = 0; i < kMaxPeriodsPerCall && predicted_t_s_ + period_s_ <= t_s + 0.5 * period_s_;
       ++i) {
    predicted_ = period_model_.a * predicted_ + period_model_.b * force_n_ + period_model_.c;
    predicted_t_s_ += period_s_;
  }
  return predicted_;
}

}  // namespace airtube::app
