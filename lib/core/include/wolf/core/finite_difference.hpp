#pragma once
// Central differences of a vector function, for Hessians taken from exact
// gradients or Jacobians.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace wolf {

// Columns `columns` of dg/dw at w (g: R^n -> R^r) by central differences
// with steps 1e-6 max(1, |w_j|): r x columns.size(). `g(x, out)` writes g(x)
// into `out`, an Eigen::VectorXd that keeps its storage from one call to the
// next (g sizes it on the first), so no column allocates.
template <class G>
Eigen::MatrixXd central_difference_columns(const G& g, const Eigen::VectorXd& w,
                                           const std::vector<int>& columns) {
  Eigen::MatrixXd D;
  Eigen::VectorXd x = w, plus, minus;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const int j = columns[c];
    const double h = 1e-6 * std::max(1.0, std::abs(w(j)));
    x(j) = w(j) + h;
    g(x, plus);
    x(j) = w(j) - h;
    g(x, minus);
    x(j) = w(j);
    if (D.size() == 0) D.resize(plus.size(), static_cast<Eigen::Index>(columns.size()));
    D.col(static_cast<Eigen::Index>(c)) = (plus - minus) / (2.0 * h);
  }
  return D;
}

// Every column of dg/dw, as above.
template <class G>
Eigen::MatrixXd central_difference_jacobian(const G& g, const Eigen::VectorXd& w) {
  std::vector<int> all(static_cast<std::size_t>(w.size()));
  for (std::size_t j = 0; j < all.size(); ++j) all[j] = static_cast<int>(j);
  return central_difference_columns(g, w, all);
}

}  // namespace wolf
