#pragma once
// Central finite differences for derivative tests: step h_i = rel_step *
// max(1, |x_i|) per component.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>

namespace wolf::test {

using VectorFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

inline Eigen::MatrixXd central_difference(const VectorFunction& f, const Eigen::VectorXd& x,
                                          double rel_step = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = rel_step * std::max(1.0, std::abs(x(i)));
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

// Fourth-order (Richardson) central differences: truncation O(h^4), for
// strongly nonlinear maps where a step large enough to beat roundoff would
// leave a visible O(h^2) error.
inline Eigen::MatrixXd central_difference4(const VectorFunction& f, const Eigen::VectorXd& x,
                                           double rel_step) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = rel_step * std::max(1.0, std::abs(x(i)));
    auto at = [&](double s) {
      Eigen::VectorXd xs = x;
      xs(i) += s * h;
      return f(xs);
    };
    J.col(i) = (8.0 * (at(1.0) - at(-1.0)) - (at(2.0) - at(-2.0))) / (12.0 * h);
  }
  return J;
}

// Largest violation of |a - b| <= atol + rtol |b| (<= 0 means all entries pass).
inline double worst_excess(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double atol,
                           double rtol) {
  double worst = -1.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      worst = std::max(worst, std::abs(a(i, j) - b(i, j)) - (atol + rtol * std::abs(b(i, j))));
  return worst;
}

}  // namespace wolf::test
