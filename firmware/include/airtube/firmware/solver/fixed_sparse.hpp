#pragma once
/// @file
/// A fixed-size square matrix kept as its diagonal plus a few gathered off-diagonal entries per
/// row and per column (no heap), for the products with A in every Riccati pass and with Q in
/// the KKT check. The quadcopter's A = I + Ts Ac has 20 nonzeros of 144: its diagonal and one
/// off-diagonal entry in eight of its rows (a position's velocity, a velocity's attitude, an
/// attitude's rate) and in eight of its columns.
///
/// Why gathers and not a list of entries: a list updates one output number per entry, and those
/// scattered scalar stores into a vector that the next step reads whole cannot be forwarded to
/// the vector load (a stall of about a dozen cycles on x86, per pass stage). Here every product
/// is computed whole: out = d .* v + sum_t w_t .* v[c_t], with the index vectors c_t fixed at
/// set-up (an unused slot has weight 0), so the output is written once. The transpose keeps its
/// own gather lists (the columns' entries), for the same reason.

#include <Eigen/Core>
#include <cstddef>

namespace airtube::solver {

template <typename Scalar, int Size, int MaxPerLine = 2>
class FixedSparse {
 public:
  using Vec = Eigen::Matrix<Scalar, Size, 1>;
  static_assert(Size <= 256, "indices are stored in one byte");

  /// Records m's diagonal and its off-diagonal nonzeros. Returns false (and holds none) if a
  /// row or a column has more than MaxPerLine of them: such a matrix is better multiplied dense.
  [[nodiscard]] bool assign(const Eigen::Matrix<Scalar, Size, Size>& m) {
    count_ = 0;
    row_width_ = 0;
    column_width_ = 0;
    diagonal_ = m.diagonal();
    for (int t = 0; t < MaxPerLine; ++t) {
      row_weight_[t].setZero();
      column_weight_[t].setZero();
      for (int i = 0; i < Size; ++i) {
        row_source_[t][i] = static_cast<unsigned char>(i);
        column_source_[t][i] = static_cast<unsigned char>(i);
      }
    }
    int in_row[std::size_t{Size}] = {}, in_column[std::size_t{Size}] = {};
    for (int i = 0; i < Size; ++i) {
      for (int j = 0; j < Size; ++j) {
        if (i == j || m(i, j) == Scalar(0)) continue;
        if (in_row[i] == MaxPerLine || in_column[j] == MaxPerLine) {
          // Holds nothing: the products are zero (reset in place, not by assigning a
          // temporary: the object is half a kilobyte, on a flight computer's stack).
          diagonal_.setZero();
          row_width_ = 0;
          column_width_ = 0;
          count_ = 0;
          return false;
        }
        // (M v)(i) takes m(i, j) v(j); (M' v)(j) takes m(i, j) v(i).
        row_weight_[in_row[i]](i) = m(i, j);
        row_source_[in_row[i]][i] = static_cast<unsigned char>(j);
        column_weight_[in_column[j]](j) = m(i, j);
        column_source_[in_column[j]][j] = static_cast<unsigned char>(i);
        ++in_row[i];
        ++in_column[j];
        ++count_;
        row_width_ = in_row[i] > row_width_ ? in_row[i] : row_width_;
        column_width_ = in_column[j] > column_width_ ? in_column[j] : column_width_;
      }
    }
    return true;
  }
  /// Off-diagonal nonzeros held.
  int nonzeros() const { return count_; }

  /// out = M V, V a vector or a block of columns (Size x K).
  template <typename In, typename Out>
  void multiply(const In& v, Out& out) const {
    for (int c = 0; c < v.cols(); ++c) {
      out.col(c) = gathered(v.col(c), row_weight_, row_source_, row_width_);
    }
  }
  /// out += M' V, V a vector or a block of columns (Size x K).
  template <typename In, typename Out>
  void addTransposeMultiply(const In& v, Out& out) const {
    for (int c = 0; c < v.cols(); ++c) {
      out.col(c) += gathered(v.col(c), column_weight_, column_source_, column_width_);
    }
  }

 private:
  /// d .* v + sum_t weight_t .* v[source_t], computed in registers and returned whole.
  template <typename Col>
  Vec gathered(const Col& v, const Vec (&weight)[std::size_t{MaxPerLine}],
               const unsigned char (&source)[std::size_t{MaxPerLine}][std::size_t{Size}],
               int width) const {
    Vec sum = diagonal_.cwiseProduct(v);
    for (int t = 0; t < width; ++t) {
      Vec picked;
      for (int i = 0; i < Size; ++i) picked(i) = v(source[t][i]);
      sum += weight[t].cwiseProduct(picked);
    }
    return sum;
  }

  Vec diagonal_ = Vec::Zero();
  // Slot t of row i: (M v)(i) += row_weight_[t](i) v(row_source_[t][i]); of column j:
  // (M' v)(j) += column_weight_[t](j) v(column_source_[t][j]). Unused slots weigh 0.
  Vec row_weight_[std::size_t{MaxPerLine}] = {};
  Vec column_weight_[std::size_t{MaxPerLine}] = {};
  unsigned char row_source_[std::size_t{MaxPerLine}][std::size_t{Size}] = {};
  unsigned char column_source_[std::size_t{MaxPerLine}][std::size_t{Size}] = {};
  int row_width_ = 0, column_width_ = 0, count_ = 0;
};

}  // namespace airtube::solver
