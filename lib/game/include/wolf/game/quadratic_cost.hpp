#pragma once
// Joint quadratic cost of the canonical LQ games:
//   l_i   = 0.5 (x - x_ref)' Q (x - x_ref) + 0.5 u_i' R u_i
//   phi_i = 0.5 (x_K - x_ref)' Qf (x_K - x_ref)
// with x the joint state (players stacked in order) and u_i player i's control.
#include "wolf/game/game.hpp"

namespace wolf {

class QuadraticCost final : public CostTerm {
 public:
  // Q, Qf: nx x nx (symmetric); R: m_i x m_i; x_ref: nx.
  QuadraticCost(const JointLayout& layout, int player, Eigen::MatrixXd Q, Eigen::MatrixXd R,
                Eigen::MatrixXd Qf, Eigen::VectorXd x_ref);

  double stage_value(double t, const VecRef& w) const override;
  void stage_gradient(double t, const VecRef& w, VecOut g) const override;
  void stage_hessian(double t, const VecRef& w, const std::vector<int>& indices,
                     MatOut H) const override;
  double terminal_value(const VecRef& x) const override;
  void terminal_gradient(const VecRef& x, VecOut g) const override;
  void terminal_hessian(const VecRef& x, MatOut H) const override;

 private:
  int nx_, u_offset_, m_;
  Eigen::MatrixXd Q_, R_, Qf_;
  Eigen::VectorXd x_ref_;
  // x - x_ref and the products with it, sized at the first evaluation (no
  // allocation after it; a game is evaluated by one thread at a time).
  mutable Eigen::VectorXd dx_, Q_dx_, R_u_;
};

}  // namespace wolf
