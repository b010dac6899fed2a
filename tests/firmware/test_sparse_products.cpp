// The structured products of the Riccati pass against dense ones: A through its diagonal and
// gathered off-diagonals (FixedSparse), B without its zero rows (RowCompactMatrix), on vectors and
// on blocks of columns.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <initializer_list>

#include "airtube/firmware/solver/fixed_sparse.hpp"
#include "airtube/firmware/solver/row_compact.hpp"

using airtube::solver::FixedSparse;
using airtube::solver::RowCompactMatrix;

namespace {

using MatB = Eigen::Matrix<double, 12, 4>;

/// A 12 x 4 matrix with nonzeros only on `rows`, from a fixed seed.
MatB withRows(std::initializer_list<int> rows, unsigned seed) {
  std::srand(seed);
  MatB m = MatB::Zero();
  for (const int r : rows) m.row(r) = Eigen::RowVector4d::Random();
  return m;
}

/// M V and acc + M' V through the gathered form against the dense products, V with K columns.
template <int K>
void checkAgainstDense(const FixedSparse<double, 12>& sparse,
                       const Eigen::Matrix<double, 12, 12>& m) {
  using Block = Eigen::Matrix<double, 12, K>;
  const Block v = Block::Random();
  Block out;
  sparse.multiply(v, out);
  CHECK((out - m * v).cwiseAbs().maxCoeff() < 1e-14);
  Block acc = Block::Random();
  const Block acc_dense = acc + m.transpose() * v;
  sparse.addTransposeMultiply(v, acc);
  CHECK((acc - acc_dense).cwiseAbs().maxCoeff() < 1e-14);
}

}  // namespace

TEST_CASE("B without its zero rows: the products equal the dense ones") {
  // The quadcopter's pattern (vertical speed, three body rates), one row, and all rows.
  const MatB cases[] = {withRows({5, 9, 10, 11}, 1), withRows({0}, 2),
                        withRows({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, 3)};
  const int expected_rows[] = {4, 1, 12};
  for (int c = 0; c < 3; ++c) {
    const MatB& b = cases[c];
    RowCompactMatrix<double, 12, 4> compact;
    compact.assign(b);
    CHECK(compact.nonzeroRows() == expected_rows[c]);

    const Eigen::Matrix<double, 12, 1> w = Eigen::Matrix<double, 12, 1>::Random();
    Eigen::Vector4d g = Eigen::Vector4d::Random();
    const Eigen::Vector4d g_dense = g + b.transpose() * w;
    compact.addTransposeMultiply(w, g);
    CHECK((g - g_dense).cwiseAbs().maxCoeff() < 1e-14);

    const Eigen::Vector4d u = Eigen::Vector4d::Random();
    Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Random();
    const Eigen::Matrix<double, 12, 1> x_dense = x + b * u;
    compact.addMultiply(u, x);
    CHECK((x - x_dense).cwiseAbs().maxCoeff() < 1e-14);

    // Blocks of three columns (the batched responses of the warm start).
    const Eigen::Matrix<double, 12, 3> wb = Eigen::Matrix<double, 12, 3>::Random();
    Eigen::Matrix<double, 4, 3> gb = Eigen::Matrix<double, 4, 3>::Zero();
    compact.addTransposeMultiply(wb, gb);
    CHECK((gb - b.transpose() * wb).cwiseAbs().maxCoeff() < 1e-14);
    const Eigen::Matrix<double, 4, 3> ub = Eigen::Matrix<double, 4, 3>::Random();
    Eigen::Matrix<double, 12, 3> xb = Eigen::Matrix<double, 12, 3>::Zero();
    compact.addMultiply(ub, xb);
    CHECK((xb - b * ub).cwiseAbs().maxCoeff() < 1e-14);
  }
}

TEST_CASE("B without its zero rows: a zero matrix keeps nothing and adds nothing") {
  RowCompactMatrix<double, 12, 4> compact;
  compact.assign(withRows({3, 4}, 4));
  compact.assign(MatB::Zero());  // assigning again forgets the old rows
  CHECK(compact.nonzeroRows() == 0);
  Eigen::Vector4d g(1, 2, 3, 4);
  compact.addTransposeMultiply(Eigen::Matrix<double, 12, 1>::Ones().eval(), g);
  CHECK(g == Eigen::Vector4d(1, 2, 3, 4));
}

TEST_CASE("A through its gathered off-diagonals: the products equal the dense ones") {
  // A = I + Ts Ac with the quadcopter's 8 off-diagonal couplings (one a row, one a column), and a
  // matrix with two in some rows and columns.
  Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Identity();
  const int couplings[8][2] = {{0, 3}, {1, 4}, {2, 5}, {3, 7}, {4, 6}, {6, 9}, {7, 10}, {8, 11}};
  for (int n = 0; n < 8; ++n) a(couplings[n][0], couplings[n][1]) = 0.1 * (n + 1) - 0.45;
  Eigen::Matrix<double, 12, 12> two = a;
  two(0, 7) = 0.25;   // row 0 and column 7 now hold two each
  two(11, 2) = -1.5;  // below the diagonal too
  two(5, 5) = 0.0;    // a zero on the diagonal
  const int expected[] = {8, 10};
  int c = 0;
  for (const auto& m : {a, two}) {
    FixedSparse<double, 12> sparse;
    REQUIRE(sparse.assign(m));
    CHECK(sparse.nonzeros() == expected[c++]);
    checkAgainstDense<1>(sparse, m);  // a vector
    checkAgainstDense<3>(sparse, m);  // three columns: the batched responses of the warm start
  }
}

TEST_CASE("A through its gathered off-diagonals: more than two in a row or a column is refused") {
  FixedSparse<double, 12> sparse;
  Eigen::Matrix<double, 12, 12> row3 = Eigen::Matrix<double, 12, 12>::Identity();
  row3(4, 0) = row3(4, 1) = row3(4, 2) = 1.0;  // three in row 4, one in each column
  CHECK_FALSE(sparse.assign(row3));
  CHECK(sparse.nonzeros() == 0);  // holds nothing
  Eigen::Matrix<double, 12, 12> column3 = Eigen::Matrix<double, 12, 12>::Identity();
  column3(0, 9) = column3(1, 9) = column3(2, 9) = 1.0;  // three in column 9
  CHECK_FALSE(sparse.assign(column3));
  CHECK_FALSE(sparse.assign(Eigen::Matrix<double, 12, 12>::Ones()));
  // A refused matrix leaves a product of zeros, not the last matrix's.
  Eigen::Matrix<double, 12, 1> out;
  sparse.multiply(Eigen::Matrix<double, 12, 1>::Ones().eval(), out);
  CHECK(out.isZero(0.0));
}
