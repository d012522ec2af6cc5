#include "wolf/falcon/falcon_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

namespace wolf {

const char* to_string(FalconStatus status) {
  switch (status) {
    case FalconStatus::kConverged:
      return "converged";
    case FalconStatus::kMaxIterations:
      return "max_iterations";
    case FalconStatus::kFailed:
      return "failed";
    case FalconStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A subproblem step at this fraction of the trust radius or beyond is
// limited by the trust region (an interior-point solution stays just inside).
constexpr double kTrustRegionBinds = 0.99;
// A game whose multipliers are updated this many times in a row at w_max
// with the infeasibility staying within 1 % (the penalised model stationary,
// or accepted steps that leave chi where it is while the multipliers grow)
// is reported locally infeasible: more weight or multiplier does not move it.
// A chi that still rises or falls is an iteration still under way.
constexpr int kStallsToInfeasible = 3;
constexpr double kStall = 0.99;  // chi not falling by 1 %
constexpr int kStagnation = 10;
// ... while chi is this many times eps_feas: closer, a stall is the
// subproblem's accuracy, not an infeasible game.
constexpr double kInfeasibleAbove = 10.0;
// An interior-point solution's objective is accurate to about this many times
// its tolerance, relative to the objective's size.
constexpr double kSubproblemAccuracy = 10.0;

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
  subproblem_.set_dynamics_curvature(settings.dynamics_curvature);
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
  const double chi = residual_norm(defects, h);
  // Private rows enter the merit as the convexified game poses them: with
  // only their owner moved (as the costs above); chi is the candidate's own.
  evaluator_.unilateral_private_rows(candidate, reference, h);
  return {J + penalty_value(penalty.lambda, penalty.mu, penalty.weight, defects, h), chi};
}

bool FalconSolver::fits(const PenaltyState& penalty) const {
  if (penalty.lambda.size() != static_cast<std::size_t>(game_.layout.players()) ||
      penalty.mu.size() != evaluator_.inequality_rows() || !(penalty.weight > 0.0) ||
      !penalty.mu.allFinite() || (penalty.mu.array() < 0.0).any())
    return false;
  for (int i = 0; i < game_.layout.players(); ++i) {
    const Eigen::MatrixXd& l = penalty.lambda[static_cast<std::size_t>(i)];
    if (l.rows() != game_.layout.n(i) || l.cols() != game_.intervals || !l.allFinite())
      return false;
  }
  return true;
}

FalconResult FalconSolver::solve(const GameTrajectory& initial_guess,
                                 const PenaltyState* initial_penalty, const CarriedPoint* carried) {
  const auto start = Clock::now();
  const ScvxSettings& s = settings_.scvx;
  FalconResult result;
  PenaltyState& penalty = result.penalty;
  if (initial_penalty) {
    if (!fits(*initial_penalty))
      throw std::invalid_argument("an initial penalty state of another game's shape");
    penalty = *initial_penalty;
    penalty.weight = std::min(penalty.weight, s.w_max);
  } else {
    for (int i = 0; i < game_.layout.players(); ++i)
      penalty.lambda.push_back(Eigen::MatrixXd::Zero(game_.layout.n(i), game_.intervals));
    penalty.mu = Eigen::VectorXd::Zero(evaluator_.inequality_rows());
    penalty.weight = s.w_init;
  }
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
  double chi_at_update = std::numeric_limits<double>::infinity();
  // Multiplier updates at w_max since chi last moved by 1 % (from chi_mark).
  int stalls_at_w_max = 0;
  double chi_mark = std::numeric_limits<double>::infinity();
  int accepted_since_update = 0;
  std::vector<Eigen::MatrixXd> virtual_controls;  // a subproblem solution's xi
  result.status = FalconStatus::kMaxIterations;
  NlpResult warm_point;  // the last accepted subproblem solution, when it may seed the next
  bool warm = false;
  if (carried && carried->previous) {
    if (std::optional<NlpResult> point =
            subproblem_.carried_point(*carried->previous, carried->shift, carried->row_source)) {
      warm_point = std::move(*point);
      warm = true;
    }
  }

  for (int it = 1; it <= s.max_iterations; ++it) {
    const auto iteration_start = Clock::now();
    IterationRecord rec;
    auto log_iteration = [&](bool accepted) {
      rec.accepted = accepted;
      rec.wall_time_s = seconds_since(iteration_start);
      result.log.push_back(rec);
      result.iterations = it;
    };
    rec.iteration = it;
    rec.merit = J_ref;
    rec.trust_radius = radius;
    rec.penalty_weight = penalty.weight;
    subproblem_.set_trust_radius(radius);
    const NlpResult sol = ipopt_.solve(subproblem_, warm ? &warm_point : nullptr);
    rec.ipopt_iterations = sol.iterations;
    rec.ipopt_status = sol.status;
    result.ipopt_iterations += sol.iterations;

    bool accept = false, converged = false, stationary = false, keep_reference = false;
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
        // The ratio is noise below eps_opt or the subproblem's own accuracy
        // (its tolerance relative to the merit), whichever is coarser.
        const double noise = std::max(
            s.eps_opt, kSubproblemAccuracy * settings_.ipopt.tol * std::max(1.0, std::abs(J_ref)));
        rec.ratio = acceptance_ratio(rec.actual_reduction, rec.predicted_reduction, noise);
        rec.infeasibility = m.infeasibility;  // from the residuals the merit just used
        rec.trust_region_usage = subproblem_.trust_region_usage(sol.x);
        // The model, minimised inside a trust region that does not bind,
        // predicts no reduction beyond eps_opt: the reference is stationary
        // for the penalised game (SCvx* stops on the candidate before the
        // ratio test: the ratio then measures only the subproblem's noise).
        stationary =
            rec.predicted_reduction <= s.eps_opt && rec.trust_region_usage < kTrustRegionBinds;
        // Converged on the candidate, or on the reference when the
        // candidate's feasibility is only the subproblem's accuracy worse.
        const bool candidate_feasible = rec.infeasibility <= s.eps_feas;
        converged = stationary &&
                    (candidate_feasible || subproblem_.reference_infeasibility() <= s.eps_feas);
        keep_reference = converged && !candidate_feasible;
        accept = !keep_reference && (converged || rec.ratio >= s.rho0);
      }
    }

    if (accept) {
      if (!subproblem_.linearize(candidate)) {
        accept = converged = false;
        stationary = false;
        rec.event = "non-finite linearisation at the candidate";
        subproblem_.linearize(reference);
      }
    }
    if (accept) reference = candidate;
    if (accept || keep_reference) {
      result.inequality_multipliers = subproblem_.inequality_multipliers(sol.lambda);
      result.last_subproblem = sol;
      if (converged) {
        log_iteration(accept);
        result.status = FalconStatus::kConverged;
        break;
      }
    }
    // Stationary but infeasible: the penalty is too weak for this point (the
    // augmented Lagrangian's inner problem is solved), so the multipliers are
    // updated now, whatever the schedule. So they are when kStagnation
    // accepted steps since the last update left chi within 1 % (the inner
    // loop creeps without making the point feasible: a trust region pinned
    // at a mid ratio). Otherwise, on an accepted step with |dJ| < delta, as
    // SCvx* does.
    if (accept) ++accepted_since_update;
    const double chi_now = subproblem_.reference_infeasibility();
    const bool stagnant = accepted_since_update >= kStagnation && chi_now > s.eps_feas &&
                          chi_now > kStall * chi_at_update;
    const bool update_duals = stationary || stagnant || (accept && duals.due(rec.actual_reduction));
    if (update_duals) {
      const double chi = chi_now;
      const bool progress = chi <= s.feasibility_progress * chi_at_update;
      if (penalty.weight < s.w_max || chi <= kInfeasibleAbove * s.eps_feas ||
          std::abs(chi - chi_mark) > (1.0 - kStall) * chi_mark) {
        stalls_at_w_max = 0;
        chi_mark = chi;
      } else {
        ++stalls_at_w_max;
      }
      accepted_since_update = 0;
      if (s.multiplier_update == MultiplierUpdate::kSubproblem && succeeded(sol.status)) {
        // This iteration's subproblem: solved at the reference (a rejected or
        // stationary step) or at the one just left (an accepted step). After
        // a failed subproblem the residual update stands in.
        subproblem_.virtual_controls(sol.x, virtual_controls);
        adopt_subproblem_multipliers(penalty.lambda, penalty.mu, penalty.weight, virtual_controls,
                                     subproblem_.inequality_multipliers(sol.lambda), s, !progress);
      } else {
        update_multipliers(penalty.lambda, penalty.mu, penalty.weight,
                           subproblem_.reference_defects(), subproblem_.reference_inequalities(), s,
                           !progress);
      }
      chi_at_update = chi;
      if (accept) duals.advance(rec.actual_reduction, s);
    }
    if (accept || update_duals) J_ref = reference_merit();
    if (accept) {
      radius = updated_trust_radius(radius, rec.ratio, s);
    } else if (!stationary) {
      // A rejected step (by the ratio or by a failure) shrinks the trust region.
      radius = std::max(radius / s.alpha1, s.r_min);
      // A rejected solution that the shrunk region still holds inside would
      // come back unchanged from the same program (same reference and
      // multipliers, a convex problem on a smaller set containing its
      // solution): shrink on until the region cuts it, with no solve between.
      if (succeeded(sol.status) && !update_duals) {
        while (radius > s.r_min) {
          subproblem_.set_trust_radius(radius);
          if (subproblem_.trust_region_usage(sol.x) >= kTrustRegionBinds) break;
          radius = std::max(radius / s.alpha1, s.r_min);
        }
      }
    }
    // After an accepted step the next subproblem is the same program
    // relinearised at that point (with the multipliers perhaps moved): its
    // solution seeds it. A rejected step shrank the trust region around the
    // old reference, which that solution may lie outside of: cold.
    warm = settings_.warm_start && accept;
    if (warm) warm_point = sol;
    log_iteration(accept);
    if (stalls_at_w_max >= kStallsToInfeasible) {
      result.status = FalconStatus::kInfeasible;
      break;
    }
  }
  result.trajectory = reference;
  result.final_infeasibility = evaluator_.infeasibility(reference);
  result.total_time_s = seconds_since(start);
  const bool none_accepted = std::none_of(result.log.begin(), result.log.end(),
                                          [](const IterationRecord& r) { return r.accepted; });
  if (result.status == FalconStatus::kMaxIterations && none_accepted && !result.log.empty()) {
    result.message = "no step accepted; last: " + result.log.back().event +
                     " (an initial guess outside a hard constraint, e.g. |sigma| <= 1, makes "
                     "every subproblem infeasible)";
  } else if (result.status == FalconStatus::kInfeasible) {
    char chi[32];
    std::snprintf(chi, sizeof chi, "%.3g", result.final_infeasibility);
    const std::string worst = evaluator_.largest_residual(reference);
    result.message =
        std::string("locally infeasible: the infeasibility stopped falling at w_max, at ") + chi +
        (worst.empty() ? "" : "; largest: " + worst);
  } else if (result.status == FalconStatus::kMaxIterations) {
    char chi[32];
    std::snprintf(chi, sizeof chi, "%.3g", result.final_infeasibility);
    const std::string worst = evaluator_.largest_residual(reference);
    result.message = std::string("iteration limit reached (infeasibility ") + chi +
                     (worst.empty() ? "" : "; largest: " + worst) + ")";
  }
  return result;
}

}  // namespace wolf
