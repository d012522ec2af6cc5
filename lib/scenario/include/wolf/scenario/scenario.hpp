#pragma once
// Scenario (what is simulated) and config (how it is computed) files.
//
// Both are loaded strictly with located diagnostics (see yaml_reader.hpp);
// the structures below are plain data with SI units. Key names and defaults
// are documented in scenarios/formation_demo.yaml and configs/default.yaml.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wolf/dynamics/chief_orbit.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/falcon/falcon_config.hpp"
#include "wolf/falcon/scvx.hpp"
#include "wolf/games/game_plugin.hpp"
#include "wolf/io/yaml_reader.hpp"
#include "wolf/mpc/receding_horizon_config.hpp"
#include "wolf/nlp/ipopt_solver.hpp"
#include "wolf/sim/integrator_config.hpp"
#include "wolf/sim/model_error.hpp"
#include "wolf/sim/sampled_disturbance.hpp"
#include "wolf/sim/truth_simulator.hpp"
#include "wolf/tube/robust_game.hpp"

namespace wolf {

enum class ModelKind { kSpacecraft, kDoubleIntegrator, kLinear };

struct ControlSegmentSpec {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  Eigen::VectorXd u;  // in the model's control layout
};

// Joint quadratic cost term of an LQ game (see QuadraticCost).
struct QuadraticCostSpec {
  Eigen::MatrixXd Q, R, Qf;
  Eigen::VectorXd x_ref;  // empty: zero
};

struct AgentSpec {
  std::string name;
  ModelKind model = ModelKind::kSpacecraft;
  // spacecraft
  SpacecraftParameters spacecraft;
  double thrust_max_N = 0.0;
  double torque_max_N_m = 0.0;
  // double_integrator
  int dim = 0;
  // linear
  Eigen::MatrixXd A, B;
  Eigen::VectorXd x0;  // initial state in the model's state layout
  std::vector<ControlSegmentSpec> schedule;
  // game
  std::vector<QuadraticCostSpec> costs;
  double accel_max_m_s2 = 0.0;  // double_integrator norm bound; 0: none
};

// The discretised game played in --mode falcon.
struct GameSpec {
  double dt_s = 0.0;
  double continuous_time_eps = 1e-3;
  // The depth (m) a path constraint may be entered between knots; when
  // given, each constraint type derives its accumulator bound from it.
  std::optional<double> continuous_time_depth_m;
  int continuous_time_substeps = 4;
  // The plug-ins' sections (games/registry.hpp): the `game.constraints`
  // entries in their order, then the game's section.
  std::vector<std::shared_ptr<const GameSection>> sections;
};

struct ScenarioSpec {
  std::string file;
  SourceMap sources;  // where each key was read, to locate later checks
  std::string name;
  std::string description;
  // The config the scenario was tuned with (key `config`, a path relative to
  // the scenario's folder, resolved here); `wolf run` uses it unless
  // --config names another. Empty: the built-in defaults.
  std::string config_file;
  double duration_s = 0.0;
  std::optional<KeplerElements> chief;
  std::vector<AgentSpec> agents;
  std::optional<GameSpec> game;
  std::optional<DisturbanceSettings> disturbance;  // none: d = 0
  std::optional<ModelErrorSettings> model_error;   // none: the truth plant is the planning model
  std::string effective_yaml;                      // after defaults and overrides
};

// The largest run accepted (config section `limits`): a run beyond one is an
// input error at validation, so a typo (output.dt_s: 1e-6) does not run for
// hours and fill memory. A config raises them for a run that is that large.
struct ResourceLimits {
  long max_output_samples = 1000000;      // duration_s / min(output.dt_s, output.check_dt_s)
  long max_game_intervals = 100000;       // duration_s / game.dt_s
  long max_disturbance_draws = 10000000;  // duration_s / disturbance.interval_s
};

struct ConfigSpec {
  std::string file;   // empty when the built-in defaults are used
  SourceMap sources;  // where each key was read, to locate later checks
  IntegratorSettings integrator;
  double output_dt_s = 1.0;
  double output_check_dt_s = 0.1;  // the constraint accounting's sample spacing (at most)
  FalconConfig falcon;
  RecedingHorizonConfig receding_horizon;
  WolfConfig wolf;
  ResourceLimits limits;
  std::string effective_yaml;
};

// Top-level keys of a config file; `--set` overrides whose first key is one
// of these go to the config, all others to the scenario.
const std::vector<std::string>& config_sections();

// Both throw InputError listing every problem found.
ScenarioSpec load_scenario(const std::string& path, const std::vector<Override>& overrides);
ScenarioSpec load_scenario_text(const std::string& text, const std::string& name,
                                const std::vector<Override>& overrides);
ConfigSpec load_config(const std::optional<std::string>& path,
                       const std::vector<Override>& overrides);

}  // namespace wolf
