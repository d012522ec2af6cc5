#pragma once
// What the game modes (falcon, falcon-rh, wolf) share: the prepared game,
// the FALCON settings of the config, the flown laws and the run metrics.
#include <memory>
#include <string>
#include <vector>

#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/games/truth_states.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/build_agents.hpp"
#include "wolf/runner/tube_game.hpp"
#include "wolf/scenario/scenario.hpp"
#include "wolf/sim/control_law.hpp"

namespace wolf {

// A scenario's game with its game sections' terms, ready to solve.
struct PreparedGame {
  BuiltScenario built;
  Game game;
  std::vector<std::shared_ptr<const GameInstance>> games;  // one per game section
};

// The scenario's game; with `config`, planned falcon.eps_feas inside every
// row's bound (Game::constraint_backoff); with `tubes` too, WOLF's planning
// game (tube_game.hpp).
PreparedGame prepare_game(const ScenarioSpec& scenario, const ConfigSpec* config = nullptr,
                          TubeGame* tubes = nullptr);

// span_s in whole knots of dt_s; else an InputError at `key` of `file`.
int whole_intervals(double span_s, double dt_s, const std::string& key, const SourceMap& sources);

// Everything a run in `mode` (propagate, falcon, falcon-rh, wolf) builds
// before it solves, so that `wolf validate` finds every input error `wolf
// run` would (`wolf run` calls it first): the run's size against the config's
// limits, the game, WOLF's tube game and its tightening, the receding-horizon
// intervals. Throws InputError.
void validate_run(const ScenarioSpec& scenario, const ConfigSpec& config, const std::string& mode);

// Zero-order hold of the plan's controls on [t_k, t_k+1).
PiecewiseConstantControl plan_law(const Game& game, const Eigen::MatrixXd& U);

// The laws flown by the truth simulation: the given ones, gated where a truth
// event may switch the agent off (GameTruthStates::shutdowns).
std::vector<const ControlLaw*> gated_laws(const std::vector<const ControlLaw*>& laws,
                                          const GameTruthStates& states,
                                          std::vector<std::unique_ptr<ShutdownGate>>& gates);

// The game metrics on the recorded samples `truth` and the constraint
// accounting (the game's constraints, then every agent's actuator limits) on
// the finer `checked` ones (fly's check_subdivision); returns their summary
// lines.
std::string write_run_metrics(Hdf5Writer& h5, const ConfigSpec& config,
                              const PreparedGame& prepared, const TruthResult& truth,
                              const TruthResult& checked, const GameTruthStates& states);

}  // namespace wolf
