// Progress as a decision: the economic speed of the time-energy weight, and the progress MPC's
// decisions along a route, each certified by the independent KKT checker, inside the speed,
// acceleration and jerk limits, waiting for the vehicle and for the departure after a dwell.
#include <catch2/catch.hpp>
#include <cmath>

#include "airtube/firmware/control/progress_mpc.hpp"
#include "dense_ocp.hpp"
#include "test_routes.hpp"

using namespace airtube;

namespace {

/// Per metre of steady level cruise (J/m) at v, with the time valued at lambda (W): the economic
/// speed's own objective, written out independently of the firmware's.
double costPerMetre(double v, double lambda_w) {
  const double rho = 1.225, cda = 1.5, area = 12.566, m = 800, g = 9.81;
  const double drag = 0.5 * rho * cda * v * v;
  const double thrust = std::hypot(m * g, drag) / 4;
  const double power = 4 * std::pow(thrust, 1.5) / std::sqrt(2 * rho * area) + drag * v;
  return (power + lambda_w) / v;
}

using Progress = control::ProgressMpc<double>;

}  // namespace

TEST_CASE("the economic speed minimises energy plus the time's value per metre",
          "[control][progress]") {
  control::ProgressConfig c;
  const double hover_w = 4 * std::pow(800 * 9.81 / 4, 1.5) / std::sqrt(2 * 1.225 * 12.566);
  double last = 0;
  for (double w : {0.0, 0.25, 0.5, 0.75, 0.9}) {
    c.time_energy_weight = w;
    const double v = control::economicSpeedMps(c, 800, 9.81, 80);
    const double lambda = w / (1 - w) * hover_w;
    // A minimum: no better speed a little faster or slower.
    CHECK(costPerMetre(v, lambda) <= costPerMetre(v + 0.5, lambda));
    CHECK(costPerMetre(v, lambda) <= costPerMetre(v - 0.5, lambda));
    CHECK(v > last);  // the more time is worth, the faster
    last = v;
  }
  c.time_energy_weight = 0;
  const double v_min_energy = control::economicSpeedMps(c, 800, 9.81, 80);
  CHECK(v_min_energy > 28);  // the best range of the 800 kg vehicle with 1.5 m^2 of drag area
  CHECK(v_min_energy < 36);
  c.time_energy_weight = 1;
  CHECK(control::economicSpeedMps(c, 800, 9.81, 50) == 50);  // minimum time: the limit
  c.time_energy_weight = 0;
  CHECK(control::economicSpeedMps(c, 800, 9.81, 20) <= 20);  // capped by the limit
  // Out of range.
  c.time_energy_weight = 1.5;
  CHECK_FALSE(control::progressConfigValid(c));
  c.time_energy_weight = NAN;
  CHECK_FALSE(control::progressConfigValid(c));
  // The reference's share of the bound: at most all of it, at least half.
  control::ProgressConfig share;
  CHECK(control::progressConfigValid(share));
  for (const double bad : {0.49, 1.01, double(NAN)}) {
    share.reference_share = bad;
    CHECK_FALSE(control::progressConfigValid(share));
  }
  share.reference_share = 1.0;
  CHECK(control::progressConfigValid(share));
  share.reference_share = 0.5;
  CHECK(control::progressConfigValid(share));
}

TEST_CASE(
    "the progress decisions along a route: certified, inside the limits, at rest at the "
    "stops, away only after the departure",
    "[control][progress]") {
  static route::RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == route::PlanError::kOk);
  static Progress progress;
  control::ProgressConfig config;
  config.limits.blend_deviation_m = 4.0;
  const double ts = 0.1;
  REQUIRE(progress.setup(config, ts, 800, 9.81));
  REQUIRE(progress.preparePath(plan));
  progress.restart(1.0);  // leave the first stop at t = 1 s
  Eigen::Matrix<double, 3, Progress::kHorizon + 1> pos, vel;
  const route::ProgressLimits& lim = config.limits;
  int solved = 0, certified = 0;
  double worst_kkt = 0, last_a = 0, last_v = 0;
  bool arrived_b = false, waited_b = false;
  double t = 0, arrival_s = -1;
  for (int k = 0; k < 20000 && progress.lastStatus() != control::ProgressStatus::kFinished; ++k) {
    t = k * ts;
    // The vehicle exactly where the window starts, moving with it.
    const Eigen::Vector3d p = k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(pos.col(0));
    const Eigen::Vector3d v = k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(vel.col(0));
    const int piece_before = progress.piece();
    const control::ProgressStatus s = progress.step(p, v, t, pos, vel);
    // A piece is left only from rest at its end: the window's speed before the switch.
    if (progress.piece() != piece_before) CHECK(last_v <= 0.1);
    REQUIRE(s != control::ProgressStatus::kNoPath);
    REQUIRE(s != control::ProgressStatus::kStopped);
    REQUIRE(s != control::ProgressStatus::kShiftedPlan);
    if (t < 1.0 - 1e-9) CHECK(s == control::ProgressStatus::kWaiting);
    if (s == control::ProgressStatus::kSolved) {
      ++solved;
      if (solved % 25 == 1) {  // the dense checker is slow: every 25th decision
        const testing::KktCheck kkt =
            testing::checkKkt(progress.qp(), progress.solver().solution(),
                              [&](int row) { return progress.solver().multiplier(row); });
        worst_kkt = std::max(worst_kkt, kkt.worst());
        ++certified;
      }
    }
    // The window's start within the limits (the soft rows hold exactly here).
    const double speed = progress.speedMps(), accel = progress.accelMps2();
    const route::PieceSample here = progress.path().sample(progress.piece(), progress.sigmaM());
    CHECK(speed >= -1e-9);
    // The bound is taken where the last decision predicted each stage, not where it lands: at
    // the start of a braking the two differ, by less than 0.1 m/s in speed.
    CHECK(speed <= progress.path().brakingSpeedLimit(progress.piece(), progress.sigmaM()) + 0.1);
    CHECK(std::fabs(accel) <= here.accel_limit_mps2 + 1e-6);
    if (s == control::ProgressStatus::kSolved && k > 0) {
      CHECK(std::fabs(accel - last_a) <= lim.jerk_mps3 * ts + 1e-6);
      CHECK(std::fabs(speed - last_v) <= lim.longitudinal_accel_mps2 * ts + 1e-6);
    }
    last_a = accel;
    last_v = speed;
    // At B: the window rests there until a departure is scheduled and its time has come.
    if (!arrived_b && progress.arrivingAt(1, 1.0)) {
      arrived_b = true;
      arrival_s = t;
    }
    if (arrived_b && !waited_b && progress.piece() == 1 && progress.sigmaM() <= 0) {
      // Resting on the take-off from B: nothing moves without a departure.
      CHECK(s == control::ProgressStatus::kWaiting);
      if (t > arrival_s + 5) {
        progress.scheduleDeparture(1, t + 2);
        waited_b = true;
      }
    }
    if (waited_b && progress.piece() == 1 && progress.sigmaM() > 0) {
      CHECK(t >= arrival_s + 5 + 2 - 1e-9);
    }
  }
  INFO(solved << " decisions, " << certified << " certified, worst KKT residual " << worst_kkt);
  CHECK(arrived_b);
  CHECK(waited_b);
  CHECK(progress.lastStatus() == control::ProgressStatus::kFinished);
  CHECK(progress.arrivingAt(2, 1.0));
  CHECK(certified > 20);
  CHECK(worst_kkt < 1e-6);
  // At rest on the last stop.
  CHECK(progress.speedMps() == 0);
  CHECK((pos.col(0) - Eigen::Vector3d(plan.stop(2).x, plan.stop(2).y, 0)).norm() < 0.1);
}

TEMPLATE_TEST_CASE(
    "the decision's own shape keeps its bounds slack: few solver passes a period, none for the "
    "first decision of a piece",
    "[control][progress]", double, float) {
  // The envelope and the speed ramp plan at reference_share of the acceleration bound, and the
  // speed bound stops at a creep speed: what the QP is asked in nominal flight is its
  // unconstrained optimum, give or take the turns into and out of a speed change.
  static route::RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == route::PlanError::kOk);
  static control::ProgressMpc<TestType> progress;
  control::ProgressConfig config;
  config.limits.blend_deviation_m = 4.0;
  const double ts = 0.1;
  REQUIRE(progress.setup(config, ts, 800, 9.81));
  REQUIRE(progress.preparePath(plan));
  progress.restart(1.0);
  Eigen::Matrix<double, 3, control::ProgressMpc<TestType>::kHorizon + 1> pos, vel;
  long passes = 0;
  int solved = 0, worst = 0, first_decisions = 0, first_passes = 0;
  bool scheduled = false;
  int last_piece = -1;
  double t = 0;
  for (int k = 0; k < 20000 && progress.lastStatus() != control::ProgressStatus::kFinished; ++k) {
    t = k * ts;
    const Eigen::Vector3d p = k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(pos.col(0));
    const Eigen::Vector3d v = k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(vel.col(0));
    const control::ProgressStatus s = progress.step(p, v, t, pos, vel);
    if (!scheduled && progress.piece() == 1) {
      progress.scheduleDeparture(1, t + 1);
      scheduled = true;
    }
    if (s != control::ProgressStatus::kSolved) continue;
    const int n = progress.solver().info().iterations;
    ++solved;
    passes += n;
    worst = std::max(worst, n);
    if (progress.piece() != last_piece) {  // the piece's first decision: a cold start
      last_piece = progress.piece();
      ++first_decisions;
      first_passes = std::max(first_passes, n);
    }
  }
  const double mean = solved > 0 ? double(passes) / solved : 0;
  INFO(solved << " decisions, " << mean << " passes on average, " << worst << " at worst, "
              << first_passes << " for a piece's first");
  REQUIRE(progress.lastStatus() == control::ProgressStatus::kFinished);
  CHECK(first_decisions == 2);
  CHECK(first_passes == 0);
  CHECK(mean < 1.5);
  CHECK(worst <= 30);
}

TEST_CASE("the progress waits for a vehicle held back: the window at most max_lead ahead",
          "[control][progress]") {
  static route::RoutePlan plan;
  REQUIRE(plan.build(airtube::testing::twoLegTestRoute()) == route::PlanError::kOk);
  static Progress progress;
  control::ProgressConfig config;
  config.max_lead_m = 15;
  REQUIRE(progress.setup(config, 0.1, 800, 9.81));
  REQUIRE(progress.preparePath(plan));
  Eigen::Matrix<double, 3, Progress::kHorizon + 1> pos, vel;
  // The vehicle climbs at 1 m/s, slower than the 5 m/s the climb allows.
  for (int k = 0; k < 600; ++k) {
    const double t = k * 0.1;
    const Eigen::Vector3d p(0, 0, std::min(t * 1.0, 90.0));
    CHECK(progress.step(p, Eigen::Vector3d(0, 0, 1.0), t, pos, vel) !=
          control::ProgressStatus::kNoPath);
    CHECK(progress.sigmaM() <= p.z() + config.max_lead_m + 1e-6);
  }
  CHECK(progress.sigmaM() > 60);  // it does follow the vehicle up
}

TEST_CASE("the progress refuses bad settings and flies nothing without a path",
          "[control][progress]") {
  static Progress progress;
  control::ProgressConfig bad;
  bad.limits.jerk_mps3 = 0;
  CHECK_FALSE(progress.setup(bad, 0.1, 800, 9.81));
  CHECK_FALSE(progress.setup(control::ProgressConfig{}, 0, 800, 9.81));
  REQUIRE(progress.setup(control::ProgressConfig{}, 0.1, 800, 9.81));
  Eigen::Matrix<double, 3, Progress::kHorizon + 1> pos, vel;
  CHECK(progress.step(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0, pos, vel) ==
        control::ProgressStatus::kNoPath);
}
