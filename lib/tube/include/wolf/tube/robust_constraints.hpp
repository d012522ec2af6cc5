#pragma once
// The constraints WOLF adds to a game whose players carry dynamic tubes
// (tube_model.hpp): every constraint tightened by the paper's theorem
// (tightening.hpp) with gamma read from the tube states, and the control
// bounds tightened by the ancillary controller's worst correction.
#include <memory>
#include <vector>

#include "wolf/game/game.hpp"
#include "wolf/tube/tube_model.hpp"

namespace wolf {

// Where one player's blocks sit in the joint stage vector w.
struct PlayerTube {
  int x_offset = 0;     // the player's core state
  int u_offset = 0;     // the player's core control
  int tube_offset = 0;  // its tube state [Phi; P; alpha] (TubeBounds)
  std::shared_ptr<const TubeBounds> bounds;
};

// Row r: c_r(w) + S_r(w)' gamma(w) + (1/2) sum_j h_j gamma_j(w)^2 + margin, the
// gradient over every player's core states and applied controls, with
// S_rj = sqrt(g_rj^2 + (kappa h_j gamma_j)^2) >= |g_rj| (g_r = grad c_r) the
// gradient magnitude smoothed on the fraction kappa in [0, 1] of the scale
// h_j gamma_j by which the gradient can change across the box (kappa = 0:
// |g|, the paper's theorem). |g| is not differentiable where a component
// crosses zero (a smoothed thrust norm at zero thrust, a gain on boresight),
// and the SCP stalls on such a kink where the row is active (measured in
// docs/method.md; kappa = 1 over-tightens). Since S_rj <= |g_rj|
// + kappa h_j gamma_j, the row is the theorem with at most kappa h_j
// gamma_j^2 added, and keeps its guarantee.
// A diagonal h with diag(h) >=
// Hess c_r over the region (e.g. Gershgorin row sums of the Hessian's
// magnitudes) gives the same guarantee by the same Taylor argument,
//   c(psi* + d) <= c + grad c' d + (1/2) d' diag(h) d,
// and is much less conservative for constraints whose curvature sits in a
// few components (a rate that is sharp in pointing, mild in thrust).
// Its exact
// Jacobian needs grad(S_r' gamma) = Hess c_r ((g_r / S_r) o gamma) (gamma
// held), taken by a central difference of the inner Jacobian along that
// direction; the rest is analytic.
// The constant margin >= 0 covers what the nominal's constraint can rise
// between the knots, where the rows are not imposed (make_robust: rows
// 1-Lipschitz in a relative position).
class TightenedConstraint final : public ConstraintFunction {
 public:
  TightenedConstraint(std::shared_ptr<const ConstraintFunction> inner,
                      std::vector<PlayerTube> tubes, Eigen::VectorXd hessian_diagonal,
                      double gradient_smoothing = 0.0, double margin = 0.0);
  int dim() const override { return inner_->dim(); }
  void value(double t, const VecRef& w, VecOut c) const override;
  void jacobian(double t, const VecRef& w, MatOut J) const override;
  void value_and_jacobian(double t, const VecRef& w, VecOut c, MatOut J) const override;

  // gamma over w (zero outside the core blocks) and, when asked, each tube's
  // d[gamma_x; gamma_u] / d[z; u*] ((n + m) x (tube_dim + m), in tubes' order).
  // Resizes its outputs only when their sizes differ.
  void deviation(const VecRef& w, Eigen::VectorXd& gamma,
                 std::vector<Eigen::MatrixXd>* dgamma) const;

 private:
  // c (when asked) and J (when asked) from one inner Jacobian and deviation.
  void evaluate(double t, const VecRef& w, VecOut* c, MatOut* J) const;
  // out += v' d gamma / dw, from the tubes' blocks.
  void add_through_deviation(const Eigen::RowVectorXd& v,
                             const std::vector<Eigen::MatrixXd>& dgamma,
                             Eigen::Ref<Eigen::RowVectorXd> out) const;

  std::shared_ptr<const ConstraintFunction> inner_;
  std::vector<PlayerTube> tubes_;
  Eigen::VectorXd hessian_diagonal_;  // h over w (zero where gamma is zero)
  double smoothing_;                  // kappa
  double margin_;
  // evaluate's vectors and matrices, sized at the first call: the row is
  // evaluated at every RK4 stage of every knot in every SCP iteration, and
  // allocates nothing after that. A game (and so this row) is evaluated by
  // one thread at a time.
  struct Workspace {
    Eigen::MatrixXd J_inner, J_plus, J_minus;  // dim x nw
    Eigen::VectorXd gamma, direction, shifted, deviation;
    Eigen::RowVectorXd S, inv_S, h_gamma_sq, h_gamma, through, added;
    std::vector<Eigen::MatrixXd> dgamma;
  };
  mutable Workspace ws_;
};

// Rows, one per control norm bound |u_b| <= max_b of the player:
//   (1 + f) (sqrt(|u_b|^2 + eps_b^2) + |du_b(z)|) - max_b <= 0,
// du the ancillary controller's worst correction and f the disturbance's
// fraction of the applied control (the actuator delivers u + d, |d_b| <= f
// |u_b|), so that what the actuator delivers, u* + du + d, stays within the
// bound. eps_b = 1e-3 max_b smooths the origin, where the row is far from
// active.
class AncillaryAuthority final : public ConstraintFunction {
 public:
  AncillaryAuthority(PlayerTube tube, std::vector<NormBound> control_bounds,
                     double disturbance_fraction = 0.0);
  int dim() const override { return static_cast<int>(bounds_.size()); }
  void value(double t, const VecRef& w, VecOut c) const override;
  void jacobian(double t, const VecRef& w, MatOut J) const override;

 private:
  PlayerTube tube_;
  std::vector<NormBound> bounds_;  // offsets within the player's core control
  double fraction_;                // f
  // value's and jacobian's vectors and matrices, sized at the first call
  // (see TightenedConstraint::Workspace).
  struct Workspace {
    Eigen::VectorXd z, du, u, du_b;
    Eigen::MatrixXd ddu;
    Eigen::RowVectorXd d_norm;
  };
  mutable Workspace ws_;
};

}  // namespace wolf
