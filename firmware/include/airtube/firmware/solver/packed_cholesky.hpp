#pragma once
/// @file
/// Cholesky factor L (M = L L') of the working set's Schur complement, grown one row at a time
/// and shrunk by deleting any row, in packed lower-triangular storage of fixed capacity.

#include <cmath>
#include <cstddef>

namespace airtube::solver {

template <typename Scalar, int Capacity>
class PackedCholesky {
 public:
  static constexpr int kCapacity = Capacity;
  int size() const { return n_; }
  void clear() { n_ = 0; }

  /// Solves L y = b in place (b has size()).
  void forwardSolve(Scalar* b) const {
    for (int i = 0; i < n_; ++i) {
      const Scalar* row = rowPtr(i);
      Scalar sum = b[i];
      for (int j = 0; j < i; ++j) sum -= row[j] * b[j];
      b[i] = sum / row[i];
    }
  }

  /// Solves L' x = y in place.
  void backwardSolve(Scalar* y) const {
    for (int i = n_ - 1; i >= 0; --i) {
      Scalar sum = y[i];
      for (int j = i + 1; j < n_; ++j) sum -= rowPtr(j)[i] * y[j];
      y[i] = sum / rowPtr(i)[i];
    }
  }

  /// Column q of M = L L': out[r] = sum_k L(r, k) L(q, k), r < size().
  void productColumn(int q, Scalar* out) const {
    const Scalar* lq = rowPtr(q);
    for (int r = 0; r < n_; ++r) {
      const Scalar* lr = rowPtr(r);
      const int last = r < q ? r : q;
      Scalar sum = 0;
      for (int k = 0; k <= last; ++k) sum += lr[k] * lq[k];
      out[r] = sum;
    }
  }

  /// Appends a row: `l` is L^-1 m (from forwardSolve of the new column m), diag the square root
  /// of the Schur complement. Returns false when full.
  [[nodiscard]] bool append(const Scalar* l, Scalar diag) {
    if (n_ >= Capacity) return false;
    Scalar* row = rowPtr(n_);
    for (int j = 0; j < n_; ++j) row[j] = l[j];
    row[n_] = diag;
    ++n_;
    return true;
  }

  /// Deletes row and column q of M and refactors the trailing block with a rank-one update: L33'
  /// L33'^T = L33 L33^T + l32 l32^T. O(size^2).
  void remove(int q) {
    // Column q below the diagonal becomes the update vector.
    Scalar x[std::size_t{Capacity}];
    const int tail = n_ - q - 1;
    for (int i = 0; i < tail; ++i) x[i] = rowPtr(q + 1 + i)[q];
    // Shift rows q+1.. up by one and drop column q.
    for (int i = q + 1; i < n_; ++i) {
      const Scalar* src = rowPtr(i);
      Scalar tmp[std::size_t{Capacity}];
      for (int j = 0; j < i; ++j) tmp[j] = (j < q) ? src[j] : src[j + 1];
      Scalar* dst = rowPtr(i - 1);
      for (int j = 0; j < i; ++j) dst[j] = tmp[j];
    }
    --n_;
    // Rank-one update of the trailing block (rows/cols q..n_-1).
    for (int k = 0; k < tail; ++k) {
      Scalar* rk = rowPtr(q + k);
      const Scalar lkk = rk[q + k];
      const Scalar r = hypot(lkk, x[k]);
      const Scalar c = r / lkk;
      const Scalar s = x[k] / lkk;
      rk[q + k] = r;
      for (int i = k + 1; i < tail; ++i) {
        Scalar* ri = rowPtr(q + i);
        ri[q + k] = (ri[q + k] + s * x[i]) / c;
        x[i] = c * x[i] - s * ri[q + k];
      }
    }
  }

 private:
  static Scalar hypot(Scalar a, Scalar b) {
    const Scalar aa = a < 0 ? -a : a;
    const Scalar bb = b < 0 ? -b : b;
    const Scalar big = aa > bb ? aa : bb;
    if (big == Scalar(0)) return Scalar(0);
    const Scalar ra = aa / big, rb = bb / big;
    return big * std::sqrt(ra * ra + rb * rb);
  }
  Scalar* rowPtr(int i) { return data_ + i * (i + 1) / 2; }
  const Scalar* rowPtr(int i) const { return data_ + i * (i + 1) / 2; }

  Scalar data_[std::size_t{Capacity * (Capacity + 1) / 2}];
  int n_ = 0;
};

}  // namespace airtube::solver
