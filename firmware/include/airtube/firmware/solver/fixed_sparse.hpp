#pragma once
/// @file
/// A fixed-size matrix kept as a list of its nonzeros (no heap), for the
/// products with A and B in every Riccati pass: the quadcopter's A = I + Ts Ac has 20 nonzeros of
/// 144 and B 16 of 48, so the lists do a fraction of the dense work. A square matrix keeps its
/// diagonal as a dense vector (one vectorised product) and lists only the off-diagonal nonzeros:
/// A's list is then 8 entries instead of 20.

#include <Eigen/Core>

namespace airtube::solver {

template <typename Scalar, int Rows, int Cols>
class FixedSparse {
 public:
  /// Capacity: a third of the entries; a denser matrix is better multiplied dense.
  static constexpr int kCapacity = (Rows * Cols + 2) / 3;

  /// Records the nonzeros of m, row by row. Returns false (and holds nothing) if there are more
  /// than kCapacity.
  bool assign(const Eigen::Matrix<Scalar, Rows, Cols>& m) {
    count_ = 0;
    if constexpr (kSquare) diagonal_ = m.diagonal();
    for (int i = 0; i < Rows; ++i) {
      for (int j = 0; j < Cols; ++j) {
        if (kSquare && i == j) continue;
        if (m(i, j) != Scalar(0)) {
          if (count_ == kCapacity) {
            count_ = 0;
            return false;
          }
          row_[count_] = static_cast<unsigned char>(i);
          col_[count_] = static_cast<unsigned char>(j);
          value_[count_] = m(i, j);
          ++count_;
        }
      }
    }
    return true;
  }
  /// Nonzeros in the list (the off-diagonal ones of a square matrix).
  int nonzeros() const { return count_; }

  /// out = M V, V a vector or a block of columns (Cols x K).
  template <typename In, typename Out>
  void multiply(const In& v, Out& out) const {
    if constexpr (kSquare) {
      out = diagonal_.asDiagonal() * v;
    } else {
      out.setZero();
    }
    for (int n = 0; n < count_; ++n) out.row(row_[n]) += value_[n] * v.row(col_[n]);
  }
  /// out += M' V, V a vector or a block of columns (Rows x K).
  template <typename In, typename Out>
  void addTransposeMultiply(const In& v, Out& out) const {
    if constexpr (kSquare) out += diagonal_.asDiagonal() * v;
    for (int n = 0; n < count_; ++n) out.row(col_[n]) += value_[n] * v.row(row_[n]);
  }

 private:
  static constexpr bool kSquare = Rows == Cols;
  Eigen::Matrix<Scalar, kSquare ? Rows : 1, 1> diagonal_;
  static_assert(Rows <= 256 && Cols <= 256, "indices are stored in one byte");
  unsigned char row_[kCapacity];
  unsigned char col_[kCapacity];
  Scalar value_[kCapacity];
  int count_ = 0;
};

}  // namespace airtube::solver
