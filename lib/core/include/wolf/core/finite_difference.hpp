#pragma once
// Central differences of a vector function, for Hessians taken from exact
// gradients or Jacobians.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace wolf {

// Columns `columns` of dg/dw at w (g: R^n -> R^r, returning Eigen::VectorXd)
// by central differences with steps 1e-6 max(1, |w_j|): r x columns.size().
template <class G>
Eigen::MatrixXd central_difference_columns(const G& g, const Eigen::VectorXd& w,
                                           const std::vector<int>& columns) {
  Eigen::MatrixXd D;
  Eigen::VectorXd x = w;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const int j = columns[c];
    const double h = 1e-6 * std::max(1.0, std::abs(w(j)));
    x(j) = w(j) + h;
    const Eigen::VectorXd plus = g(x);
    x(j) = w(j) - h;
    const Eigen::VectorXd minus = g(x);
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
