#include "wolf/falcon/falcon_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace wolf {

const char* to_string(FalconStatus status) {
  switch (status) {
    case FalconStatus::kConverged:
      return "converged";
    case FalconStatus::kMaxIterations:
      return "max_iterations";
    case FalconStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool all_finite(const GameTrajectory& z) {
  for (const auto& X : z.X)
    if (!X.allFinite()) return false;
  for (const auto& U : z.U)
    if (!U.allFinite()) return false;
  return true;
}

}  // namespace

FalconSolver::FalconSolver(const Game& game, const FalconSettings& settings)
    : game_(game),
      settings_(settings),
      evaluator_(game),
      subproblem_(evaluator_),
      ipopt_(settings.ipopt) {
  subproblem_.set_proximal_weight(settings.proximal_weight);
  subproblem_.set_row_curvature(settings.row_curvature);
}

FalconSolver::Merit FalconSolver::merit(const GameTrajectory& candidate,
                                        const GameTrajectory& reference,
                                        const PenaltyState& penalty) {
  double J = 0.0;
  for (int i = 0; i < game_.layout.players(); ++i)
    J += evaluator_.unilateral_cost(i, candidate, reference);
  std::vector<Eigen::MatrixXd> defects;
  Eigen::VectorXd h;
  evaluator_.residuals(candidate, defects, h);
  return {J + penalty_value(penalty.lambda, penalty.mu, penalty.weight, defects, h),
          residual_norm(defects, h)};
}

FalconResult FalconSolver::solve(const GameTrajectory& initial_guess) {
  const auto start = Clock::now();
  const ScvxSettings& s = settings_.scvx;
  FalconResult result;
  PenaltyState& penalty = result.penalty;
  for (int i = 0; i < game_.layout.players(); ++i)
    penalty.lambda.push_back(Eigen::MatrixXd::Zero(game_.layout.n(i), game_.intervals));
  penalty.mu = Eigen::VectorXd::Zero(evaluator_.inequality_rows());
  penalty.weight = s.w_init;
  subproblem_.set_penalty(penalty);
  result.inequality_multipliers = Eigen::VectorXd::Zero(evaluator_.inequality_rows());

  GameTrajectory reference = initial_guess;
  if (!subproblem_.linearize(reference)) {
    result.status = FalconStatus::kFailed;
    result.message = "the initial guess has a non-finite linearisation";
    result.trajectory = reference;
    return result;
  }
  auto reference_merit = [&] {
    return subproblem_.reference_cost_sum() +
           penalty_value(penalty.lambda, penalty.mu, penalty.weight,
                         subproblem_.reference_defects(), subproblem_.reference_inequalities());
  };
  double J_ref = reference_merit();
  double radius = s.r_init;
  DualUpdateSchedule duals;
  result.status = FalconStatus::kMaxIterations;

  for (int it = 1; it <= s.max_iterations; ++it) {
    const auto iteration_start = Clock::now();
    IterationRecord rec;
    rec.iteration = it;
    rec.merit = J_ref;
    rec.trust_radius = radius;
    rec.penalty_weight = penalty.weight;
    subproblem_.set_trust_radius(radius);
    const NlpResult sol = ipopt_.solve(subproblem_);
    rec.ipopt_iterations = sol.iterations;
    rec.ipopt_status = sol.status;
    result.ipopt_iterations += sol.iterations;

    bool accept = false, converged = false;
    GameTrajectory candidate;
    if (!succeeded(sol.status)) {
      rec.event = std::string("subproblem ") + to_string(sol.status) +
                  (sol.message.empty() ? "" : ": " + sol.message);
    } else {
      candidate = subproblem_.trajectory(sol.x);
      const double L = subproblem_.model_value(sol.x);
      const Merit m =
          all_finite(candidate) ? merit(candidate, reference, penalty) : Merit{NAN, NAN};
      const double J_new = m.value;
      rec.actual_reduction = J_ref - J_new;
      rec.predicted_reduction = J_ref - L;
      if (!std::isfinite(J_new)) {
        rec.event = "non-finite merit at the candidate";
      } else {
        rec.ratio = acceptance_ratio(rec.actual_reduction, rec.predicted_reduction, J_ref);
        rec.infeasibility = m.infeasibility;  // from the residuals the merit just used
        // SCvx* stops on the candidate before the ratio test: once the merit
        // no longer changes, the ratio only measures the subproblem's noise.
        converged = std::abs(rec.actual_reduction) <= s.eps_opt && rec.infeasibility <= s.eps_feas;
        accept = converged || rec.ratio >= s.rho0;
      }
    }

    if (accept) {
      if (!subproblem_.linearize(candidate)) {
        accept = false;
        rec.event = "non-finite linearisation at the candidate";
        subproblem_.linearize(reference);
      }
    }
    if (accept) {
      reference = candidate;
      result.inequality_multipliers = subproblem_.inequality_multipliers(sol.lambda);
      if (converged) {
        rec.accepted = true;
        rec.wall_time_s = seconds_since(iteration_start);
        result.log.push_back(rec);
        result.iterations = it;
        result.status = FalconStatus::kConverged;
        break;
      }
      if (duals.due(rec.actual_reduction)) {
        update_multipliers(penalty.lambda, penalty.mu, penalty.weight,
                           subproblem_.reference_defects(), subproblem_.reference_inequalities(),
                           s);
        duals.advance(rec.actual_reduction, s);
      }
      J_ref = reference_merit();
      radius = updated_trust_radius(radius, rec.ratio, s);
    } else {
      // A rejected step (by the ratio or by a failure) shrinks the trust region.
      radius = std::max(radius / s.alpha1, s.r_min);
    }
    rec.accepted = accept;
    rec.wall_time_s = seconds_since(iteration_start);
    result.log.push_back(rec);
    result.iterations = it;
  }
  result.trajectory = reference;
  // The subproblem is linearised at the final reference: reuse its residuals.
  result.final_infeasibility =
      residual_norm(subproblem_.reference_defects(), subproblem_.reference_inequalities());
  result.total_time_s = seconds_since(start);
  const bool none_accepted = std::none_of(result.log.begin(), result.log.end(),
                                          [](const IterationRecord& r) { return r.accepted; });
  if (result.status == FalconStatus::kMaxIterations && none_accepted && !result.log.empty()) {
    result.message = "no step accepted; last: " + result.log.back().event +
                     " (an initial guess outside a hard constraint, e.g. |sigma| <= 1, makes "
                     "every subproblem infeasible)";
  } else if (result.status == FalconStatus::kMaxIterations) {
    result.message = "iteration limit reached (infeasibility " +
                     std::to_string(result.final_infeasibility) + ")";
  }
  return result;
}

}  // namespace wolf
