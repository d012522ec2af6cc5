#pragma once
// Central differences of a vector function, for Hessians taken from exact
// gradients or Jacobians.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace wolf {

// The vectors and the matrix of central_difference_columns, kept by a caller
// that differences at every knot of every iteration: they keep their storage
// from one call to the next, so that only the first call allocates.
struct CentralDifferenceWorkspace {
  Eigen::VectorXd x, plus, minus;
  Eigen::VectorXd D;              // the differences' storage, grown only (their shape varies)
  std::vector<int> every_column;  // central_difference_jacobian's 0, 1, ..., n - 1
};

// Columns `columns` of dg/dw at w (g: R^n -> R^r) by central differences
// with steps 1e-6 max(1, |w_j|): r x columns.size(), a view of ws.D valid
// until ws is used again. `g(x, out)` writes g(x) into `out`, an
// Eigen::VectorXd that keeps its storage from one call to the next (g sizes
// it on the first), so no column allocates.
template <class G>
Eigen::Map<const Eigen::MatrixXd> central_difference_columns(const G& g, const Eigen::VectorXd& w,
                                                             const std::vector<int>& columns,
                                                             CentralDifferenceWorkspace& ws) {
  Eigen::VectorXd &x = ws.x, &plus = ws.plus, &minus = ws.minus;
  x = w;
  Eigen::Index rows = 0;
  const auto cols = static_cast<Eigen::Index>(columns.size());
  for (Eigen::Index c = 0; c < cols; ++c) {
    const int j = columns[static_cast<std::size_t>(c)];
    const double h = 1e-6 * std::max(1.0, std::abs(w(j)));
    x(j) = w(j) + h;
    g(x, plus);
    x(j) = w(j) - h;
    g(x, minus);
    x(j) = w(j);
    rows = plus.size();
    if (ws.D.size() < rows * cols) ws.D.resize(rows * cols);
    Eigen::Map<Eigen::MatrixXd>(ws.D.data(), rows, cols).col(c) = (plus - minus) / (2.0 * h);
  }
  return {ws.D.data(), rows, cols};
}

// Every column of dg/dw, as above.
template <class G>
Eigen::Map<const Eigen::MatrixXd> central_difference_jacobian(const G& g, const Eigen::VectorXd& w,
                                                              CentralDifferenceWorkspace& ws) {
  if (ws.every_column.size() != static_cast<std::size_t>(w.size())) {
    ws.every_column.resize(static_cast<std::size_t>(w.size()));
    std::iota(ws.every_column.begin(), ws.every_column.end(), 0);
  }
  return central_difference_columns(g, w, ws.every_column, ws);
}

}  // namespace wolf
