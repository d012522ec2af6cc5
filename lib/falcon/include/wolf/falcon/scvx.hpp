#pragma once
// SCvx* (Oguri 2023) step logic used by FALCON: acceptance ratio, trust-region
// update, and the augmented-Lagrangian multiplier and weight schedule.
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace wolf {

// How the augmented Lagrangian's multipliers are updated.
//  kResidual: SCvx*'s first-order update with the nonlinear residuals at the
//    reference, lambda += w g(zbar), mu = max(0, mu + w h(zbar)).
//  kSubproblem: the convex subproblem's own multiplier estimates (SQP's):
//    lambda + w xi* (the multipliers of the linearised dynamics rows, by the
//    subproblem's stationarity in xi) and the linearised rows' multipliers
//    nu* >= 0. The two differ by w times the linearisation error of the
//    residuals, O(w |step|^2); at a fixed point (zero step) they coincide, so
//    the equilibrium does not move (docs/method.md, "The multiplier update").
enum class MultiplierUpdate { kResidual, kSubproblem };

struct ScvxSettings {
  double rho0 = 0.0;    // accept when rho >= rho0
  double rho1 = 0.25;   // shrink when rho < rho1
  double rho2 = 0.7;    // grow when rho >= rho2
  double alpha1 = 2.0;  // shrink factor
  double alpha2 = 3.0;  // growth factor
  double beta = 2.0;    // weight growth factor
  double gamma = 0.9;   // decrease of the multiplier-update threshold delta
  double w_init = 100.0;
  // SCvx*'s cap. Near convergence with w ~ 1e6 the predicted reduction falls
  // to the subproblem's interior-point accuracy (~ rows x barrier parameter,
  // about 1e-7 on the shipped scenarios), so eps_opt must stay above that floor.
  double w_max = 1e8;
  double r_init = 0.1;
  double r_min = 1e-8;
  double r_max = 10.0;
  // Stop on a candidate with chi <= eps_feas whose convex model, minimised
  // with the trust region not binding, predicts a merit reduction of at most
  // eps_opt: the reference is then stationary for the model (a first-order
  // stationarity measure of the penalised game, not a step made small by a
  // collapsed trust region).
  // An equilibrium's Nash gap is about |multiplier| x chi: tighten eps_feas
  // for certified gaps far below the costs' scale (configs/ground_truth.yaml).
  double eps_opt = 1e-5;
  double eps_feas = 1e-5;
  // The penalty weight grows on a multiplier update only while the
  // infeasibility chi did not fall below feasibility_progress times its
  // value at the previous update (0: on every update, SCvx*'s schedule; 0.75
  // is FALCON's). On strongly coupled games growing it while the
  // multipliers converge makes (w/2)|g|^2 of second-order defects dominate
  // the merit and the trust region collapse (configs/space_games.yaml).
  double feasibility_progress = 0.0;
  MultiplierUpdate multiplier_update = MultiplierUpdate::kResidual;
  int max_iterations = 100;
};

// rho = dJ / dL. A predicted reduction at or below `noise` (eps_opt) carries
// no information: rho = 1 unless the merit rose by more than the noise (then
// dJ / noise < -1, a rejection).
double acceptance_ratio(double actual_reduction, double predicted_reduction, double noise);

// r / alpha1 (not below r_min) when rho < rho1; alpha2 r (not above r_max) when rho >= rho2.
double updated_trust_radius(double radius, double rho, const ScvxSettings& s);

// The multiplier-update threshold delta: multipliers and weight are updated on
// an accepted step with |dJ| < delta; delta is then set to |dJ| the first time
// and multiplied by gamma afterwards.
class DualUpdateSchedule {
 public:
  bool due(double actual_reduction) const { return std::abs(actual_reduction) < delta_; }
  void advance(double actual_reduction, const ScvxSettings& s) {
    delta_ = first_ ? std::abs(actual_reduction) : s.gamma * delta_;
    first_ = false;
  }
  double delta() const { return delta_; }

 private:
  double delta_ = std::numeric_limits<double>::infinity();
  bool first_ = true;
};

// lambda += w g; mu = max(0, mu + w h); then, when grow_weight,
// w = min(beta w, w_max).
void update_multipliers(std::vector<Eigen::MatrixXd>& lambda, Eigen::VectorXd& mu, double& w,
                        const std::vector<Eigen::MatrixXd>& defects,
                        const Eigen::VectorXd& inequalities, const ScvxSettings& s,
                        bool grow_weight = true);

// The kSubproblem update: lambda += w xi (xi the subproblem solution's
// virtual controls), mu = max(0, nu) (nu its rows' multipliers); then the
// weight as update_multipliers.
void adopt_subproblem_multipliers(std::vector<Eigen::MatrixXd>& lambda, Eigen::VectorXd& mu,
                                  double& w, const std::vector<Eigen::MatrixXd>& xi,
                                  const Eigen::Ref<const Eigen::VectorXd>& nu,
                                  const ScvxSettings& s, bool grow_weight = true);

// chi = |[g; h+]|_2 over all dynamics defects and inequality rows.
double residual_norm(const std::vector<Eigen::MatrixXd>& defects,
                     const Eigen::VectorXd& inequalities);

// P(g, h) = lambda'g + (w/2)|g|^2 + mu'h+ + (w/2)|h+|^2.
double penalty_value(const std::vector<Eigen::MatrixXd>& lambda, const Eigen::VectorXd& mu,
                     double w, const std::vector<Eigen::MatrixXd>& defects,
                     const Eigen::VectorXd& inequalities);

}  // namespace wolf
