#pragma once
// FALCON: open-loop generalized Nash equilibria by sequential convexification
// (the paper's Algorithm 1) with SCvx*-style trust region and augmented
// Lagrangian. Each iteration solves one joint convex program over all players
// (ConvexSubproblem) with Ipopt.
//
// Merit (SCvx* J, adapted to a game): sum_i J_i(z_i, zbar_-i) + P(g(z), h(z)),
// i.e. each player's cost when only that player moves, plus the penalty of the
// nonlinear dynamics defects g and inequality rows h (a private row of player
// i, too, read with only player i moved). The model L is the same with the
// convexified costs and the linearised defects (xi, zeta).
//
// Failures (an Ipopt failure, a non-finite linearisation) never abort: the
// step is rejected, the trust region shrinks, the event is logged.
#include <string>
#include <vector>

#include "wolf/falcon/convex_subproblem.hpp"
#include "wolf/falcon/scvx.hpp"
#include "wolf/game/game.hpp"
#include "wolf/nlp/ipopt_solver.hpp"

namespace wolf {

// Ipopt on the convex subproblems: the sparse LDL' (their W + Sigma is
// positive semidefinite).
inline IpoptOptions convex_subproblem_ipopt() {
  IpoptOptions o;
  o.linear_solver = LinearSolver::kLdl;
  return o;
}

struct FalconSettings {
  ScvxSettings scvx;
  IpoptOptions ipopt = convex_subproblem_ipopt();
  double proximal_weight = 0.0;     // see ConvexSubproblem::set_proximal_weight
  bool row_curvature = true;        // see ConvexSubproblem::set_row_curvature
  bool dynamics_curvature = false;  // see ConvexSubproblem::set_dynamics_curvature
  // Start each convex subproblem after an accepted step from the previous
  // one's primal-dual solution (cold after a rejected step or a failed
  // subproblem).
  bool warm_start = false;
};

struct IterationRecord {
  int iteration = 0;
  double merit = 0.0;                // J at the reference
  double actual_reduction = 0.0;     // dJ
  double predicted_reduction = 0.0;  // dL
  double ratio = 0.0;                // rho
  double trust_radius = 0.0;         // r used in this iteration
  double infeasibility = 0.0;        // chi of the candidate
  double trust_region_usage = 0.0;   // ConvexSubproblem::trust_region_usage of the candidate
  bool accepted = false;
  double penalty_weight = 0.0;  // w used in this iteration
  int ipopt_iterations = 0;
  NlpStatus ipopt_status = NlpStatus::kInternalError;
  double wall_time_s = 0.0;
  std::string event;  // why a step was rejected, if not by the ratio
};

// kInfeasible: the penalised model stayed stationary at w_max without the
// infeasibility falling (e.g. a budget below what any plan can keep).
enum class FalconStatus { kConverged, kMaxIterations, kFailed, kInfeasible };
const char* to_string(FalconStatus status);

struct FalconResult {
  FalconStatus status = FalconStatus::kFailed;
  std::string message;
  GameTrajectory trajectory;
  int iterations = 0;
  int ipopt_iterations = 0;
  double total_time_s = 0.0;
  double final_infeasibility = 0.0;
  std::vector<IterationRecord> log;
  // Multipliers of the inequality rows from the last accepted subproblem
  // (>= 0), in GameEvaluator::blocks() row order: one vector for all players.
  Eigen::VectorXd inequality_multipliers;
  PenaltyState penalty;
  // The last accepted (or, at convergence, the final) subproblem's
  // primal-dual solution; empty when none was.
  NlpResult last_subproblem;
};

// A solution of this game's subproblem posed `shift` knots earlier (a
// receding-horizon step's last one), to start the first subproblem from
// (ConvexSubproblem::carried_point; `row_source`: the earlier inequality row
// of each row, -1 for none).
struct CarriedPoint {
  const NlpResult* previous = nullptr;
  int shift = 0;
  std::vector<int> row_source;
};

class FalconSolver {
 public:
  // Throws std::invalid_argument on invalid Ipopt options.
  FalconSolver(const Game& game, const FalconSettings& settings);

  // `initial_penalty`: the augmented Lagrangian's multipliers and weight to
  // start from (e.g. a previous receding-horizon step's, shifted), instead of
  // zero multipliers at w_init; throws std::invalid_argument when it does not
  // fit the game (see fits). `carried`: the first subproblem starts from that
  // point when it fits this game's subproblem (cold otherwise).
  FalconResult solve(const GameTrajectory& initial_guess,
                     const PenaltyState* initial_penalty = nullptr,
                     const CarriedPoint* carried = nullptr);
  // The shapes of this game's multipliers (n_i x K per player, one per
  // inequality row, >= 0 and finite) and a positive weight.
  bool fits(const PenaltyState& penalty) const;
  const GameEvaluator& evaluator() const { return evaluator_; }

 private:
  struct Merit {
    double value;          // J(candidate)
    double infeasibility;  // chi of the same residuals
  };
  Merit merit(const GameTrajectory& candidate, const GameTrajectory& reference,
              const PenaltyState& penalty);

  const Game& game_;
  FalconSettings settings_;
  GameEvaluator evaluator_;
  ConvexSubproblem subproblem_;
  IpoptSolver ipopt_;
};

}  // namespace wolf
