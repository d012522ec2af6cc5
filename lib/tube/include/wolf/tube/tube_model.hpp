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
// Error bounds inside the layer (TubeBounds). For a kinematic pair (the
// position's rate is the velocity itself, p_j' = v_j: the translation), the
// error obeys p~_j' = s_j - lambda_j p~_j exactly, so with |s_j| <= Phi_j the
// comparison lemma bounds it by a planning state integrated with the tube,
//   P_j' = -lambda_j P_j + Phi_j,  P_j(t0) = 0 (a plan starts at the measured
//   state):  |p~_j| <= P_j,  |v~_j| = |s_j - lambda_j p~_j| <= Phi_j + lambda_j P_j.
// The paper's gamma = Phi / alpha is not a bound there: while the layer
// shrinks at alpha, the error follows at lambda only, and with alpha = lambda
// it overshoots Phi / alpha by up to a factor 2 (test_sliding_mode.cpp).
// For the MRP block, whose rate B(sigma) omega / 4 admits no componentwise
// comparison, one attitude bound Gamma >= |sigma - sigma*|_2 is integrated
// the same way from a comparison lemma on the error's norm (its rate reads
// the nominal's |sigma*| and |omega*|: TubeBounds::attitude_bound_rate),
//   |sigma~_j| <= Gamma,  |omega~_j| <= Phi_j + lambda Gamma,  Gamma(t0) = 0.
// The paper's Phi / alpha is not a bound there either: on the sliding
// manifold the error decays at lambda (1 - |sigma|^2) / 4 only, not at all at
// |sigma| = 1, and grows beyond (the planner allows |sigma| <= 2).
// The ancillary controller's correction of the control (sliding_mode.hpp) is
//   |du| <= |B_a^-1| c,  c = alpha Phi + lambda o (|P_p| g_p + |P_v| g_v) + |A_p| g_p + |A_v| g_v,
// where g_p, g_v are the position and velocity bounds and P_*, A_* the
// pair-rate and free-acceleration Jacobians (blocks of df/dx at u = 0).
//
// The tube state of an agent is z = [Phi (pairs); P (kinematic pairs);
// Gamma (an MRP block); alpha].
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
// x0 with sigma_BN in {sigma_0, +-sigma_bound e_i} (the planning bound on
// |sigma|: the MRP rate matrix |B(sigma)| / 4 = (1 + |sigma|^2) / 4 is 5
// times larger at |sigma| = 2 than at 0) and omega_BN_B in {omega_0,
// +-rate_bound e_i} (the gyroscopic coupling grows with the rate): 49 states.
std::vector<Eigen::VectorXd> spacecraft_reference_states(const VecRef& x0, double rate_bound,
                                                         double sigma_bound);

// Component-wise bounds on an agent's deviation from its nominal (states and
// applied controls) as functions of (Phi, alpha) and the nominal control u*,
// with their derivatives. The Jacobian blocks |P_*|, |A_*| are the
// elementwise largest over a set of reference states spanning the region the
// agent is expected to fly (spacecraft: |sigma| up to the planning bound,
// body rates up to a configured bound; see spacecraft_reference_states),
// times `coupling_margin` >= 1.
//
// The disturbance is a fraction f of the applied control per control block b
// (the paper's runs: 3 %): |d_b| <= f |u_b| <= f (|u*_b| + |du_b|), so in the
// pairs' accelerations D_j = f sum_k |B_a|_jk (|u*_b(k)| + |du_b(k)|), with the
// smooth |u| = sqrt(|u|^2 + eps_b^2), eps_b = 0.05 max_b (conservative: >= |u|).
class TubeBounds {
 public:
  // The per-call vectors and matrices of the bounds live on the stack (no
  // allocation where the planner evaluates them at every knot of every SCP
  // iteration); an agent may have up to kMaxPairs sliding pairs. Every
  // maximum is at least 20, so that Eigen multiplies them with the same
  // kernels as dynamic matrices.
  static constexpr int kMaxPairs = 24;
  static constexpr int kMaxTubeDim = 2 * kMaxPairs + 2;  // Phi, P, Gamma, alpha
  // Per pair, control or control block.
  using PairVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPairs, 1>;
  // Per pair, control or block, over [z; u*].
  using PairJacobian =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPairs, kMaxTubeDim + kMaxPairs>;
  using RowOut = Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>>;

  TubeBounds(const DynamicsModel& core, SlidingPairs pairs,
             const std::vector<Eigen::VectorXd>& reference_states, double coupling_margin,
             std::vector<NormBound> control_blocks, double disturbance_fraction);

  int state_dim() const { return n_; }
  int control_dim() const { return m_; }
  int pairs() const { return pairs_.size(); }
  const SlidingPairs& sliding_pairs() const { return pairs_; }
  // The pairs (indices) whose position rate is their velocity at every
  // reference state; each carries a position-bound state P.
  const std::vector<int>& kinematic_pairs() const { return kinematic_; }
  // The largest |p''| of the kinematic pairs' positions the bounded controls
  // give (sum over the blocks of the largest singular value times the bound).
  double control_acceleration() const { return control_acceleration_; }
  // The pairs of the MRP block (empty without one); they share one attitude
  // bound Gamma in the tube state, at attitude_bound_index() (-1: none).
  const std::vector<int>& attitude_pairs() const { return attitude_pairs_; }
  int attitude_bound_index() const { return attitude_bound_; }
  // Size of the tube state z = [Phi; P; Gamma; alpha].
  int tube_dim() const {
    return pairs() + static_cast<int>(kinematic_.size()) + (attitude_bound_ >= 0 ? 1 : 0) + 1;
  }
  // Gamma' at the nominal's core state x* and tube state z, and its
  // gradients in x* and z: attitude_bound_rate's comment.
  double attitude_bound_rate(const VecRef& x_star, const VecRef& z) const;
  void attitude_bound_gradient(const VecRef& x_star, const VecRef& z, RowOut d_x, RowOut d_z) const;

  // |du| <= correction: the ancillary controller's worst correction (m) and
  // its Jacobian in z (m x tube_dim).
  void correction(const VecRef& z, VecOut du) const;
  void correction_jacobian(const VecRef& z, MatOut J) const;
  // D (pairs) and its Jacobian in [z; u*] (pairs x (tube_dim + m)).
  void disturbance(const VecRef& z, const VecRef& u_star, VecOut D) const;
  void disturbance_jacobian(const VecRef& z, const VecRef& u_star, MatOut J) const;
  // gamma = [state bounds (n); applied-control bounds (m)] and its Jacobian in
  // [z; u*] ((n + m) x (tube_dim + m)).
  void deviation(const VecRef& z, const VecRef& u_star, VecOut gamma) const;
  void deviation_jacobian(const VecRef& z, const VecRef& u_star, MatOut J) const;

 private:
  // The position and velocity bounds g_p, g_v (pairs) and their Jacobians in
  // z (pairs x tube_dim).
  void error_bounds(const VecRef& z, PairVector& g_p, PairVector& g_v, PairJacobian* J_p,
                    PairJacobian* J_v) const;
  // Per block: |u*_b| (smooth) + |du_b| for the correction du, and, given
  // its Jacobian ddu in z, the Jacobian in [z; u*]. The callers compute du
  // (and ddu) once for this and their own use.
  void applied_norms(const VecRef& du, const PairJacobian* ddu, const VecRef& u_star, PairVector& a,
                     PairJacobian* J) const;
  // The quantities Gamma' and its gradients share.
  struct AttitudeTerms {
    Eigen::Vector3d sigma, omega, phi;
    double lambda, gamma, a, w, S, r;
  };
  AttitudeTerms attitude_terms(const VecRef& x_star, const VecRef& z) const;

  int n_, m_;
  SlidingPairs pairs_;
  std::vector<int> kinematic_;
  std::vector<int> attitude_pairs_;
  int attitude_bound_ = -1;
  std::vector<int> bound_of_;  // pair -> index of its P or Gamma in the tube state
  Eigen::MatrixXd B_inv_abs_;  // |B_a^-1| (m x pairs)
  // |B_a^-1| (K_p dg_p/dz + K_v dg_v/dz) (m x tube_dim), K_p and K_v the
  // coupling bounds of c = alpha Phi + K_p g_p + K_v g_v: the correction's
  // Jacobian but for its alpha Phi term (g_p, g_v are linear in z).
  Eigen::MatrixXd correction_jacobian_linear_;
  // f sum_{k in b} |B_a|_jk (pairs x blocks): D = disturbance_gain_ a for the
  // blocks' applied norms a.
  Eigen::MatrixXd disturbance_gain_;
  std::vector<NormBound> blocks_;
  std::vector<int> block_of_;  // control component -> block
  double fraction_;
  double control_acceleration_ = 0.0;
};

struct TubeParameters {
  Eigen::VectorXd model_error_bound;  // Delta_j, constant bound of the model error in v_j'
  Eigen::VectorXd eta;                // eta_j >= 0: the layer's attraction margin
  double alpha_min = 0.0, alpha_max = 0.0;
  double v_max = 0.0;  // |alpha'| bound [1/s^2]
};

// The agent's model with the tube state z = [Phi; P; Gamma; alpha] appended to
// the state and v to the control: Phi' = -alpha Phi + Delta + D(z, u*) + eta,
// P_j' = -lambda_j P_j + Phi_j (kinematic pairs), Gamma' as above, alpha' = v.
class TubeModel final : public DynamicsModel {
 public:
  // `phi_layout` names the Phi blocks (one component per pair),
  // `bound_layout` the P blocks (one per kinematic pair) and Gamma.
  TubeModel(std::shared_ptr<const DynamicsModel> core, std::shared_ptr<const TubeBounds> bounds,
            TubeParameters params, const VectorLayout& phi_layout,
            const VectorLayout& bound_layout);

  const VectorLayout& state_layout() const override { return state_layout_; }
  const VectorLayout& control_layout() const override { return control_layout_; }
  void dynamics(double t, const VecRef& x, const VecRef& u, VecOut xdot) const override;
  void jacobians(double t, const VecRef& x, const VecRef& u, MatOut A, MatOut B) const override;
  // The core's own Hessian, -alpha Phi's exact cross terms, and central
  // differences of D's weighted Jacobian in [z; u*] and of Gamma' in [x*; z]
  // only (P' and alpha' are linear).
  void weighted_hessian(double t, const VecRef& x, const VecRef& u, const VecRef& a,
                        MatOut H) const override;

  const DynamicsModel& core() const { return *core_; }
  const TubeBounds& bounds() const { return *bounds_; }
  const TubeParameters& parameters() const { return params_; }
  int pairs() const { return static_cast<int>(params_.eta.size()); }
  int tube_offset() const { return core_->state_dim(); }  // z in the state (Phi first)
  int phi_offset() const { return tube_offset(); }
  int alpha_offset() const { return tube_offset() + bounds_->tube_dim() - 1; }
  int v_offset() const { return core_->control_dim(); }  // in the control

 private:
  std::shared_ptr<const DynamicsModel> core_;
  std::shared_ptr<const TubeBounds> bounds_;
  TubeParameters params_;
  VectorLayout state_layout_, control_layout_;
  // weighted_hessian's buffers: the core's Hessian, [z; u*] and the state's
  // head, and the differences of the disturbance and attitude bounds.
  struct HessianWorkspace {
    Eigen::MatrixXd H_core;
    Eigen::VectorXd v, x;
    CentralDifferenceWorkspace disturbance, attitude;
  };
  mutable HessianWorkspace ws_;
};

}  // namespace wolf
