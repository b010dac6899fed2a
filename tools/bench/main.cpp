// airtube-bench: replays closed-loop MPC flights on the linear model and times the QP solver.
//
// Each scenario flies the documented route of reference_path.hpp with the linear model as the
// plant; every control period builds the N-stage QP (the "update": reference window, tube and
// attitude bounds, linear terms) and solves it, warm-started from the previous step's working
// set shifted by one stage, or cold. The timing covers update + solve. Every case is flown
// several times (rounds, one after the other); a step's time is its minimum over the rounds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/firmware/control/mpc_config.hpp"
#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/mixer.hpp"
#include "airtube/firmware/route/path_frame.hpp"
#include "airtube/firmware/units.hpp"
// The horizon study instantiates the solver at other horizons than the flight one.
#include "airtube/firmware/solver/dual_active_set_impl.hpp"
#include "airtube/firmware/solver/flight_solver.hpp"
#include "reference_path.hpp"

namespace {

using namespace airtube;
constexpr double kTs = 0.1;

/// Weights and bounds of a scenario.
struct Scenario {
  std::string name;
  double q_position;    ///< weight on position error (per m^2)
  double q_velocity;    ///< weight on velocity error
  double r_weight;      ///< weight on each motor force (per N^2) ...
  bool r_on_deviation;  ///< ... on its deviation from hover (else on the absolute force)
  double tube_half_m;   ///< per-axis bound around the reference: radius - width / 2
  double attitude_deg;  ///< |roll|, |pitch| bound (soft), <= 0: none
  double tube_weight;   ///< L1 weight per metre outside the tube
  /// The seed code's convex extras (as in control::seedWeights()): every stage also pulled
  /// toward the horizon's last reference point with this weight, and the terminal position held
  /// at the last reference point (an L1 penalty with tube_weight).
  double pull_to_last = 0.0;
  bool terminal_equality = false;
  /// The tube in the path's own frame (MpcConfig::TubeFrame::kPath): three directional rows
  /// (normal, binormal, tangent of the reference velocity), the tangent one free.
  bool path_frame = false;
};

const Scenario kScenarios[] = {
    {"cruise", 1.0, 1.0, 1e-4, true, 9.0, 30.0, 1e3},
    {"tight", 1e-5, 1.0, 1e-4, true, 3.0, 20.0, 1e3},
    {"seed", 1.0, 1.0, 10.0, false, 49.0, 30.0, 1e7, 1.0, true},
    {"tight-path", 1e-5, 1.0, 1e-4, true, 3.0, 20.0, 1e3, 0.0, false, true},
};

struct CaseResult {
  std::string scenario, precision, start;
  int horizon = 0, steps = 0, rounds = 1;
  double median_us = 0, p90_us = 0, p99_us = 0, max_us = 0;
  double iters_mean = 0;
  int iters_max = 0;
  double kkt_max = 0;
  double active_state_share = 0, active_input_share = 0;
  double worst_over_period = 0;
  int not_optimal = 0;
  double max_box_deviation_m = 0;
  // Where the passes go (means per step): factoring the warm start, entering rows (one
  // response pass each; the rest of `iterations` are direction passes), primal passes.
  double warm_passes_mean = 0, warm_sweeps_mean = 0, entering_mean = 0, primal_passes_mean = 0;
  double max_working_set = 0;
};

/// What one solve did (the counters of SolveInfo, whatever the precision).
struct StepWork {
  int iterations = 0, warm_start_rows = 0, warm_start_passes = 0, entering_rows = 0;
  int primal_passes = 0, working_set_size = 0, saturated_soft = 0;
  template <typename S>
  static StepWork of(const solver::SolveInfo<S>& info) {
    return {info.iterations,    info.warm_start_rows,  info.warm_start_passes, info.entering_rows,
            info.primal_passes, info.working_set_size, info.saturated_soft};
  }
};

/// What the rounds of one case accumulate: the per-step minimum time, and what the first round
/// did at each step (to check that later rounds do the same work).
struct CaseRun {
  CaseResult result;
  std::vector<double> step_min_us;
  std::vector<int> iterations;
  std::vector<double> first_input;
  std::vector<StepWork> step_info;  // first round: what each step did
  int rounds = 0;
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

/// One round of a case: flies the whole route once, updating `run`.
template <typename S, int N>
void flyCase(const Scenario& sc, bool warm, const bench::ReferencePath& path, CaseRun& run) {
  using Qp = solver::OcpQp<S, 12, 4, N, 5>;
  using Solver = solver::DualActiveSetSolver<S, 12, 4, N, 5, solver::kFlightMaxActive>;
  static Solver solver;
  static Qp qp;
  const model::VehicleParams<double> params;
  const auto lin_d = model::discretize(model::continuousLinearModel(params), kTs,
                                       model::Discretization::kForwardEuler);
  const auto lin_s = model::discretize(model::continuousLinearModel(model::VehicleParams<S>()),
                                       S(kTs), model::Discretization::kForwardEuler);
  qp = Qp::unconstrained();
  qp.a = lin_s.a;
  qp.b = lin_s.b;
  qp.q_weight.setZero();
  qp.q_weight.diagonal().template head<3>().setConstant(S(sc.q_position));
  qp.q_weight.diagonal().template segment<3>(3).setConstant(S(sc.q_velocity));
  qp.p_terminal = qp.q_weight;
  qp.q_weight.diagonal().template head<3>().array() += S(sc.pull_to_last);
  qp.r_weight = S(sc.r_weight) * Eigen::Matrix<S, 4, 4>::Identity();
  const S hover = S(params.hoverForcePerMotorN());
  for (int k = 0; k < N; ++k) {
    qp.c.col(k) = lin_s.c;
    qp.r_linear.col(k).setConstant(sc.r_on_deviation ? -S(sc.r_weight) * hover : S(0));
  }
  qp.u_lower.setConstant(S(0));
  qp.u_upper.setConstant(S(9000));
  const int idx[5] = {0, 1, 2, 6, 7};
  for (int j = 0; j < 5; ++j) qp.state_bound_index[j] = idx[j];
  if (sc.path_frame) {
    for (int j = 0; j < 3; ++j) {
      qp.state_row_extra_index[j][0] = 1;
      qp.state_row_extra_index[j][1] = 2;
    }
  }
  const S att =
      sc.attitude_deg > 0 ? S(sc.attitude_deg * kPi / 180.0) : std::numeric_limits<S>::infinity();
  qp.x_soft_weight.row(0).setConstant(S(sc.tube_weight));
  qp.x_soft_weight.row(1).setConstant(S(sc.tube_weight));
  qp.x_soft_weight.row(2).setConstant(S(sc.tube_weight));
  qp.x_soft_weight.row(3).setConstant(S(1e5));
  qp.x_soft_weight.row(4).setConstant(S(1e5));
  qp.x_lower.row(3).setConstant(-att);
  qp.x_upper.row(3).setConstant(att);
  qp.x_lower.row(4).setConstant(-att);
  qp.x_upper.row(4).setConstant(att);
  if (!solver.setup(qp)) {
    std::cerr << "airtube-bench: factorisation failed\n";
    std::exit(1);
  }
  solver.clearWarmStart();

  const int steps = static_cast<int>(std::ceil((path.durationS() + 5.0) / kTs));
  const bool first_round = run.rounds == 0;
  if (first_round) {
    run.step_min_us.assign(static_cast<std::size_t>(steps), 1e300);
    run.iterations.assign(static_cast<std::size_t>(steps), 0);
    run.first_input.assign(static_cast<std::size_t>(steps), 0.0);
    run.step_info.assign(static_cast<std::size_t>(steps), StepWork{});
  }
  ++run.rounds;
  CaseResult& res = run.result;
  res.scenario = sc.name;
  res.precision = std::is_same<S, float>::value ? "float" : "double";
  res.start = warm ? "warm" : "cold";
  res.horizon = N;
  res.steps = steps;
  res.rounds = run.rounds;
  long iter_sum = 0, warm_sum = 0, sweep_sum = 0, enter_sum = 0, primal_sum = 0;
  int with_state = 0, with_input = 0;
  solver::SolverSettings<S> settings;
  // The controller's own cap: the benchmark measures what the flight computer would do.
  settings.max_iterations = control::MpcConfig{}.max_iterations;
  // The reference sampled at every period before the flight, as the flight computer reads its
  // route plan: evaluating the bench's analytic path is not part of the controller's step.
  std::vector<bench::ReferencePoint> reference(static_cast<std::size_t>(steps + N + 1));
  for (std::size_t i = 0; i < reference.size(); ++i) reference[i] = path.at(double(i) * kTs);
  {
    const int replay = run.rounds - 1;
    solver.clearWarmStart();
    model::StateVector<double> x = model::StateVector<double>::Zero();
    for (int step = 0; step < steps; ++step) {
      const auto start = std::chrono::steady_clock::now();
      // --- update: the QP of this step, positions relative to the vehicle ---
      const Eigen::Vector3d origin = x.head<3>();
      model::StateVector<double> x_rel = x;
      x_rel.head<3>().setZero();
      qp.x0 = x_rel.cast<S>();
      const Eigen::Vector3d last = reference[std::size_t(step + N)].position_m - origin;
      for (int k = 1; k <= N; ++k) {
        const auto& ref = reference[std::size_t(step + k)];
        const Eigen::Vector3d p = ref.position_m - origin;
        auto q = qp.q_linear.col(k);
        q.setZero();
        const bool terminal_point = sc.terminal_equality && k == N;
        for (int a = 0; a < 3; ++a) {
          q(a) = -S(sc.q_position * p(a));
          if (k < N) q(a) -= S(sc.pull_to_last * last(a));
          q(3 + a) = -S(sc.q_velocity * ref.velocity_mps(a));
          const double half = terminal_point ? 0.0 : sc.tube_half_m;
          qp.x_lower(a, k - 1) = S(p(a) - half);
          qp.x_upper(a, k - 1) = S(p(a) + half);
        }
        if (!sc.path_frame) continue;
        // As MpcController's path-frame tube: normal, binormal, tangent rows, the last free.
        route::Point3 dir[3];
        const Eigen::Vector3d& v = ref.velocity_mps;
        const bool moving = route::travelFrame({v.x(), v.y(), v.z()}, dir[2], dir[0], dir[1]);
        for (int j = 0; j < 3; ++j) {
          const Eigen::Vector3d d(dir[j].x, dir[j].y, dir[j].z);
          const bool free_row = moving && j == 2 && !terminal_point;
          const double reach = free_row ? std::numeric_limits<double>::infinity()
                                        : (terminal_point ? 0.0 : sc.tube_half_m);
          qp.x_row_coeff.col((k - 1) * 5 + j) = d.cast<S>();
          qp.x_lower(j, k - 1) = S(d.dot(p) - reach);
          qp.x_upper(j, k - 1) = S(d.dot(p) + reach);
        }
      }
      if (warm) solver.shiftWarmStart();
      const auto status = solver.solve(qp, warm, settings);
      const auto end = std::chrono::steady_clock::now();
      const std::size_t i = static_cast<std::size_t>(step);
      run.step_min_us[i] = std::min(run.step_min_us[i],
                                    std::chrono::duration<double, std::micro>(end - start).count());

      const auto& info = solver.info();
      Eigen::Vector4d u = solver.solution().u.col(0).template cast<double>();
      if (replay > 0) {
        if (run.iterations[i] != info.iterations || run.first_input[i] != u(0)) {
          std::cerr << "airtube-bench: round " << replay + 1 << " of " << sc.name
                    << " differs at step " << step << " (the solver is not deterministic)\n";
          std::exit(1);
        }
      } else {
        run.iterations[i] = info.iterations;
        run.step_info[i] = StepWork::of(info);
        run.first_input[i] = u(0);
        if (status != solver::SolveStatus::kOptimal) ++res.not_optimal;
        iter_sum += info.iterations;
        warm_sum += info.warm_start_rows;
        sweep_sum += info.warm_start_passes;
        enter_sum += info.entering_rows;
        primal_sum += info.primal_passes;
        res.max_working_set = std::max(res.max_working_set, double(info.working_set_size));
        res.iters_max = std::max(res.iters_max, info.iterations);
        res.kkt_max = std::max({res.kkt_max, double(info.kkt.stationarity), double(info.kkt.primal),
                                double(info.kkt.complementarity)});
        with_state += info.active_state_bounds > 0 ? 1 : 0;
        with_input += info.active_input_bounds > 0 ? 1 : 0;
      }
      // --- plant: the linear model, first input applied ---
      u = u.cwiseMax(0.0).cwiseMin(9000.0);
      x = lin_d.a * x + lin_d.b * u + lin_d.c;
      const Eigen::Vector3d dev = x.head<3>() - reference[std::size_t(step + 1)].position_m;
      if (replay == 0) {
        res.max_box_deviation_m = std::max(res.max_box_deviation_m, dev.cwiseAbs().maxCoeff());
      }
    }
  }
  if (first_round) {
    res.iters_mean = double(iter_sum) / steps;
    res.warm_passes_mean = double(warm_sum) / steps;
    res.warm_sweeps_mean = double(sweep_sum) / steps;
    res.entering_mean = double(enter_sum) / steps;
    res.primal_passes_mean = double(primal_sum) / steps;
    res.active_state_share = double(with_state) / steps;
    res.active_input_share = double(with_input) / steps;
  }
}

/// The timing figures of a case after its rounds.
CaseResult finishCase(const CaseRun& run) {
  CaseResult res = run.result;
  res.median_us = percentile(run.step_min_us, 0.5);
  res.p90_us = percentile(run.step_min_us, 0.9);
  res.p99_us = percentile(run.step_min_us, 0.99);
  res.max_us = percentile(run.step_min_us, 1.0);
  res.worst_over_period = res.max_us * 1e-6 / kTs;
  return res;
}

/// Time of the unconstrained problem: the factorisation, and one vector pass with it.
void riccatiFloor(double& factor_us, double& solve_us) {
  using Qp = solver::FlightQp<double>;
  static Qp qp = Qp::unconstrained();
  static solver::RiccatiFactorization<double, 12, 4, 35> f;
  const auto lin = model::discretize(model::continuousLinearModel(model::VehicleParams<double>()),
                                     kTs, model::Discretization::kForwardEuler);
  qp.a = lin.a;
  qp.b = lin.b;
  for (int k = 0; k < 35; ++k) qp.c.col(k) = lin.c;
  qp.q_linear.setRandom();
  static solver::Trajectory<double, 12, 4, 35> out;
  static Eigen::Matrix<double, 4, 35> d;
  std::vector<double> tf, ts;
  for (int i = 0; i < 2000; ++i) {
    auto a = std::chrono::steady_clock::now();
    if (!f.factor(qp)) {
      std::fprintf(stderr, "airtube-bench: the Riccati factorisation failed\n");
      std::exit(1);
    }
    auto b = std::chrono::steady_clock::now();
    f.solve(qp.q_linear, qp.r_linear, &qp.c, &qp.x0, 35, d, out);
    auto c = std::chrono::steady_clock::now();
    tf.push_back(std::chrono::duration<double, std::micro>(b - a).count());
    ts.push_back(std::chrono::duration<double, std::micro>(c - b).count());
  }
  factor_us = percentile(tf, 0.5);
  solve_us = percentile(ts, 0.5);
}

void printRow(const CaseResult& r) {
  std::printf(
      "%-7s %-6s %-4s %3d %5d %8.1f %8.1f %8.1f %8.1f %7.1f %5d %9.1e %6.1f%% %6.1f%% %9.5f %4d "
      "%7.2f\n",
      r.scenario.c_str(), r.precision.c_str(), r.start.c_str(), r.horizon, r.steps, r.median_us,
      r.p90_us, r.p99_us, r.max_us, r.iters_mean, r.iters_max, r.kkt_max,
      100 * r.active_state_share, 100 * r.active_input_share, r.worst_over_period, r.not_optimal,
      r.max_box_deviation_m);
}

}  // namespace

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-bench: times the MPC QP solver on closed-loop flights of the linear "
      "model (scenarios cruise, tight, seed, tight-path: the tight tube in the path frame; double "
      "and float; warm and cold)."};
  std::string json_path;
  std::vector<std::string> only;
  bool skip_scaling = false;
  int rounds = 10;
  int worst = 0;
  app.add_option("--json", json_path, "also write the results as JSON to this file");
  app.add_option("--scenario", only, "run only these scenarios")
      ->check(airtube::cli::IsMember({"cruise", "tight", "seed", "tight-path"}));
  app.add_flag("--no-scaling", skip_scaling, "skip the horizon study (N = 10, 20, 35, 70)");
  app.add_option("--rounds", rounds,
                 "fly every case this many times, one after the other; a step's time is its "
                 "minimum over the rounds (default 10)")
      ->check(airtube::cli::Range(1, 100));
  app.add_option("--worst", worst, "also list each case's slowest steps and what they did")
      ->check(airtube::cli::Range(0, 100));
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;

  const bench::ReferencePath path;
  std::printf("route: %.0f s, corner radius %.0f m, Ts = %.1f s\n", path.durationS(),
              path.cornerRadiusM(), kTs);
  std::printf("%-7s %-6s %-4s %3s %5s %8s %8s %8s %8s %7s %5s %9s %7s %7s %9s %4s %7s\n", "case",
              "prec", "strt", "N", "steps", "med_us", "p90_us", "p99_us", "max_us", "it_mean",
              "itmax", "kkt_max", "state", "input", "max/Ts", "nopt", "dev_m");
  // The cases, then the horizon study; every round flies each of them once, so that a slow
  // period of the machine (a shared VM: its speed varies by tens of percent over seconds) only
  // costs the rounds it falls in.
  struct Case {
    std::function<void(CaseRun&)> fly;
    bool scaling;
  };
  std::vector<Case> cases;
  for (const auto& sc : kScenarios) {
    if (!only.empty() && std::find(only.begin(), only.end(), sc.name) == only.end()) continue;
    for (bool warm : {true, false}) {
      cases.push_back(
          {[&sc, warm, &path](CaseRun& r) { flyCase<double, 35>(sc, warm, path, r); }, false});
      cases.push_back(
          {[&sc, warm, &path](CaseRun& r) { flyCase<float, 35>(sc, warm, path, r); }, false});
    }
  }
  if (!skip_scaling) {
    const Scenario& cruise = kScenarios[0];
    cases.push_back({[&](CaseRun& r) { flyCase<double, 10>(cruise, true, path, r); }, true});
    cases.push_back({[&](CaseRun& r) { flyCase<double, 20>(cruise, true, path, r); }, true});
    cases.push_back({[&](CaseRun& r) { flyCase<double, 35>(cruise, true, path, r); }, true});
    cases.push_back({[&](CaseRun& r) { flyCase<double, 70>(cruise, true, path, r); }, true});
  }
  std::vector<CaseRun> runs(cases.size());
  for (int round = 0; round < rounds; ++round) {
    std::fprintf(stderr, "\rround %d of %d ...", round + 1, rounds);
    for (std::size_t c = 0; c < cases.size(); ++c) cases[c].fly(runs[c]);
  }
  std::fprintf(stderr, "\r%-30s\r", "");
  std::vector<CaseResult> results, scaling;
  bool scaling_header = false;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    if (cases[c].scaling && !scaling_header) {
      std::printf("horizon study (cruise, double, warm):\n");
      scaling_header = true;
    }
    (cases[c].scaling ? scaling : results).push_back(finishCase(runs[c]));
    printRow(cases[c].scaling ? scaling.back() : results.back());
  }
  std::printf(
      "work per step (means): warm = responses of the warm start's rows, computed in "
      "`sweeps` batched passes; enter = rows moved (one response pass each); dir = direction "
      "passes; primal = passes for the iterate from the multipliers\n");
  std::printf("%-7s %-6s %-4s %7s %7s %7s %7s %7s %6s\n", "case", "prec", "strt", "warm", "sweeps",
              "enter", "dir", "primal", "ws_max");
  for (const auto& r : results) {
    std::printf("%-7s %-6s %-4s %7.2f %7.2f %7.2f %7.2f %7.2f %6.0f\n", r.scenario.c_str(),
                r.precision.c_str(), r.start.c_str(), r.warm_passes_mean, r.warm_sweeps_mean,
                r.entering_mean, r.iters_mean - r.warm_passes_mean - r.entering_mean,
                r.primal_passes_mean, r.max_working_set);
  }
  for (std::size_t c = 0; c < cases.size() && worst > 0; ++c) {
    const CaseRun& run = runs[c];
    std::vector<std::size_t> order(run.step_min_us.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const std::size_t shown = std::min<std::size_t>(static_cast<std::size_t>(worst), order.size());
    std::partial_sort(
        order.begin(), order.begin() + static_cast<long>(shown), order.end(),
        [&](std::size_t a, std::size_t b) { return run.step_min_us[a] > run.step_min_us[b]; });
    std::printf("slowest steps of %s %s %s N = %d:\n", run.result.scenario.c_str(),
                run.result.precision.c_str(), run.result.start.c_str(), run.result.horizon);
    for (std::size_t n = 0; n < shown; ++n) {
      const std::size_t i = order[n];
      const auto& info = run.step_info[i];
      std::printf(
          "  step %5zu (t = %6.1f s) %7.1f us: responses %3d (warm %d in %d sweeps, enter %d, "
          "dir %d) + %d primal, working set %d, saturated %d\n",
          i, static_cast<double>(i) * kTs, run.step_min_us[i], info.iterations,
          info.warm_start_rows, info.warm_start_passes, info.entering_rows,
          info.iterations - info.warm_start_rows - info.entering_rows, info.primal_passes,
          info.working_set_size, info.saturated_soft);
    }
  }
  double factor_us = 0, pass_us = 0;
  riccatiFloor(factor_us, pass_us);
  const std::size_t ws_double =
      sizeof(solver::FlightSolver<double>) + sizeof(solver::FlightQp<double>);
  const std::size_t ws_float =
      sizeof(solver::FlightSolver<float>) + sizeof(solver::FlightQp<float>);
  std::printf(
      "unconstrained Riccati, N = 35: factor %.1f us, one solve pass %.1f us "
      "(median of 2000)\n",
      factor_us, pass_us);
  std::printf("workspace (solver + QP data): double %zu B (%.1f KiB), float %zu B (%.1f KiB)\n",
              ws_double, ws_double / 1024.0, ws_float, ws_float / 1024.0);

  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) {
      std::cerr << "airtube-bench: cannot write " << json_path << "\n";
      return 1;
    }
    auto write_case = [&](const CaseResult& r) {
      out << "{\"scenario\": \"" << r.scenario << "\", \"precision\": \"" << r.precision
          << "\", \"start\": \"" << r.start << "\", \"N\": " << r.horizon
          << ", \"steps\": " << r.steps << ", \"rounds\": " << r.rounds
          << ", \"median_us\": " << r.median_us << ", \"p90_us\": " << r.p90_us
          << ", \"p99_us\": " << r.p99_us << ", \"max_us\": " << r.max_us
          << ", \"iters_mean\": " << r.iters_mean << ", \"iters_max\": " << r.iters_max
          << ", \"kkt_max\": " << r.kkt_max << ", \"active_state_share\": " << r.active_state_share
          << ", \"active_input_share\": " << r.active_input_share
          << ", \"worst_over_period\": " << r.worst_over_period
          << ", \"not_optimal_steps\": " << r.not_optimal
          << ", \"max_box_deviation_m\": " << r.max_box_deviation_m
          << ", \"warm_start_rows_mean\": " << r.warm_passes_mean
          << ", \"warm_start_sweeps_mean\": " << r.warm_sweeps_mean
          << ", \"entering_rows_mean\": " << r.entering_mean
          << ", \"primal_passes_mean\": " << r.primal_passes_mean
          << ", \"working_set_max\": " << r.max_working_set << "}";
    };
    out << "{\"cases\": [";
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (i) out << ", ";
      write_case(results[i]);
    }
    out << "], \"horizon_scaling\": [";
    for (std::size_t i = 0; i < scaling.size(); ++i) {
      if (i) out << ", ";
      write_case(scaling[i]);
    }
    out << "], \"unconstrained_riccati_us\": " << pass_us
        << ", \"riccati_factor_us\": " << factor_us
        << ", \"workspace_bytes\": {\"double\": " << ws_double << ", \"float\": " << ws_float
        << "}}\n";
    std::printf("wrote %s\n", json_path.c_str());
  }
  return 0;
}
