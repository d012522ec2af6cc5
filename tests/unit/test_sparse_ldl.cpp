// The fixed-pattern sparse LDL' (sparse_ldl.hpp) against dense references:
// solutions against a dense LU, inertia against the eigenvalues, and the
// failures it must report (a rank-deficient Jacobian, a non-finite value, an
// index out of range). The matrices have Ipopt's augmented-system layout
// (variables first, constraint rows after them, no entry between two rows).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <stdexcept>

#include "wolf/nlp/sparse_ldl.hpp"

namespace wolf::ldl {
namespace {

struct Triplets {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  void add(int r, int c, double v) { rows.push_back(r), cols.push_back(c), values.push_back(v); }
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t e = 0; e < rows.size(); ++e) {
      K(rows[e], cols[e]) += values[e];
      if (rows[e] != cols[e]) K(cols[e], rows[e]) += values[e];
    }
    return K;
  }
};

// [H, J'; J, 0] with H = B B' + shift I banded over `band` neighbours and
// a sparse J of m rows (row r reads variables r, r + 1 and a random one), so
// the constraint rows are linearly independent. Lower-triangle entries.
Triplets kkt(int n, int m, double shift, int band, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Triplets t;
  t.n = n + m;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - band); j <= i; ++j) B(i, j) = g(rng);
  const Eigen::MatrixXd H = B * B.transpose() + shift * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j)
      if (i == j || H(i, j) != 0.0) t.add(i, j, H(i, j));
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int r = 0; r < m; ++r) {
    t.add(n + r, r, 1.0 + std::abs(g(rng)));
    t.add(n + r, r + 1, g(rng));
    const int other = pick(rng);
    if (other != r && other != r + 1) t.add(n + r, other, g(rng));
    t.add(n + r, n + r, 0.0);  // the structural diagonal Ipopt always passes
  }
  return t;
}

Eigen::VectorXd solve_with(SparseLdl& ldl, const Eigen::VectorXd& b) {
  Eigen::VectorXd x = b;
  ldl.solve({x.data(), static_cast<std::size_t>(x.size())});
  return x;
}

TEST(SparseLdl, SolvesAKktSystemAsADenseLuDoes) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Triplets t = kkt(60, 25, 0.1, 3, seed);
    SparseLdl ldl(t.n, t.rows, t.cols);
    const FactorInfo info = ldl.factorize(t.values);
    ASSERT_EQ(info.status, FactorStatus::kOk) << "seed " << seed;
    EXPECT_EQ(info.negative_pivots, 25);  // inertia (n, m, 0) of a KKT matrix
    const Eigen::MatrixXd K = t.dense();
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(t.n, -1.0, 2.0);
    const Eigen::VectorXd x = solve_with(ldl, b);
    const Eigen::VectorXd reference = K.partialPivLu().solve(b);
    EXPECT_LT((x - reference).norm(), 1e-10 * reference.norm()) << "seed " << seed;
    EXPECT_LT((K * x - b).norm(), 1e-12 * b.norm() * K.norm()) << "seed " << seed;
  }
}

TEST(SparseLdl, InertiaMatchesTheEigenvaluesOfAnIndefiniteMatrix) {
  // A negative shift makes H indefinite; while the factorisation succeeds
  // the signs of D count the eigenvalues' (Sylvester).
  int checked = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Triplets t = kkt(40, 10, -0.8, 1, seed);
    SparseLdl ldl(t.n, t.rows, t.cols);
    const FactorInfo info = ldl.factorize(t.values);
    if (info.status != FactorStatus::kOk) continue;
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(t.dense()).eigenvalues();
    EXPECT_EQ(info.negative_pivots, (eig.array() < 0.0).count()) << "seed " << seed;
    EXPECT_GT(info.negative_pivots, 10) << "seed " << seed;  // H itself is indefinite
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(SparseLdl, AConstraintRowIsEliminatedAfterItsVariable) {
  // Row x0 = 0 reads only x0, while x0 is coupled to every other variable:
  // minimum degree eliminates the row first, where its pivot is exactly
  // zero. The matching holds it back until x0 is eliminated.
  const int n = 8;
  Triplets t;
  t.n = n + 1;
  for (int i = 0; i < n; ++i) t.add(i, i, 4.0);
  for (int i = 1; i < n; ++i) t.add(i, 0, 0.5);
  t.add(n, 0, 1.0);
  t.add(n, n, 0.0);
  SparseLdl ldl(t.n, t.rows, t.cols);
  const auto& order = ldl.permutation();
  const auto position = [&](int node) {
    return std::find(order.begin(), order.end(), node) - order.begin();
  };
  EXPECT_GT(position(n), position(0));
  const FactorInfo info = ldl.factorize(t.values);
  ASSERT_EQ(info.status, FactorStatus::kOk);
  EXPECT_EQ(info.negative_pivots, 1);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(t.n);
  EXPECT_LT((t.dense() * solve_with(ldl, b) - b).norm(), 1e-13);
}

TEST(SparseLdl, RepeatedEntriesAreSummed) {
  Triplets t = kkt(30, 10, 0.5, 2, 7);
  Triplets split = t;
  for (std::size_t e = 0; e < t.rows.size(); ++e)
    if (t.rows[e] == t.cols[e] && t.rows[e] < 30) {
      split.values[e] *= 0.25;
      split.add(t.rows[e], t.cols[e], 0.75 * t.values[e]);
    }
  SparseLdl whole(t.n, t.rows, t.cols), parts(split.n, split.rows, split.cols);
  ASSERT_EQ(whole.factorize(t.values).status, FactorStatus::kOk);
  ASSERT_EQ(parts.factorize(split.values).status, FactorStatus::kOk);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(t.n, 1.0, 3.0);
  EXPECT_LT((solve_with(whole, b) - solve_with(parts, b)).norm(), 1e-11);
}

TEST(SparseLdl, ARankDeficientJacobianIsSingular) {
  Triplets t = kkt(20, 5, 0.5, 1, 3);
  // Row 5 repeats row 4 (the same entries, shifted to the new row index).
  const int n = 20, old_rows = static_cast<int>(t.rows.size());
  t.n += 1;
  for (int e = 0; e < old_rows; ++e)
    if (t.rows[e] == n + 4 && t.cols[e] < n) t.add(n + 5, t.cols[e], t.values[e]);
  t.add(n + 5, n + 5, 0.0);
  SparseLdl ldl(t.n, t.rows, t.cols);
  EXPECT_EQ(ldl.factorize(t.values).status, FactorStatus::kSingular);
  // Ipopt's remedy, -delta_c on the rows, makes it factorisable.
  for (std::size_t e = 0; e < t.rows.size(); ++e)
    if (t.rows[e] == t.cols[e] && t.rows[e] >= n) t.values[e] = -1e-8;
  const FactorInfo info = ldl.factorize(t.values);
  EXPECT_EQ(info.status, FactorStatus::kOk);
  EXPECT_EQ(info.negative_pivots, 6);
}

TEST(SparseLdl, ANonFiniteValueIsReported) {
  Triplets t = kkt(10, 3, 0.5, 1, 5);
  t.values[4] = std::numeric_limits<double>::quiet_NaN();
  SparseLdl ldl(t.n, t.rows, t.cols);
  EXPECT_EQ(ldl.factorize(t.values).status, FactorStatus::kNotFinite);
}

TEST(SparseLdl, AnIndexOutOfRangeIsRefused) {
  EXPECT_THROW(SparseLdl(3, {0, 1, 3}, {0, 1, 0}), std::invalid_argument);
  EXPECT_THROW(SparseLdl(3, {0, -1}, {0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace wolf::ldl
