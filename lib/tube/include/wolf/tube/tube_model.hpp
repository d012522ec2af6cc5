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
// (D_j bounds the disturbance in v_j', see TubeBounds)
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
#include "wolf/game/game.hpp"

namespace wolf {

struct SlidingPairs {
  std::vector<int> position;  // state index of p_j
  std::vector<int> velocity;  // state index of v_j
  Eigen::VectorXd lambda;     // sliding slope per pair [1/s], > 0
  // State offset of an MRP block among the positions (-1: none). The truth
  // switches MRPs to their shadow set at |sigma| = 1 and planning does not;
  // errors are taken with the true MRP in the set nearer the nominal's.
  int mrp_offset = -1;
  int size() const { return static_cast<int>(position.size()); }
};

// Sliding pairs of the spacecraft state (translation, then attitude).
SlidingPairs spacecraft_pairs(double lambda_translation, double lambda_rotation);

// Reference states for TubeBounds spanning a spacecraft's attitude region:
// x0 with sigma_BN in {sigma_0, +-e_i} (|sigma| = 1 doubles the MRP rate
// matrix) and omega_BN_B in {omega_0, +-rate_bound e_i} (the gyroscopic
// coupling grows with the rate): 49 states.
std::vector<Eigen::VectorXd> spacecraft_reference_states(const VecRef& x0, double rate_bound);

// Component-wise bounds on an agent's deviation from its nominal (states and
// applied controls) as functions of (Phi, alpha) and the nominal control u*,
// with their derivatives. The Jacobian blocks |P_*|, |A_*| are the
// elementwise largest over a set of reference states spanning the region the
// agent is expected to fly (spacecraft: |sigma| up to 1, body rates up to a
// configured bound; see runner/tube_game.hpp), times `coupling_margin` >= 1.
//
// The disturbance is a fraction f of the applied control per control block b
// (the paper's runs: 3 %): |d_b| <= f |u_b| <= f (|u*_b| + |du_b|), so in the
// pairs' accelerations D_j = f sum_k |B_a|_jk (|u*_b(k)| + |du_b(k)|), with the
// smooth |u| = sqrt(|u|^2 + eps_b^2), eps_b = 0.05 max_b (conservative: >= |u|).
class TubeBounds {
 public:
  TubeBounds(const DynamicsModel& core, SlidingPairs pairs,
             const std::vector<Eigen::VectorXd>& reference_states, double coupling_margin,
             std::vector<NormBound> control_blocks, double disturbance_fraction);

  int state_dim() const { return n_; }
  int control_dim() const { return m_; }
  int pairs() const { return pairs_.size(); }
  const SlidingPairs& sliding_pairs() const { return pairs_; }

  // |du| <= correction: the ancillary controller's worst correction (m) and
  // its Jacobian in [Phi; alpha] (m x (pairs + 1)).
  void correction(const VecRef& phi, double alpha, VecOut du) const;
  void correction_jacobian(const VecRef& phi, double alpha, MatOut J) const;
  // D (pairs) and its Jacobian in [Phi; alpha; u*] (pairs x (pairs + 1 + m)).
  void disturbance(const VecRef& phi, double alpha, const VecRef& u_star, VecOut D) const;
  void disturbance_jacobian(const VecRef& phi, double alpha, const VecRef& u_star, MatOut J) const;
  // gamma = [state bounds (n); applied-control bounds (m)] and its Jacobian in
  // [Phi; alpha; u*] ((n + m) x (pairs + 1 + m)).
  void deviation(const VecRef& phi, double alpha, const VecRef& u_star, VecOut gamma) const;
  void deviation_jacobian(const VecRef& phi, double alpha, const VecRef& u_star, MatOut J) const;

 private:
  // Per block: |u*_b| (smooth) + |du_b| and its Jacobian in [Phi; alpha; u*].
  void applied_norms(const VecRef& phi, double alpha, const VecRef& u_star, Eigen::VectorXd& a,
                     Eigen::MatrixXd* J) const;

  int n_, m_;
  SlidingPairs pairs_;
  Eigen::MatrixXd K_p_, K_v_;  // c = alpha Phi + K_p g_p + K_v g_v (pairs x pairs)
  Eigen::MatrixXd B_inv_abs_;  // |B_a^-1| (m x pairs)
  Eigen::MatrixXd B_abs_;      // |B_a| (pairs x m)
  std::vector<NormBound> blocks_;
  std::vector<int> block_of_;  // control component -> block
  double fraction_;
};

struct TubeParameters {
  Eigen::VectorXd model_error_bound;  // Delta_j, constant bound of the model error in v_j'
  Eigen::VectorXd eta;                // eta_j >= 0: the layer's attraction margin
  double alpha_min = 0.0, alpha_max = 0.0;
  double v_max = 0.0;  // |alpha'| bound [1/s^2]
};

// The agent's model with [Phi; alpha] appended to the state and v to the
// control: Phi' = -alpha Phi + Delta + D(Phi, alpha, u*) + eta, alpha' = v.
class TubeModel final : public DynamicsModel {
 public:
  // `phi_layout` names the Phi blocks (one component per pair).
  TubeModel(std::shared_ptr<const DynamicsModel> core, std::shared_ptr<const TubeBounds> bounds,
            TubeParameters params, const VectorLayout& phi_layout);

  const VectorLayout& state_layout() const override { return state_layout_; }
  const VectorLayout& control_layout() const override { return control_layout_; }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override;
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override;

  const DynamicsModel& core() const { return *core_; }
  const TubeBounds& bounds() const { return *bounds_; }
  const TubeParameters& parameters() const { return params_; }
  int pairs() const { return static_cast<int>(params_.eta.size()); }
  int phi_offset() const { return core_->state_dim(); }  // in the state
  int alpha_offset() const { return core_->state_dim() + pairs(); }
  int v_offset() const { return core_->control_dim(); }  // in the control

 private:
  std::shared_ptr<const DynamicsModel> core_;
  std::shared_ptr<const TubeBounds> bounds_;
  TubeParameters params_;
  VectorLayout state_layout_, control_layout_;
};

}  // namespace wolf
