#include "wolf/falcon/scvx.hpp"

#include <algorithm>
#include <cmath>

namespace wolf {

double acceptance_ratio(double actual_reduction, double predicted_reduction, double noise) {
  // A prediction within the noise (below it, or negative: the convex
  // subproblem, started at the reference, returned no better a point within
  // its accuracy) carries no information: the step is judged by whether the
  // merit rose beyond the noise.
  if (predicted_reduction <= noise)
    return actual_reduction >= -noise ? 1.0 : actual_reduction / noise;
  return actual_reduction / predicted_reduction;
}

double updated_trust_radius(double radius, double rho, const ScvxSettings& s) {
  if (rho < s.rho1) return std::max(radius / s.alpha1, s.r_min);
  if (rho >= s.rho2) return std::min(s.alpha2 * radius, s.r_max);
  return radius;
}

void update_multipliers(std::vector<Eigen::MatrixXd>& lambda, Eigen::VectorXd& mu, double& w,
                        const std::vector<Eigen::MatrixXd>& defects,
                        const Eigen::VectorXd& inequalities, const ScvxSettings& s,
                        bool grow_weight) {
  for (std::size_t i = 0; i < lambda.size(); ++i) lambda[i] += w * defects[i];
  mu = (mu + w * inequalities).cwiseMax(0.0);
  if (grow_weight) w = std::min(s.beta * w, s.w_max);
}

void adopt_subproblem_multipliers(std::vector<Eigen::MatrixXd>& lambda, Eigen::VectorXd& mu,
                                  double& w, const std::vector<Eigen::MatrixXd>& xi,
                                  const Eigen::Ref<const Eigen::VectorXd>& nu,
                                  const ScvxSettings& s, bool grow_weight) {
  for (std::size_t i = 0; i < lambda.size(); ++i) lambda[i] += w * xi[i];
  mu = nu.cwiseMax(0.0);
  if (grow_weight) w = std::min(s.beta * w, s.w_max);
}

double residual_norm(const std::vector<Eigen::MatrixXd>& defects,
                     const Eigen::VectorXd& inequalities) {
  double sum = inequalities.cwiseMax(0.0).squaredNorm();
  for (const auto& g : defects) sum += g.squaredNorm();
  return std::sqrt(sum);
}

double penalty_value(const std::vector<Eigen::MatrixXd>& lambda, const Eigen::VectorXd& mu,
                     double w, const std::vector<Eigen::MatrixXd>& defects,
                     const Eigen::VectorXd& inequalities) {
  double P = 0.0;
  for (std::size_t i = 0; i < lambda.size(); ++i)
    P += (lambda[i].array() * defects[i].array()).sum() + 0.5 * w * defects[i].squaredNorm();
  const Eigen::VectorXd h_plus = inequalities.cwiseMax(0.0);
  return P + mu.dot(h_plus) + 0.5 * w * h_plus.squaredNorm();
}

}  // namespace wolf
