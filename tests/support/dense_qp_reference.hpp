#pragma once
/// @file
/// An independent dense reference for the tests (heap allowed here): a primal-dual
/// interior-point method (Mehrotra predictor-corrector) for
///   min 1/2 w'H w + f'w   s.t.   G w <= h,
/// with H positive semidefinite. Written from the textbook method, sharing nothing with the
/// firmware's active-set solver. (G is dense in the interface; its products inside run on its
/// nonzeros.)

#include <Eigen/Dense>

namespace airtube::testing {

struct DenseQpResult {
  Eigen::VectorXd w;
  Eigen::VectorXd multipliers;  ///< of G w <= h, >= 0
  int iterations = 0;
  bool converged = false;
  bool polished = false;  ///< the crossover to the exact active-set solution succeeded
};

DenseQpResult solveDenseQp(const Eigen::MatrixXd& h, const Eigen::VectorXd& f,
                           const Eigen::MatrixXd& g, const Eigen::VectorXd& hvec,
                           double tol = 1e-10, int max_iterations = 500);

}  // namespace airtube::testing
