#include "wolf/dynamics/model.hpp"

#include <vector>

#include "wolf/core/finite_difference.hpp"

namespace wolf {

void DynamicsModel::weighted_hessian(double t, const VecRef& x, const VecRef& u, const VecRef& a,
                                     MatOut H) const {
  const int n = state_dim(), m = control_dim();
  Eigen::MatrixXd A(n, n), B(n, m);
  auto weighted_jacobian = [&](const Eigen::VectorXd& w) -> Eigen::VectorXd {
    jacobians(t, w.head(n), w.tail(m), A, B);
    Eigen::VectorXd g(n + m);
    g << A.transpose() * a, B.transpose() * a;
    return g;
  };
  Eigen::VectorXd w(n + m);
  w << x, u;
  std::vector<int> all(static_cast<std::size_t>(n + m));
  for (int j = 0; j < n + m; ++j) all[static_cast<std::size_t>(j)] = j;
  H = central_difference_columns(weighted_jacobian, w, all);
}

}  // namespace wolf
