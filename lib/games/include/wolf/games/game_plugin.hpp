#pragma once
// Games and constraint types as plug-ins. Everything WOLF knows of one game
// sits behind this interface, in the game's own folder lib/games/<game>/: its
// YAML section under `game:`, its cost and constraint terms, its truth states,
// its metrics (/metrics/<key>) and its fields in `wolf summarize`. A
// constraint type (an entry of `game.constraints` with its `type`) is a
// plug-in of the same shape without metrics. The loader, the runner and the
// summary name no game; they iterate over the registry (registry.hpp).
// docs/adding-a-game.md shows a game added this way.
//
// Three stages, one class each:
//   GamePlugin or ConstraintPlugin: the kind; reads its section (a game) or
//                 entry (a constraint type); a game also summarises its
//                 metrics;
//   GameSection   a section as read (parameters, agents resolved to indices),
//                 shared by every build of a run's game;
//   GameInstance  the section built for one joint layout: terms, truth
//                 states, metrics.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wolf/dynamics/chief_orbit.hpp"
#include "wolf/game/game.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/io/output_schema.hpp"
#include "wolf/io/yaml_reader.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {

class GameTruthStates;

// What a section may know of one of the scenario's agents while it is read.
struct AgentInfo {
  std::string name;
  bool spacecraft = false;  // state [r_DC_H, v_DC_H, sigma_BN, omega_BN_B], control [F_H, tau_B]
  double mass_kg = 0.0;     // spacecraft
  double thrust_max_N = 0.0;
  // The position components that start its state (0: none, a linear model).
  int position_dim = 0;
  // The largest acceleration its controls give its position (0: unbounded).
  double acceleration_max_m_s2 = 0.0;
};

// What a section may know of the scenario while it is read.
struct SectionContext {
  std::vector<AgentInfo> agents;
  // game.continuous_time_depth_m: the depth (m) a path constraint may be
  // entered between knots; none: game.continuous_time_eps bounds the
  // accumulator directly.
  std::optional<double> continuous_time_depth_m;
};

// What a game is built on.
struct GameContext {
  const ChiefOrbit& chief;
  // The joint layout the terms read: the scenario's players, possibly
  // augmented with WOLF's tube states (each player's own states first).
  const JointLayout& layout;
  // The joint layout of the scenario's players alone: the truth's states and
  // plant inputs, which the game's truth states read.
  const JointLayout& truth_layout;
};

// A game's model on the planning layout and on the truth's: one object when
// the two layouts agree (no tube states), two otherwise.
template <class Model>
struct LayoutModels {
  std::shared_ptr<const Model> planning, truth;
};
template <class Model, class... Args>
LayoutModels<Model> layout_models(const GameContext& context, const Args&... args) {
  auto planning = std::make_shared<const Model>(context.layout, context.chief, args...);
  if (context.layout == context.truth_layout) return {planning, planning};
  return {planning, std::make_shared<const Model>(context.truth_layout, context.chief, args...)};
}

// When a truth event switched an agent off (its control law outputs zero from
// then on, and the planners hold its controls at zero): e.g. a safe mode.
struct AgentShutdown {
  int agent = 0;
  std::shared_ptr<std::optional<double>> t_s = std::make_shared<std::optional<double>>();
};

// A coupled truth state of a game, and the integral constraint whose rate it
// integrates (none: a state of the game's own, e.g. a battery).
struct GameTruthState {
  std::shared_ptr<const CoupledState> state;
  std::shared_ptr<const TruthIntegral> integrates;
};

class GameInstance {
 public:
  virtual ~GameInstance() = default;
  // Adds the game's cost terms and constraints to a game whose players are
  // built; an integral constraint carries its TruthIntegral.
  virtual void add_terms(Game& game) const = 0;
  // The coupled states flown with the truth simulation.
  virtual std::vector<GameTruthState> truth_states() const { return {}; }
  virtual std::optional<AgentShutdown> shutdown() const { return std::nullopt; }
  // Writes the game's metrics under /metrics/<key> from the recorded truth;
  // returns the run summary's lines.
  virtual std::string write_metrics(Hdf5Writer& /*h5*/, const TruthResult& /*truth*/,
                                    const GameTruthStates& /*states*/) const {
    return {};
  }
};

class GameSection {
 public:
  virtual ~GameSection() = default;
  virtual std::unique_ptr<GameInstance> build(const GameContext& context) const = 0;
};

// One run's value of each of a game's summary fields, by field name.
using RunFields = std::map<std::string, double>;
// A mode's values of each field over its completed runs.
using CampaignFields = std::map<std::string, std::vector<double>>;

// A field of `wolf summarize`: one value per run (a statistic over runs), or a
// count of the runs where an event happened (value 1).
struct SummaryField {
  std::string name;  // the JSON key
  enum class Kind { kStatistic, kCount } kind = Kind::kStatistic;
};

class GamePlugin {
 public:
  virtual ~GamePlugin() = default;
  // Its section under `game:` and its metrics group /metrics/<key>.
  virtual std::string key() const = 0;
  // Reads the section; every problem is a located diagnostic of `r`.
  virtual std::shared_ptr<const GameSection> read(MapReader r,
                                                  const SectionContext& context) const = 0;
  // The datasets write_metrics writes under /metrics/<key> (the result
  // file's format, docs/output-format.md).
  virtual std::vector<OutputDataset> outputs() const = 0;
  virtual std::vector<SummaryField> summary_fields() const = 0;
  // A run's fields from its /metrics/<key> group (present); throws RunError
  // on a damaged file.
  virtual RunFields summarize_run(const Hdf5Reader& h5) const = 0;
  // The text lines of a mode's summary (medians over runs).
  virtual std::string summary_text(const CampaignFields& fields) const = 0;
};

class ConstraintPlugin {
 public:
  virtual ~ConstraintPlugin() = default;
  // Its `type` in the entries of `game.constraints`.
  virtual std::string type() const = 0;
  // Reads one entry (its `type` already read); every problem is a located
  // diagnostic of `r`.
  virtual std::shared_ptr<const GameSection> read(MapReader r,
                                                  const SectionContext& context) const = 0;
};

// Reading helpers for the sections.

// The index of the spacecraft named by `key`; -1 (with a located error) when
// no agent has that name or it is not a spacecraft.
int spacecraft_index(MapReader& r, const std::string& key, const std::vector<AgentInfo>& agents);
// The indices of the two spacecraft named by `first` and `second`, read in
// that order; a located error at `second` when both name the same one.
std::pair<int, int> distinct_spacecraft(MapReader& r, const std::string& first,
                                        const std::string& second,
                                        const std::vector<AgentInfo>& agents);
// A non-zero 3-vector `key` (default `fallback`), normalised.
Eigen::Vector3d unit_vector(MapReader& r, const std::string& key, const Eigen::Vector3d& fallback);

// Story helpers over truth samples: sample k stands for [t_k, t_k+1) (the
// last one for no time).

// The time during which `on` holds.
double time_where(const Eigen::VectorXd& t_s, const std::vector<bool>& on);
// The times at which `on` switches to `to` (from the other value).
std::vector<double> switch_times(const Eigen::VectorXd& t_s, const std::vector<bool>& on, bool to);
// The mean of `value` over the samples where `on` holds, weighted by their
// time; NaN when there is none.
double mean_where(const Eigen::VectorXd& t_s, const Eigen::VectorXd& value,
                  const std::vector<bool>& on);
// "none", or the times as "t1, t2, ... s" ("%.0f").
std::string times_text(const std::vector<double>& times_s);

// Summary helpers.

// The first column of dataset `path`, which must hold a value; else RunError
// (a damaged file).
Eigen::VectorXd read_series(const Hdf5Reader& h5, const std::string& path);
// The median over runs of field `name` ("%.4g"; "null" without a value).
std::string median_text(const CampaignFields& fields, const std::string& name);

}  // namespace wolf
