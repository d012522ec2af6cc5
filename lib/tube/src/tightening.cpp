#include "wolf/tube/tightening.hpp"

#include <stdexcept>

namespace wolf {

double tightened_constraint(double c, const Eigen::Ref<const Eigen::VectorXd>& gradient,
                            const Eigen::Ref<const Eigen::VectorXd>& gamma, double hessian_bound) {
  if (!(hessian_bound >= 0.0)) throw std::invalid_argument("H_max must be >= 0");
  if (gradient.size() != gamma.size())
    throw std::invalid_argument("gradient and gamma sizes differ");
  if ((gamma.array() < 0.0).any()) throw std::invalid_argument("tube bounds must be >= 0");
  return c + gradient.cwiseAbs().dot(gamma) + 0.5 * hessian_bound * gamma.squaredNorm();
}

}  // namespace wolf
