#include "wolf/dynamics/model.hpp"

#include "wolf/core/finite_difference.hpp"

namespace wolf {

void DynamicsModel::weighted_hessian(double t, const VecRef& x, const VecRef& u, const VecRef& a,
                                     MatOut H) const {
  const int n = state_dim(), m = control_dim();
  HessianWorkspace& ws = hessian_ws_;
  ws.A.resize(n, n);
  ws.B.resize(n, m);
  auto weighted_jacobian = [&](const Eigen::VectorXd& w, Eigen::VectorXd& g) {
    jacobians(t, w.head(n), w.tail(m), ws.A, ws.B);
    g.resize(n + m);
    g.head(n).noalias() = ws.A.transpose() * a;
    g.tail(m).noalias() = ws.B.transpose() * a;
  };
  ws.w.resize(n + m);
  ws.w << x, u;
  H = central_difference_jacobian(weighted_jacobian, ws.w, ws.differences);
}

void add_part_hessian(const Eigen::Ref<const Eigen::MatrixXd>& H_part, int n, int m, int N,
                      int x_offset, int u_offset, MatOut H) {
  H.block(x_offset, x_offset, n, n) += H_part.topLeftCorner(n, n);
  H.block(x_offset, N + u_offset, n, m) += H_part.topRightCorner(n, m);
  H.block(N + u_offset, x_offset, m, n) += H_part.bottomLeftCorner(m, n);
  H.block(N + u_offset, N + u_offset, m, m) += H_part.bottomRightCorner(m, m);
}

}  // namespace wolf
