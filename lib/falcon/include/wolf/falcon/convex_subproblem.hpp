#pragma once
// One FALCON iteration's joint convex program (an SOCP-like QCQP) over all
// players, posed as a SparseNlp with a fixed sparsity pattern:
//
//   min  sum_i Jhat_i(own variables)                       (potential)
//        + lambda' xi + (w/2)|xi|^2 + mu' zeta + (w/2)|zeta|^2  (AL penalty)
//   s.t. x_{k+1} = F + A (x_k - xbar_k) + B (u_k - ubar_k) + xi_k   (dynamics)
//        cbar + J (w_k - wbar_k) + R(u) <= zeta, zeta >= 0  (nonconvex rows)
//        (a private row of player i: J in player i's variables only, the
//         others held at the reference; R the remainder over its
//         linearisation of each term convex in the controls that the game
//         declares, Constraint::convex_terms, which is kept exact)
//        |u_block| <= max, |x_block| <= max                (kept hard)
//        box bounds, |x - xbar|_j <= r scale_j (trust region on states)
//
// Jhat_i is player i's cost expanded to second order in its own variables
// with the others held at the reference; its own-block Hessian at each knot
// is made PSD by adding max(-lambda_min, 0) I, plus the convex part of the
// penalised rows' curvature (add_row_curvature). The unique minimiser is the
// variational equilibrium of the convexified sub-game: one multiplier per
// shared row for all players; a private row of player i is linearised in
// player i's variables only and its curvature enters player i's block only,
// so its multiplier appears in player i's stationarity alone (the generalized
// Nash KKT conditions at a fixed point, as the Nash certificate poses them).
//
// Variables: per player i and knot k < K the block [x_ik, u_ik, xi_ik], then
// x_iK; after all players, one slack zeta per inequality row.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <optional>
#include <tuple>
#include <vector>

#include "wolf/falcon/game_evaluator.hpp"
#include "wolf/nlp/ipopt_solver.hpp"
#include "wolf/nlp/sparse_nlp.hpp"

namespace wolf {

// Values of the augmented-Lagrangian weights of one iteration.
struct PenaltyState {
  std::vector<Eigen::MatrixXd> lambda;  // per player: n_i x K, dynamics multipliers
  Eigen::VectorXd mu;                   // per inequality row, >= 0
  double weight = 100.0;                // w
};

class ConvexSubproblem final : public SparseNlp {
 public:
  explicit ConvexSubproblem(GameEvaluator& evaluator);

  // Linearises the game at `reference` (dynamics, own-block cost models,
  // inequality rows). Returns false when a value or derivative is not finite.
  bool linearize(const GameTrajectory& reference);
  void set_penalty(const PenaltyState& penalty) { penalty_ = &penalty; }
  void set_trust_radius(double r) { radius_ = r; }
  // Weight of the proximal term added to every own-block Hessian (>= 0).
  void set_proximal_weight(double w) { proximal_weight_ = w; }
  // Whether linearize adds the penalised rows' convex curvature to the
  // own-block Hessians (add_row_curvature).
  void set_row_curvature(bool on) { row_curvature_ = on; }
  // The multiplier-weighted curvature of the dynamics in the same blocks
  // (add_dynamics_curvature).
  void set_dynamics_curvature(bool on) { dynamics_curvature_ = on; }

  // Pieces of the SCvx* merit at the reference (available after linearize).
  double reference_cost_sum() const { return cost_sum_; }
  const std::vector<Eigen::MatrixXd>& reference_defects() const { return defects_; }
  const Eigen::VectorXd& reference_inequalities() const { return cbar_; }
  double reference_infeasibility() const;  // chi at the reference

  // Reading a solution vector.
  GameTrajectory trajectory(const Eigen::VectorXd& z) const;
  Eigen::VectorXd slacks(const Eigen::VectorXd& z) const;  // zeta
  // The virtual controls xi of z, per player n_i x K (resized when needed).
  void virtual_controls(const Eigen::VectorXd& z, std::vector<Eigen::MatrixXd>& xi) const;
  // Model value L(z) = sum_i Jhat_i + P(xi, zeta).
  double model_value(const Eigen::VectorXd& z) const;
  // Largest |z_j - zbar_j| / (r scale_j) over the states and controls whose
  // trust bound is tighter than their box: 1 where the trust region binds.
  double trust_region_usage(const Eigen::VectorXd& z) const;
  // Multipliers of the inequality rows in a solver's multiplier vector (a
  // view into it).
  Eigen::VectorBlock<const Eigen::VectorXd> inequality_multipliers(
      const Eigen::VectorXd& lambda) const;
  // A starting point for this subproblem (after linearize) from `previous`,
  // a solution of the same game's subproblem posed `shift` knots earlier (a
  // receding-horizon step's last one): the multipliers of every per-knot
  // bound and row (states, controls, virtual controls; dynamics and norm
  // rows) moved back by `shift` knots, zero on the knots it did not plan;
  // an inequality row's and its slack's from row `row_source[r]` of
  // `previous` (-1: zero); the primal point this subproblem's own initial
  // point (its reference). nullopt when `previous` has another size.
  std::optional<NlpResult> carried_point(const NlpResult& previous, int shift,
                                         const std::vector<int>& row_source) const;

  // SparseNlp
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
  struct ConvexRow {
    int player, knot, offset, size;  // offset within the knot's [x, u] block
    double max;
  };
  int x_var(int i, int k) const { return player_offset_[i] + k * stride_[i]; }
  int u_var(int i, int k) const { return x_var(i, k) + layout_.n(i); }
  int xi_var(int i, int k) const { return u_var(i, k) + layout_.m(i); }
  int zeta_var(int row) const { return zeta_offset_ + row; }
  double model_increment(const Vec& z) const;  // L(z) - sum_i J_i(reference)
  void constraint_values(const Vec& z, VecOut g) const;
  void trust_box(const Vec& center, const Vec& scale, const Vec& lower, const Vec& upper, VecOut lo,
                 VecOut hi) const;
  // [x_ik; u_ik] of z minus the reference (x_iK alone at k = K), a view of
  // scratch_.d.
  Eigen::Map<Eigen::VectorXd> step(const Vec& z, int i, int k) const;
  int block_size(int i, int k) const { return k < K_ ? layout_.n(i) + layout_.m(i) : layout_.n(i); }
  // Whether inequality block b is linearised in player p's variables (every
  // player for a shared constraint, the owner only for a private one).
  bool linearised_in(std::size_t b, int p) const { return block_players_[b][p]; }
  void add_row_curvature();
  void make_psd(Eigen::MatrixXd& H) const;
  void add_psd_part(const Eigen::Ref<const Eigen::MatrixXd>& H, MatOut sum) const;
  void add_dynamics_curvature(int player, int knot);
  // Emits every Jacobian entry (row, col, value) in the pattern's order.
  template <class Emit>
  void walk_jacobian(const Vec* x, Emit&& emit) const;
  template <class Emit>
  void walk_hessian(const Vec* x, double obj_factor, const Vec* lambda, Emit&& emit) const;
  // An integral row's term convex in one player's controls at one knot
  // (Constraint::convex_terms), kept exact: the row adds weight times
  // phi(u) - phi(ubar) - grad phi(ubar)' (u - ubar), phi(u) = sqrt(|s u|^2 +
  // eps^2) - eps of the player's controls [offset, offset + size).
  struct ExactTerm {
    int row, player, knot, offset, size;
    double scale, eps, weight;  // weight: the constraint's times dt
  };
  // An exact term at the reference: abar = s ubar, phi(abar) and abar / Sbar
  // (phi's gradient in a), set by linearize.
  struct ExactReference {
    Eigen::VectorXd a, gradient;
    double value = 0.0;
  };
  const Eigen::VectorXd& scaled_controls(const Vec& z,
                                         const ExactTerm& t) const;  // s u, in scratch_.a
  void build_exact_terms();

  GameEvaluator& evaluator_;
  const Game& game_;
  const JointLayout& layout_;
  int K_;
  std::vector<int> player_offset_, stride_, dyn_row_offset_;
  int zeta_offset_ = 0, ineq_row_offset_ = 0, convex_row_offset_ = 0;
  int variables_ = 0, constraints_ = 0;
  std::vector<ConvexRow> convex_rows_;
  std::vector<std::vector<std::vector<int>>> convex_rows_at_;  // [player][knot] -> rows
  std::vector<std::vector<bool>> block_players_;               // [block][player]
  SparsityPattern jacobian_pattern_, hessian_pattern_;
  std::vector<ExactTerm> exact_terms_;
  std::vector<std::vector<int>> exact_terms_of_row_;           // [row] -> terms, by knot, player
  std::vector<std::vector<std::vector<int>>> exact_terms_at_;  // [player][knot] -> terms
  std::vector<ExactReference> exact_reference_;                // per exact term

  // Linearisation at the reference.
  GameTrajectory reference_;
  std::vector<std::vector<Eigen::MatrixXd>> A_, B_, H_;  // [player][k]
  std::vector<std::vector<Eigen::VectorXd>> rhs_, grad_;
  std::vector<Eigen::MatrixXd> defects_;
  std::vector<Eigen::MatrixXd> Jc_;  // per inequality block: dim x nw
  Eigen::VectorXd cbar_;
  Eigen::VectorXd row_upper_;  // J wbar - cbar: the linearised rows' upper bounds
  double cost_sum_ = 0.0;
  const PenaltyState* penalty_ = nullptr;
  double radius_ = 0.1;
  double proximal_weight_ = 0.0;
  bool row_curvature_ = true;
  bool dynamics_curvature_ = false;
  // The vectors and matrices of linearize and of the callbacks Ipopt makes at
  // every iteration of every subproblem, sized at their first use (or grown
  // to the largest shape asked of them): they allocate nothing after that.
  struct Scratch {
    Eigen::VectorXd a, du, unit;  // an exact term's s u, a row's du, a / S
    Eigen::MatrixXd exact;        // an exact term's Hessian
    // make_psd's and add_psd_part's for blocks of at most kSmallBlock rows
    // (convex_subproblem.cpp).
    static constexpr int kSmallBlock = 64;
    using Small =
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kSmallBlock, kSmallBlock>;
    Small small;
    Eigen::SelfAdjointEigenSolver<Small> eigen{kSmallBlock};
    // Buffers of views whose shapes change between calls (wolf/core/scratch_view.hpp).
    // d, Hd: a block's step and H times it; M: a Hessian block.
    Eigen::VectorXd Ax, Bu, eigenvectors, scaled, part, nu, Jw, row_hessian, own_block, d, Hd, M;
    Eigen::VectorXd w_stage;  // linearize's
    // add_row_curvature's: the players a row is linearised in, their blocks
    std::vector<int> players;
    std::vector<std::tuple<int, Eigen::Index, Eigen::Index>> own_blocks;  // player, first, size
  };
  mutable Scratch scratch_;
};

}  // namespace wolf
