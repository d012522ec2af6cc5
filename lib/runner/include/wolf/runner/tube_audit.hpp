#pragma once
// The truth's audit of every bound WOLF's tightening assumed (docs/method.md),
// at every recorded truth sample of every flown segment, per agent:
//   sliding     max_j |s_j| / Phi_j              (the boundary layer)
//   position    max_j |p~_j| / P_j               (kinematic pairs: translation)
//   attitude    |sigma - sigma*|_2 / Gamma       (the MRP block)
//   rate        max_j |v~_j| / (Phi_j + lambda_j bound_j)
//   correction  max_k |u_k - u*_k| / du_k        (the controller's correction bound)
// A ratio above 1 means the truth left a bound the tightening relied on. The
// plan's first sample has zero error and zero P and Gamma: its ratios are 0.
// After a truth event switched an agent off (it no longer tracks) its ratios
// are NaN.
#include <memory>
#include <string>
#include <vector>

#include "wolf/games/truth_states.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/build_agents.hpp"
#include "wolf/sim/truth_simulator.hpp"
#include "wolf/tube/plan_reference.hpp"
#include "wolf/tube/sliding_mode.hpp"
#include "wolf/tube/tube_model.hpp"

namespace wolf {

class TubeAudit {
 public:
  static constexpr int kBounds = 5;
  static const char* bound_name(int b);

  explicit TubeAudit(const BuiltScenario& built) : built_(built) {}

  // One flown segment: each agent's controller and the plan it tracks.
  void add_segment(const std::vector<std::unique_ptr<SlidingModeController>>& controllers,
                   const std::vector<std::unique_ptr<PlanTubeReference>>& references,
                   const std::vector<std::shared_ptr<const TubeModel>>& models,
                   const TruthResult& segment, const GameTruthStates& states);

  // Writes /metrics/tube and returns the summary lines; `truth` is the whole
  // run (for the body rates the correction bound covers).
  std::string write(Hdf5Writer& h5, const TruthResult& truth, double rate_bound_rad_s) const;

 private:
  const BuiltScenario& built_;
  Eigen::MatrixXd ratios_;  // samples x (agents x kBounds), the run's samples
  Eigen::VectorXd worst_;   // agents x kBounds, every segment's samples
  std::vector<bool> has_attitude_;
};

}  // namespace wolf
