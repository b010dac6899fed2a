#pragma once
/// @file
/// Matrix exponential of a fixed-size matrix by scaling and squaring of a Taylor series.
///
/// Used offline-style (once at set-up) to discretise the linear model with an exact zero-order
/// hold. Bounded work: a fixed number of series terms and at most kMaxSquarings squarings.

#include <Eigen/Core>
#include <cmath>

namespace airtube::model {

/// exp(M) for a fixed-size square matrix. The matrix is scaled by 2^-s so that its 1-norm is
/// below 0.5, where kTerms = 18 Taylor terms reach machine precision in double, then squared s
/// times. For nilpotent M (the quadcopter's augmented model is a chain of integrators) the series
/// is exact once kTerms exceeds the nilpotency index.
template <typename Derived>
typename Derived::PlainObject matrixExponential(const Eigen::MatrixBase<Derived>& m) {
  using Plain = typename Derived::PlainObject;
  using Scalar = typename Derived::Scalar;
  static_assert(
      Derived::RowsAtCompileTime > 0 && Derived::RowsAtCompileTime == Derived::ColsAtCompileTime,
      "matrixExponential needs a fixed-size square matrix");
  constexpr int kTerms = 18;
  constexpr int kMaxSquarings = 40;

  const Scalar norm1 = m.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  Scalar scale = Scalar(1);
  while (norm1 * scale > Scalar(0.5) && squarings < kMaxSquarings) {
    scale *= Scalar(0.5);
    ++squarings;
  }
  const Plain a = m * scale;
  // Horner form: I + a (I + a/2 (I + a/3 (...))).
  Plain result = Plain::Identity();
  for (int term = kTerms; term >= 1; --term) {
    result = (Plain::Identity() + (a * result) / Scalar(term)).eval();
  }
  for (int i = 0; i < squarings; ++i) {
    result = (result * result).eval();
  }
  return result;
}

}  // namespace airtube::model
