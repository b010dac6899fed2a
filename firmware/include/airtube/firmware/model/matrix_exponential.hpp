#pragma once
/// @file
/// Matrix exponential of a fixed-size matrix by scaling and squaring of a Taylor series.
///
/// Used offline-style (once at set-up) to discretise the linear model with an exact zero-order
/// hold. Bounded work: a fixed number of series terms and at most kMaxSquarings squarings.

#include <Eigen/Core>
#include <cmath>

namespace airtube::model {

/// out = x y for fixed-size square matrices, in plain coefficient loops: the order of every sum
/// is fixed (the same gains on every target), and none of Eigen's general product kernels is
/// compiled for it. (At 17 x 17 Eigen takes its blocked product path, which was most of this
/// file's compile time in each of the five builds; this runs once at set-up, so its speed does
/// not matter.)
template <typename Plain>
void multiplySquare(const Plain& x, const Plain& y, Plain& out) {
  constexpr int kSize = Plain::RowsAtCompileTime;
  for (int i = 0; i < kSize; ++i) {
    for (int j = 0; j < kSize; ++j) {
      typename Plain::Scalar sum(0);
      for (int t = 0; t < kSize; ++t) sum += x(i, t) * y(t, j);
      out(i, j) = sum;
    }
  }
}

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
  Plain product;
  for (int term = kTerms; term >= 1; --term) {
    multiplySquare(a, result, product);
    result = product / Scalar(term);
    result.diagonal().array() += Scalar(1);
  }
  for (int i = 0; i < squarings; ++i) {
    multiplySquare(result, result, product);
    result = product;
  }
  return result;
}

}  // namespace airtube::model
