#pragma once
/// @file
/// A fixed-size matrix stored without its zero rows (no heap), for the products with B in every
/// Riccati pass. The quadcopter's B has four nonzero rows of twelve (vertical speed and the three
/// body rates), each a dense row of four motor coefficients: kept as four contiguous columns of
/// four, B'v is four short vector updates and B u four dot products of length four, a third of
/// the dense work, and each piece is one or two SIMD operations where the host has them.

#include <Eigen/Core>
#include <cstddef>

namespace airtube::solver {

template <typename Scalar, int Rows, int Cols>
class RowCompactMatrix {
 public:
  static_assert(Rows <= 256, "row indices are stored in one byte");

  /// Records the nonzero rows of m, in order (a matrix of zeros keeps none).
  void assign(const Eigen::Matrix<Scalar, Rows, Cols>& m) {
    count_ = 0;
    for (int i = 0; i < Rows; ++i) {
      if (m.row(i).isZero(Scalar(0))) continue;
      row_index_[count_] = static_cast<unsigned char>(i);
      rows_transposed_.col(count_) = m.row(i).transpose();
      ++count_;
    }
  }
  /// Rows with a nonzero entry.
  int nonzeroRows() const { return count_; }

  /// out += M' V, V a vector or a block of columns (Rows x K), out Cols x K.
  template <typename In, typename Out>
  void addTransposeMultiply(const In& v, Out& out) const {
    for (int r = 0; r < count_; ++r) {
      out.noalias() += rows_transposed_.col(r) * v.row(row_index_[r]);
    }
  }
  /// out += M V, V a vector or a block of columns (Cols x K), out Rows x K.
  template <typename In, typename Out>
  void addMultiply(const In& v, Out& out) const {
    for (int r = 0; r < count_; ++r) {
      out.row(row_index_[r]).noalias() += rows_transposed_.col(r).transpose() * v;
    }
  }

 private:
  Eigen::Matrix<Scalar, Cols, Rows> rows_transposed_;  // column r: nonzero row r, transposed
  unsigned char row_index_[std::size_t{Rows}] = {};
  int count_ = 0;
};

}  // namespace airtube::solver
