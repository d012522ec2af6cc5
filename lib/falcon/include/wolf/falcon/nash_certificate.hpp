#pragma once
// Nash certificate: with the other players held at a candidate equilibrium,
// each player's own nonlinear optimal control problem (its cost, the RK4
// dynamics, its private constraints, the shared constraints, its convex
// bounds) is solved directly with Ipopt from the equilibrium. The improvement
// a player finds alone is its Nash gap.
#include <string>
#include <vector>

#include "wolf/falcon/game_evaluator.hpp"
#include "wolf/nlp/ipopt_solver.hpp"
#include "wolf/nlp/sparse_nlp.hpp"

namespace wolf {

// Player i's optimal control problem with the others fixed; variables per
// knot k < K: [x_k, u_k], then x_K. Every term couples only the variables of
// one knot (x_{k+1} enters the dynamics linearly), so the Hessian of the
// Lagrangian is block diagonal; it is formed by central differences of the
// exact Lagrangian gradient, perturbing the same component of every block at
// once (2 (n + m) gradient evaluations).
class PlayerProblem final : public SparseNlp {
 public:
  PlayerProblem(GameEvaluator& evaluator, int player, const GameTrajectory& fixed);

  GameTrajectory trajectory(const Eigen::VectorXd& z) const;

  int variable_count() const override { return variables_; }
  int constraint_count() const override { return constraints_; }
  void bounds(VecOut x_lower, VecOut x_upper, VecOut g_lower, VecOut g_upper) const override;
  void initial_point(VecOut x) const override;
  double objective(const Vec& x) override;
  void gradient(const Vec& x, VecOut grad) override;
  void constraints(const Vec& x, VecOut g) override;
  const SparsityPattern& jacobian_pattern() const override { return jacobian_pattern_; }
  void jacobian_values(const Vec& x, double* values) override;
  const SparsityPattern& hessian_pattern() const override { return hessian_pattern_; }
  void hessian_values(const Vec& x, double obj_factor, const Vec& lambda, double* values) override;

 private:
  struct NormRow {
    int knot, offset, size;  // offset within the knot's [x, u] block
    double max;
  };
  int x_var(int k) const { return k * (n_ + m_); }
  int u_var(int k) const { return x_var(k) + n_; }
  const GameTrajectory& at(const Vec& z);  // the mixed trajectory for z
  template <class Emit>
  void walk_jacobian(const Vec* z, Emit&& emit);
  void lagrangian_gradient(const Vec& z, double obj_factor, const Vec& lambda, VecOut out);
  int block_size(int k) const { return k < K_ ? n_ + m_ : n_; }

  GameEvaluator& evaluator_;
  const Game& game_;
  int player_, n_, m_, K_;
  GameTrajectory mixed_;
  std::vector<InequalityBlock> blocks_;  // those involving the player
  std::vector<NormRow> norm_rows_;
  int variables_ = 0, constraints_ = 0, ineq_rows_ = 0;
  SparsityPattern jacobian_pattern_, hessian_pattern_;
};

struct NashGap {
  std::string player;
  double equilibrium_cost = 0.0;
  double best_response_cost = 0.0;
  double gap = 0.0;           // equilibrium_cost - best_response_cost
  double relative_gap = 0.0;  // gap / max(|equilibrium_cost|, 1e-12)
  double best_response_infeasibility = 0.0;
  NlpStatus status = NlpStatus::kInternalError;
  std::string message;  // Ipopt's, when the best response failed
  int iterations = 0;
  // The equilibrium with this player at its best response; empty when Ipopt
  // returned no point.
  GameTrajectory best_response;
};

std::vector<NashGap> nash_certificate(GameEvaluator& evaluator, const GameTrajectory& equilibrium,
                                      const IpoptOptions& options);

}  // namespace wolf
