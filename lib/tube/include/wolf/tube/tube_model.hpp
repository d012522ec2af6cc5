#pragma once
// Dynamic tubes as planning states (the paper's "Dynamic Tube Model Predictive
// Control", after Lopez, Slotine & How 2019).
//
// An agent's state is split into sliding pairs (p_j, v_j): a position-like
// component and its velocity-like partner whose rate the control drives
// (spacecraft: r_DC_H with v_DC_H, sigma_BN with omega_BN_B). Per pair the
// sliding variable is s_j = v~_j + lambda_j p~_j and the boundary layer
// |s_j| <= Phi_j. The planning model appends, to the agent's own model,
//   Phi_j' = -alpha Phi_j + Delta_j + D_j + eta_j,   alpha' = v,
// with the cutoff frequency alpha in [alpha_min, alpha_max] and |v| <= v_max
// (v is an extra control).
//
// Error bounds inside the layer (TubeBounds), with alpha <= lambda_j:
//   |p~_j| <= Phi_j / lambda_j <= Phi_j / alpha   (the paper's gamma = Phi / alpha),
//   |v~_j| <= |s_j| + lambda_j |p~_j| <= 2 Phi_j,
// and the ancillary controller's correction of the control (sliding_mode.hpp)
//   |du| <= |B_a^-1| c,  c = alpha Phi + lambda o (|P_p| g_p + |P_v| g_v) + |A_p| g_p + |A_v| g_v,
// where g_p, g_v are the position and velocity bounds and P_*, A_* the
// pair-rate and free-acceleration Jacobians (blocks of df/dx at u = 0).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "wolf/dynamics/model.hpp"

namespace wolf {

struct SlidingPairs {
  std::vector<int> position;  // state index of p_j
  std::vector<int> velocity;  // state index of v_j
  Eigen::VectorXd lambda;     // sliding slope per pair [1/s], > 0
  int size() const { return static_cast<int>(position.size()); }
};

// Sliding pairs of the spacecraft state (translation, then attitude).
SlidingPairs spacecraft_pairs(double lambda_translation, double lambda_rotation);

struct TubeParameters {
  Eigen::VectorXd disturbance_bound;  // D_j, in units of v_j' (per pair)
  Eigen::VectorXd model_error_bound;  // Delta_j, constant bound of the model error in v_j'
  Eigen::VectorXd eta;                // eta_j >= 0: the layer's attraction margin
  double alpha_min = 0.0, alpha_max = 0.0;
  double v_max = 0.0;  // |alpha'| bound [1/s^2]
};

// The agent's model with [Phi; alpha] appended to the state and v to the control.
class TubeModel final : public DynamicsModel {
 public:
  // `phi_layout` names the Phi blocks (one component per pair).
  TubeModel(std::shared_ptr<const DynamicsModel> core, TubeParameters params,
            const VectorLayout& phi_layout);

  const VectorLayout& state_layout() const override { return state_layout_; }
  const VectorLayout& control_layout() const override { return control_layout_; }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override;
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override;

  const DynamicsModel& core() const { return *core_; }
  const TubeParameters& parameters() const { return params_; }
  int pairs() const { return static_cast<int>(params_.eta.size()); }
  int phi_offset() const { return core_->state_dim(); }  // in the state
  int alpha_offset() const { return core_->state_dim() + pairs(); }
  int v_offset() const { return core_->control_dim(); }  // in the control

 private:
  std::shared_ptr<const DynamicsModel> core_;
  TubeParameters params_;
  VectorLayout state_layout_, control_layout_;
};

// Component-wise bounds on an agent's deviation from its nominal trajectory
// (states and applied controls) as functions of (Phi, alpha), with their
// derivatives. The Jacobian blocks are taken at a reference state (the
// agent's initial state) and multiplied by `coupling_margin` >= 1 to cover
// their variation along the run.
class TubeBounds {
 public:
  TubeBounds(const DynamicsModel& core, SlidingPairs pairs, const VecRef& x_reference,
             double coupling_margin, Eigen::VectorXd control_disturbance_bound);

  int state_dim() const { return n_; }
  int control_dim() const { return m_; }
  int pairs() const { return pairs_.size(); }
  const SlidingPairs& sliding_pairs() const { return pairs_; }

  // gamma = [state bounds (n); control bounds (m)]: the ancillary correction
  // plus the disturbance's bound on the applied control.
  void deviation(const VecRef& phi, double alpha, VecOut gamma) const;
  // d gamma / d[Phi; alpha]: (n + m) x (pairs + 1).
  void deviation_jacobian(const VecRef& phi, double alpha, MatOut J) const;
  // |du| <= correction: the ancillary controller's worst correction (m).
  void correction(const VecRef& phi, double alpha, VecOut du) const;
  void correction_jacobian(const VecRef& phi, double alpha, MatOut J) const;  // m x (pairs + 1)

 private:
  int n_, m_;
  SlidingPairs pairs_;
  Eigen::MatrixXd K_p_, K_v_;  // c = alpha Phi + K_p g_p + K_v g_v (pairs x pairs)
  Eigen::MatrixXd B_inv_abs_;  // |B_a^-1| (m x pairs)
  Eigen::VectorXd control_disturbance_;
};

}  // namespace wolf
