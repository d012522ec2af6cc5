#pragma once
// Definition of a partially-decoupled generalized Nash game (the paper's
// Problem 1 without disturbance): N players with separable dynamics
// x_i' = f_i(x_i, u_i), costs J_i that may read every player's states, and
// constraints that are either private to one player or shared by all.
//
// Discretisation: K intervals of length dt, zero-order-hold controls, knots
// t_k = t0 + k dt. Each player's cost is
//   J_i = sum_{k=0}^{K-1} dt * l_i(t_k, w_k) + phi_i(x_K),
// where w_k = [x_k; u_k] stacks every player's state and then every player's
// control at knot k, in player order (the joint stage vector).
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wolf/dynamics/model.hpp"

namespace wolf {

// |v[offset .. offset+size)| <= max: a second-order cone, kept hard.
struct NormBound {
  int offset = 0;
  int size = 0;
  double max = 0.0;
};

// One term of a player's cost; value, gradient and Hessian on the joint
// stage vector w (stage part) or the joint state x (terminal part).
class CostTerm {
 public:
  virtual ~CostTerm() = default;
  virtual double stage_value(double t, const VecRef& w) const = 0;
  virtual void stage_gradient(double t, const VecRef& w, VecOut g) const = 0;
  // The stage Hessian's principal block in the stage indices `indices`
  // (H: indices.size() square): FALCON's model of player i takes the block of
  // i's own states and controls only, so a term computes no other entries.
  virtual void stage_hessian(double t, const VecRef& w, const std::vector<int>& indices,
                             MatOut H) const = 0;
  virtual double terminal_value(const VecRef& x) const = 0;
  virtual void terminal_gradient(const VecRef& x, VecOut g) const = 0;
  virtual void terminal_hessian(const VecRef& x, MatOut H) const = 0;
};

// Vector constraint c(t, w) <= 0 on the joint stage vector.
class ConstraintFunction {
 public:
  virtual ~ConstraintFunction() = default;
  virtual int dim() const = 0;
  virtual void value(double t, const VecRef& w, VecOut c) const = 0;
  virtual void jacobian(double t, const VecRef& w, MatOut J) const = 0;  // dim x nw
  // Both at once, for a function whose value and Jacobian share work.
  virtual void value_and_jacobian(double t, const VecRef& w, VecOut c, MatOut J) const {
    value(t, w, c);
    jacobian(t, w, J);
  }
};

// What the truth integrates an integral constraint's rate by (its spent
// amount), named by identity: the game that adds the constraint creates one
// tag and gives it to the constraint and to the truth state that integrates
// it, so a run finds that state from any build of the game (the nominal one or
// WOLF's robust one, which copy the tag). `what` names it in messages.
struct TruthIntegral {
  std::string what;
};

struct Constraint {
  // kPath: c(t_k, w_k) <= 0 at knots 1..K; kTerminal: at K only;
  // kIntegral: integral over [t_0, t_K] of c(t, w(t)) <= integral_bound (one
  // row per component, reading the whole trajectory, e.g. a detection
  // budget), by the RK4-stage quadrature of continuous_time_substeps
  // sub-steps per interval under the held controls.
  // kControl: at knots 0..K-1, where the controls act (constraints on the
  // controls such as WOLF's ancillary authority; knot 0's state is fixed, its
  // control is not).
  enum class Timing { kPath, kTerminal, kIntegral, kControl };
  std::string name;
  std::shared_ptr<const ConstraintFunction> function;
  std::optional<int> owner;  // player index for a private constraint; none: shared
  Timing timing = Timing::kPath;
  // Path constraints only: also bound the violation between knots with the
  // cubic-penalty accumulator, integral over [t_k, t_k+1] of max(0, c)^3 <= eps.
  bool continuous_time = false;
  double integral_bound = 0.0;  // kIntegral only
  // kIntegral only: the truth state that integrates the rate (see TruthIntegral).
  std::shared_ptr<const TruthIntegral> truth_integral;
  // kIntegral only: terms of the rate convex in one player's controls,
  // weight * (sqrt(|scale u|^2 + eps^2) - eps) in row `row` for the control
  // block u = w[offset, offset + size) (a smoothed thrust norm). They are part
  // of the function's value; FALCON's convex subproblem keeps them exact (held
  // controls: dt times the term per interval) and linearises the rest, since
  // the linearisation of a norm near its minimum misses a change of the
  // row's first order in the step.
  struct SmoothNormTerm {
    int row = 0;
    int offset = 0, size = 0;
    double scale = 1.0, eps = 0.0, weight = 0.0;
  };
  std::vector<SmoothNormTerm> convex_terms;
  // What the game that adds the constraint knows of its rows' curvature, for
  // WOLF's tightening (lib/tube) and inter-knot margin.
  struct Curvature {
    // |d2c/dw2| <= hessian_bound, the same for every component of w, over
    // the region the robust planner flies; none: the config gives the bound
    // (wolf.hessian_bounds).
    std::optional<double> hessian_bound;
    // Rows 1-Lipschitz in the position of one player relative to another (a
    // distance): between knots c'' <= a_first + a_second, the two players'
    // nominal acceleration bounds.
    std::optional<std::pair<int, int>> relative_position_of;
  } curvature;
};

struct Player {
  std::string name;
  std::shared_ptr<const DynamicsModel> model;
  Eigen::VectorXd x0;
  std::vector<NormBound> control_norm_bounds;
  std::vector<NormBound> state_norm_bounds;  // e.g. |sigma_BN| <= 1
  Eigen::VectorXd x_lower, x_upper;          // boxes; +-inf where unbounded
  Eigen::VectorXd u_lower, u_upper;
  Eigen::VectorXd state_scale;  // trust-region scale per state component (> 0)
  // Trust-region scale per control component (> 0); default: the norm bound
  // of the component's block, else 1. Controls are in the trust region too:
  // with virtual controls absorbing the dynamics, a region on states alone
  // leaves the controls free to leave the linearisation's validity.
  Eigen::VectorXd control_scale;
  std::vector<std::shared_ptr<const CostTerm>> costs;
};

// Offsets of each player's blocks in the joint state, control and stage vectors.
class JointLayout {
 public:
  JointLayout() = default;
  explicit JointLayout(const std::vector<Player>& players);
  int players() const { return static_cast<int>(x_offset_.size()); }
  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int nw() const { return nx_ + nu_; }
  int x_offset(int i) const { return x_offset_[i]; }          // in x (and in w)
  int u_offset(int i) const { return u_offset_[i]; }          // in u
  int w_u_offset(int i) const { return nx_ + u_offset_[i]; }  // in w
  int n(int i) const { return n_[i]; }
  int m(int i) const { return m_[i]; }
  bool operator==(const JointLayout&) const = default;

 private:
  std::vector<int> x_offset_, u_offset_, n_, m_;
  int nx_ = 0, nu_ = 0;
};

struct Game {
  std::vector<Player> players;
  std::vector<Constraint> constraints;
  int intervals = 0;  // K
  double dt_s = 0.0;
  double t0_s = 0.0;
  double continuous_time_eps = 1e-3;  // bound on each interval's accumulator increment
  // Every row at a knot and every integral row is planned this far inside
  // its bound (c + backoff <= 0): a plan that meets its rows to the solver's
  // feasibility tolerance (set it to eps_feas) then keeps the constraints as
  // written.
  double constraint_backoff = 0.0;
  // RK4 sub-steps per interval for the accumulator quadrature: a close pass
  // between knots is seen only if the quadrature samples it.
  int continuous_time_substeps = 4;
  JointLayout layout;

  // Fills in defaults (boxes, scales), builds the layout and checks sizes;
  // throws std::invalid_argument on an inconsistent game.
  void finalize();
  double time(int k) const { return t0_s + k * dt_s; }
};

// Open-loop trajectories of all players: X_i is n_i x (K+1), U_i is m_i x K.
struct GameTrajectory {
  std::vector<Eigen::MatrixXd> X;
  std::vector<Eigen::MatrixXd> U;

  // Joint stage vector at knot k (controls are zero at k = K).
  void stage_vector(const JointLayout& layout, int k, VecOut w) const;
};

// Applied to the players before a game's joint layout is built: WOLF appends
// the tube states and controls to every player (tube/robust_game.hpp); terms
// keep reading each player's own states, which come first.
using PlayerAugmentation = std::function<void(std::vector<Player>& players)>;

// Rolls out every player from x0 under zero controls (a dynamically feasible start).
GameTrajectory zero_control_rollout(const Game& game);

}  // namespace wolf
