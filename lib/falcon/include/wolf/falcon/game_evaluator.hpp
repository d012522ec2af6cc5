#pragma once
// Nonlinear evaluation of a game on a trajectory: each player's cost,
// dynamics defects of the RK4 map, and the values and Jacobians of every
// nonconvex inequality row (constraints at knots and continuous-time
// accumulator increments). Shared by the SCP linearisation, the merit
// function and the Nash certificate, so all three see the same numbers.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "wolf/core/finite_difference.hpp"
#include "wolf/dynamics/rk4.hpp"
#include "wolf/game/game.hpp"

namespace wolf {

// One block of inequality rows handed to the augmented Lagrangian.
struct InequalityBlock {
  enum class Kind { kNode, kAccumulator, kIntegral };
  int constraint = 0;  // index into Game::constraints
  int knot = 0;        // node: knot k; accumulator: interval [k, k+1]; integral: unused
  Kind kind = Kind::kNode;
  int first_row = 0;
  int dim = 0;
};

// Blocks of rows: path constraints at knots 1..K, continuous-time
// accumulators on intervals 0..K-1, terminal constraints at K.
std::vector<InequalityBlock> inequality_blocks(const Game& game);

class GameEvaluator {
 public:
  explicit GameEvaluator(const Game& game);

  const Game& game() const { return game_; }
  const std::vector<InequalityBlock>& blocks() const { return blocks_; }
  int inequality_rows() const { return rows_; }

  // J_i on the trajectory.
  double player_cost(int i, const GameTrajectory& z);
  // J_i with player i's own trajectory from `own` and the others' from `others`.
  double unilateral_cost(int i, const GameTrajectory& own, const GameTrajectory& others);

  // Own-block derivatives of J_i at knot k (stage, times dt; k = K: terminal):
  // gradient (n_i + m_i, or n_i at K) and Hessian.
  void player_cost_derivatives(int i, const GameTrajectory& z, int k, VecOut g, MatOut H);

  // Dynamics defect x_{k+1} - F(x_k, u_k) of player i; with Jacobians A, B of F.
  void defect(int i, const GameTrajectory& z, int k, VecOut g);
  void defect_with_jacobians(int i, const GameTrajectory& z, int k, VecOut g, MatOut A, MatOut B);
  // Hessian of nu' F(x_k, u_k) in (x_k, u_k): the curvature of player i's
  // dynamics weighted by the multipliers nu of its defects, from the model's
  // weighted Hessians at the RK4 stages (Rk4Discretization::weighted_hessian),
  // symmetrised.
  void weighted_dynamics_hessian(int i, const GameTrajectory& z, int k, const VecRef& nu, MatOut H);

  // Knots whose stage vectors block b reads; its Jacobian has nw columns per
  // knot, in this order.
  const std::vector<int>& block_knots(const InequalityBlock& b) const;
  // Player i's own indices in the stage vector: its states, then its controls.
  const std::vector<int>& own_stage_indices(int i) const {
    return own_stage_[static_cast<std::size_t>(i)];
  }
  // Hessian of nu' c_b in the own variables of `players` (in that order,
  // each player's states, then its controls; its states alone at knot K):
  // a node block's at knot k's stage vector, by central differences of the
  // row's exact Jacobian; an integral block's of its interval [t_k, t_k+1]
  // (the RK4-stage quadrature block_value takes) in (x_k, u_k), by finite
  // differences of the quadrature's exact Jacobian, so with the curvature
  // of the flow between the knots (the other players' stages held: they do
  // not move with these variables).
  void weighted_block_hessian(const InequalityBlock& b, const GameTrajectory& z, int k,
                              const VecRef& nu, const std::vector<int>& players, MatOut H);
  // Value (and Jacobian with respect to the stage vectors of block_knots) of block b.
  void block_value(const InequalityBlock& b, const GameTrajectory& z, VecOut c);
  void block_jacobian(const InequalityBlock& b, const GameTrajectory& z, VecOut c, MatOut J);

  // Every dynamics defect (per player: n_i x K) and inequality row value.
  void residuals(const GameTrajectory& z, std::vector<Eigen::MatrixXd>& defects,
                 Eigen::VectorXd& h);
  // |[g; h+]|_2 of those residuals (SCvx* chi).
  double infeasibility(const GameTrajectory& z);
  // Which residual of `z` is largest: "dynamics of PLAYER at knot k" or
  // "CONSTRAINT at knot k" / "between knots k and k+1" / "over the horizon",
  // with its value; empty when every residual is zero.
  std::string largest_residual(const GameTrajectory& z);
  // Overwrites the rows of private constraints in h (laid out as residuals)
  // with their values when only the owner moves: the owner's trajectory from
  // `candidate`, the other players' from `reference` (the unilateral reading
  // FALCON's merit and its convexified private rows take).
  void unilateral_private_rows(const GameTrajectory& candidate, const GameTrajectory& reference,
                               Eigen::VectorXd& h);

 private:
  void accumulator(const InequalityBlock& b, const GameTrajectory& z, VecOut c, MatOut* J);
  void integral(const InequalityBlock& b, const GameTrajectory& z, VecOut c, MatOut* J);
  // Adds the integral over [t_k, t_k+1] of q(c(t, w(t))) (q(c) = max(0, c)^3
  // with cubic_penalty, else c) to `out`, and its Jacobian in w_k to *J:
  // RK4 stages of game.continuous_time_substeps sub-steps of every moving
  // player from load_knot's knot under the held controls, sensitivities
  // chained through the sub-steps (a held player's columns of *J stay as
  // they are). Returns whether c > 0 in some row at some stage.
  bool interval_integral(const Constraint& con, int dim, int k, bool cubic_penalty, VecOut out,
                         MatOut* J);
  void load_knot(const GameTrajectory& z, int k);  // knot k's states and controls, for the above
  // Walks interval k's RK4 stages from knot_x_ under the held knot_u_:
  // visit(s, t_s, weight) with w_ the stage vector (see the .cpp). Players
  // not moving_ are not propagated: their stage states are held_stages_.
  template <class Visit>
  void walk_interval_stages(int k, bool sensitivities, Visit&& visit);
  void hold_stages(int k);  // every player's stage states over interval k, into held_stages_
  // Hessian of nu' c(t, w_) in the stage-vector columns `columns` (a
  // principal block), by central differences of c's exact Jacobian.
  void stage_row_hessian(const ConstraintFunction& f, double t, const VecRef& nu,
                         const std::vector<int>& columns, MatOut H);

  const Game& game_;
  std::vector<InequalityBlock> blocks_;
  int rows_ = 0;
  std::vector<Rk4Discretization> rk4_;
  std::vector<std::vector<int>> own_stage_;  // each player's stage indices: states, then controls
  std::vector<std::vector<int>> single_knots_;  // block_knots of a block at knot k: {k}
  std::vector<int> every_knot_;                 // of an integral block: 0, ..., K - 1
  // scratch
  GameTrajectory mixed_;  // one player's trajectory with the others' (unilateral readings)
  Eigen::VectorXd w_, g_, c_;
  Eigen::RowVectorXd row_;  // a constraint row through a stage's sensitivity
  Eigen::MatrixXd H_, Jc_;
  std::vector<Eigen::VectorXd> stage_x_;
  std::vector<Eigen::MatrixXd> stage_dx_, stage_du_, A_, B_;
  std::vector<Eigen::VectorXd> knot_x_, knot_u_;   // the interval's start state and held control
  std::vector<Eigen::VectorXd> sub_x_, sub_next_;  // sub-step start and end states
  std::vector<Eigen::MatrixXd> sub_dx_, sub_du_;   // their sensitivities to (x_k, u_k)
  std::vector<Eigen::MatrixXd> dynamics_hessian_;  // per player: weighted_dynamics_hessian's
  // Per player: interval_integral's products, evaluated as the expressions
  // they replace would evaluate them (each product on its own, then summed).
  struct SubStepProducts {
    Eigen::RowVectorXd row_du, stage_du, u_row;  // a row's terms in the controls
    Eigen::MatrixXd A_du, A_dx;                  // the sub-step's chained sensitivities
  };
  std::vector<SubStepProducts> sub_products_;
  std::vector<char> moving_;  // per player: propagated by walk_interval_stages (else held)
  std::vector<std::vector<Eigen::VectorXd>> held_stages_;  // per player, per sub-step stage
  // weighted_block_hessian's buffers (wolf/core/scratch_view.hpp's views)
  struct HessianScratch {
    std::vector<int> columns;
    Eigen::VectorXd row_jacobian, principal, interval_jacobian, interval_value, base_gradient,
        lower_gradient;
    CentralDifferenceWorkspace differences;
  } scratch_;
};

}  // namespace wolf
