#pragma once
// Robust constraint tightening (the paper's theorem in "Constraint
// Tightening"): with every agent's deviation from its nominal trajectory in
// the box |psi~_j| <= gamma_j (gamma from the tubes, tube_model.hpp) and a
// bound H_max on the spectral norm of C's Hessian over that region,
//   C(psi*) + |grad C(psi*)|' gamma + (H_max / 2) |gamma|^2 <= 0
// guarantees C(psi* + psi~) <= 0 for every deviation in the box (Taylor with
// a second-order remainder, then the box suprema |g|'gamma and |gamma|^2).
#include <Eigen/Core>

namespace wolf {

// The tightened value: the left-hand side above (gradient and gamma stacked
// over all agents). Throws std::invalid_argument unless H_max >= 0 and gamma >= 0.
double tightened_constraint(double c, const Eigen::Ref<const Eigen::VectorXd>& gradient,
                            const Eigen::Ref<const Eigen::VectorXd>& gamma, double hessian_bound);

}  // namespace wolf
