// The solver at the flight's sizes (12 states, 4 inputs, N = 35, 5 bounded states, working-set
// capacity 56: the instance the firmware library compiles, so this file adds no heavy template
// code and also runs under ASan + UBSan): random problems certified by the independent KKT
// checker, warm-started random sequences that fill the working set to its capacity, and
// repeated warm solves on one object that must agree to the bit.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>
#include <vector>

#include "airtube/firmware/solver/flight_solver.hpp"
#include "dense_ocp.hpp"
#include "random_problems.hpp"

using namespace airtube;

namespace {

using Qp = solver::FlightQp<double>;
using Solver = solver::FlightSolver<double>;

#if defined(AIRTUBE_SANITIZED_BUILD)
constexpr int kSequences = 3;
#else
constexpr int kSequences = 12;
#endif

testing::KktCheck kktOf(const Solver& s, const Qp& qp) {
  return testing::checkKkt(qp, s.solution(), [&](int row) { return s.multiplier(row); });
}

/// One step of a receding horizon: x0 moves along the last solution (with a push), the
/// problem's data moves one stage (as the controller's would), and the bounds tighten.
void advance(Qp& qp, const Solver& s, std::mt19937& rng, double push) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::Matrix<double, 12, 1> next = s.solution().x.col(1);
  for (int i = 0; i < 12; ++i) next(i) += push * uni(rng);
  qp.x0 = next;
  for (int k = 0; k + 1 < solver::kFlightHorizon; ++k) {
    qp.u_lower.col(k) = qp.u_lower.col(k + 1);
    qp.u_upper.col(k) = qp.u_upper.col(k + 1);
    qp.x_lower.col(k) = qp.x_lower.col(k + 1);
    qp.x_upper.col(k) = qp.x_upper.col(k + 1);
    qp.r_linear.col(k) = qp.r_linear.col(k + 1);
    qp.q_linear.col(k + 1) = qp.q_linear.col(k + 2);
    for (int j = 0; j < solver::kFlightStateBounds; ++j) {
      const int col = k * solver::kFlightStateBounds + j;
      qp.x_row_coeff.col(col) = qp.x_row_coeff.col(col + solver::kFlightStateBounds);
    }
  }
}

}  // namespace

TEST_CASE("flight-size random problems, cold, certified by the KKT checker", "[solver][flight]") {
  static Solver s;
  int certified = 0;
  for (unsigned seed = 0; seed < static_cast<unsigned>(kSequences); ++seed) {
    testing::RandomProblemOptions opt;
    // Measured: with 80 % of the bounds infinite these problems hold 30-56 bounds active at
    // the optimum, and some need more than the capacity (reported as such).
    opt.infinite_share = 0.8;
    opt.pull = 0.5;
    opt.soft_states = seed % 2 == 1;
    opt.soft_quadratic = seed % 4 == 3 ? 50.0 : 0.0;
    const Qp qp = testing::randomProblem<double, 12, 4, 35, 5>(7000 + seed, opt);
    REQUIRE(s.setup(qp));
    solver::SolverSettings<double> settings;
    settings.max_iterations = 2000;
    const solver::SolveStatus status = s.solve(qp, false, settings);
    INFO("seed " << seed << " " << solver::toString(status) << ", working set "
                 << s.info().working_set_size);
    if (status == solver::SolveStatus::kWorkingSetFull) continue;  // counted in the next case
    REQUIRE(status == solver::SolveStatus::kOptimal);
    CHECK(kktOf(s, qp).worst() < 1e-7);
    ++certified;
  }
  CHECK(certified >= kSequences / 2);
}

TEST_CASE("warm-started flight-size sequences up to the working set's capacity",
          "[solver][flight][warm]") {
  static Solver s;
  int max_working_set = 0, full = 0, optimal = 0;
  for (int seq = 0; seq < kSequences; ++seq) {
    std::mt19937 rng(100 + static_cast<unsigned>(seq));
    testing::RandomProblemOptions opt;
    opt.infinite_share = 0.8;  // as above: working sets near the capacity
    opt.pull = 0.3 + 0.1 * seq;
    opt.soft_states = seq % 3 == 2;
    Qp qp = testing::randomProblem<double, 12, 4, 35, 5>(9100 + static_cast<unsigned>(seq), opt);
    REQUIRE(s.setup(qp));
    solver::SolverSettings<double> settings;
    settings.max_iterations = 2000;
    bool warm = false;
    for (int step = 0; step < 20; ++step) {
      if (warm) s.shiftWarmStart();
      const solver::SolveStatus status = s.solve(qp, warm, settings);
      INFO("sequence " << seq << " step " << step << ": " << solver::toString(status));
      if (status == solver::SolveStatus::kWorkingSetFull) {
        ++full;  // what the controller then does: a fallback, and a cold start next time
        CHECK(s.info().working_set_size <= solver::kFlightMaxActive);
        warm = false;
        break;
      }
      REQUIRE(status == solver::SolveStatus::kOptimal);
      ++optimal;
      CHECK(kktOf(s, qp).worst() < 1e-7);
      max_working_set = std::max(max_working_set, s.info().working_set_size);
      advance(qp, s, rng, 0.05);
      warm = true;
    }
  }
  INFO("optimal " << optimal << ", full " << full << ", largest working set " << max_working_set);
  CHECK(optimal > 4 * kSequences);  // measured: 60 optimal warm steps in 12 sequences
  CHECK(max_working_set >= solver::kFlightMaxActive * 3 / 4);
  CHECK(full >= 1);  // the capacity itself is reached and reported
}

TEST_CASE("warm-started flight-size sequences with directional rows (a rotated tube)",
          "[solver][flight][warm][directional]") {
  // Every state row combines three states with coefficients that change from stage to stage
  // and move with the horizon, as the path-frame tube's normal and binormal rows do.
  static Solver s;
  int optimal = 0, warm_rows = 0;
  for (int seq = 0; seq < kSequences; ++seq) {
    std::mt19937 rng(300 + static_cast<unsigned>(seq));
    testing::RandomProblemOptions opt;
    opt.directional_rows = true;
    opt.infinite_share = 0.8;
    opt.pull = 0.3;
    opt.soft_states = seq % 2 == 1;
    Qp qp = testing::randomProblem<double, 12, 4, 35, 5>(9500 + static_cast<unsigned>(seq), opt);
    REQUIRE(qp.isDirectionalRow(4));
    REQUIRE(s.setup(qp));
    solver::SolverSettings<double> settings;
    settings.max_iterations = 2000;
    bool warm = false;
    for (int step = 0; step < 10; ++step) {
      if (warm) s.shiftWarmStart();
      const solver::SolveStatus status = s.solve(qp, warm, settings);
      INFO("sequence " << seq << " step " << step << ": " << solver::toString(status));
      if (status == solver::SolveStatus::kWorkingSetFull) break;
      REQUIRE(status == solver::SolveStatus::kOptimal);
      ++optimal;
      warm_rows += s.info().warm_start_rows;
      CHECK(kktOf(s, qp).worst() < 1e-7);
      advance(qp, s, rng, 0.05);
      warm = true;
    }
  }
  CHECK(optimal > 4 * kSequences);
  CHECK(warm_rows > optimal);  // the warm starts re-factored directional working sets
}

TEST_CASE("repeated warm solves on one object agree to the bit", "[solver][flight][warm]") {
  // The same sequence twice on the same object (after a fresh set-up): whatever the object
  // keeps between solves (warm start, factor, scratch) must not change a result.
  static Solver s;
  int optimal_steps = 0;
  auto fly = [&](std::vector<double>& out) {
    std::mt19937 rng(5);
    testing::RandomProblemOptions opt;
    opt.soft_states = true;
    opt.infinite_share = 0.9;
    opt.pull = 0.3;
    Qp qp = testing::randomProblem<double, 12, 4, 35, 5>(4242, opt);
    REQUIRE(s.setup(qp));
    solver::SolverSettings<double> settings;
    settings.max_iterations = 2000;
    bool warm = false;
    for (int step = 0; step < 15; ++step) {
      if (warm) s.shiftWarmStart();
      const solver::SolveStatus status = s.solve(qp, warm, settings);
      const auto& u = s.solution().u;
      out.insert(out.end(), u.data(), u.data() + u.size());
      out.push_back(s.info().iterations);
      out.push_back(static_cast<double>(status));
      if (status == solver::SolveStatus::kOptimal) ++optimal_steps;
      advance(qp, s, rng, 0.05);
      warm = status == solver::SolveStatus::kOptimal;
    }
  };
  std::vector<double> first, second;
  fly(first);
  fly(second);
  CHECK(optimal_steps >= 20);  // of 30: warm solves, most of them optimal
  REQUIRE(first.size() == second.size());
  CHECK(std::memcmp(first.data(), second.data(), first.size() * sizeof(double)) == 0);
}

TEST_CASE("a warm start that fits one sweep reads its start off the sweep: one pass for z",
          "[solver][flight][warm]") {
  // A previous working set of at most kBatch (3) rows: their values at the start's multipliers
  // come from their own responses (the condensed inverse Hessian is symmetric) and the free
  // trajectory, so z is computed once, after the working set's multipliers. Certified by the
  // independent KKT checker in four variants: plain rows, a cross term S (the free trajectory's
  // cost gradient S x on the inputs), directional rows, and weak soft rows. (These sequences
  // reach no saturated row in a one-sweep start, counted in the message; a saturated row's
  // multiplier enters the start's linear terms as in every pass, and the bench's tight flight
  // has such steps.)
  static Solver s;
  constexpr int kBatch = solver::RiccatiFactorization<double, 12, 4, 35>::kBatch;
  int total_steps = 0;
  for (int variant = 0; variant < 4; ++variant) {
    std::mt19937 rng(700 + static_cast<unsigned>(variant));
    testing::RandomProblemOptions opt;
    opt.infinite_share = variant == 0 ? 0.993 : 0.995;  // working sets of one to four rows
    opt.zero_weight_share = 0.0;
    opt.pull = 1.0;
    opt.directional_rows = variant == 2;
    opt.soft_states = variant == 3;
    opt.soft_weight = 1e-3;
    Qp qp =
        testing::randomProblem<double, 12, 4, 35, 5>(9900 + static_cast<unsigned>(variant), opt);
    if (variant == 1) {  // |S| well below the weights' 0.1: the Hessian stays positive definite
      std::uniform_real_distribution<double> uni(-1.0, 1.0);
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 12; ++j) qp.s_cross(i, j) = 0.005 * uni(rng);
      }
    }
    REQUIRE(s.setup(qp));
    solver::SolverSettings<double> settings;
    settings.max_iterations = 2000;
    int one_pass_steps = 0, saturated_starts = 0;
    bool warm = false;
    for (int step = 0; step < 12; ++step) {
      if (warm) s.shiftWarmStart();
      const solver::SolveStatus status = s.solve(qp, warm, settings);
      INFO("variant " << variant << " step " << step << ": " << solver::toString(status));
      REQUIRE(status == solver::SolveStatus::kOptimal);
      CHECK(kktOf(s, qp).worst() < 1e-7);
      ++total_steps;
      const auto& info = s.info();
      if (warm && info.warm_start_rows >= 1 && info.warm_start_rows <= kBatch &&
          info.entering_rows == 0) {
        CHECK(info.primal_passes == 1);  // no pass for z(lambda_0)
        ++one_pass_steps;
        saturated_starts += info.saturated_soft > 0 ? 1 : 0;
      }
      advance(qp, s, rng, 0.02);
      warm = true;
    }
    INFO("variant " << variant << ": " << one_pass_steps << " warm steps of one sweep, "
                    << saturated_starts << " with saturated rows");
    CHECK(one_pass_steps >= 3);
  }
  CHECK(total_steps == 48);
}

TEST_CASE("a partial step moves only the multipliers: one direction pass per entering row",
          "[solver][flight]") {
  // While a row is moved toward its bound, each working row that blocks it (leaves the working
  // set, or changes between held and stretched) is a partial step. Its next step needs only
  // the moving row's value, which moves at the rate the Schur complement gives, so the iterate
  // follows once the row is done: in one pass over all the multipliers' changes. Every
  // entering row then costs one response and at most one direction pass, whatever its
  // partial steps (before: one direction pass more for each). Warm-started flight-size
  // sequences (a cold first step) with 30-50 active bounds, hard, soft and soft with an L2
  // part (stretched rows); every solution certified by the independent KKT checker.
  static Solver s;
  int drops = 0, solved = 0, solves_with_drops = 0;
  for (int seq = 0; seq < kSequences; ++seq) {
    std::mt19937 rng(300 + static_cast<unsigned>(seq));
    testing::RandomProblemOptions opt;
    opt.infinite_share = 0.85;
    opt.pull = 0.6;
    opt.soft_states = seq % 3 != 0;
    opt.soft_quadratic = seq % 3 == 2 ? 50.0 : 0.0;
    Qp qp = testing::randomProblem<double, 12, 4, 35, 5>(7300 + static_cast<unsigned>(seq), opt);
    REQUIRE(s.setup(qp));
    solver::SolverSettings<double> settings;
    settings.max_iterations = 2000;
    for (int step = 0; step < 8; ++step) {
      const bool warm = step > 0;
      if (warm) s.shiftWarmStart();
      const solver::SolveStatus status = s.solve(qp, warm, settings);
      if (status == solver::SolveStatus::kWorkingSetFull) break;
      const auto& info = s.info();
      INFO("sequence " << seq << " step " << step << " " << solver::toString(status) << ": "
                       << info.entering_rows << " entering rows, " << info.drops
                       << " partial steps, " << info.iterations << " passes");
      REQUIRE(status == solver::SolveStatus::kOptimal);
      CHECK(kktOf(s, qp).worst() < 1e-7);
      // Cold, the first row enters an empty working set: its direction is its response.
      const int direction_passes = info.iterations - info.warm_start_rows - info.entering_rows;
      CHECK(direction_passes <= info.entering_rows - (warm ? 0 : 1));
      solves_with_drops += info.drops > 0 ? 1 : 0;
      drops += info.drops;
      ++solved;
      advance(qp, s, rng, 1.0);
    }
  }
  INFO(solved << " solved, " << drops << " partial steps in " << solves_with_drops << " solves");
  CHECK(solved >= 6 * kSequences);
  CHECK(solves_with_drops >= kSequences / 3);  // the partial steps this is about do happen
}
