// The game plug-in interface (lib/games/include/wolf/games/game_plugin.hpp),
// exercised by a small game written against it alone: the worked example of
// docs/adding-a-game.md. In "rendezvous" a chaser pays weight |p_c - p_t|^2
// per second and may spend at most `fuel_budget` of integral |u_c|^2 dt; the
// truth integrates that fuel. Also: the shipped registry's keys are unique.
#include <gtest/gtest.h>

#include <set>

#include "wolf/dynamics/linear_model.hpp"
#include "wolf/game/autodiff_terms.hpp"
#include "wolf/games/registry.hpp"
#include "wolf/games/truth_states.hpp"

namespace wolf {
namespace {

// --- The example game -------------------------------------------------------

struct RendezvousSection final : GameSection {
  int chaser = -1, target = -1;
  double weight = 1.0;       // cost per m^2 per second
  double fuel_budget = 0.0;  // bound on the integral of |u_chaser|^2 (m^2/s^3)
  std::shared_ptr<const TruthIntegral> fuel =
      std::make_shared<TruthIntegral>(TruthIntegral{"fuel"});
  std::unique_ptr<GameInstance> build(const GameContext& context) const override;
};

// |p_c - p_t|^2 on the stage vector of `layout` (3-D positions first).
struct SquaredRange {
  int pc, pt;
  template <class T>
  T operator()(double, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w) const {
    return (w.template segment<3>(pc) - w.template segment<3>(pt)).squaredNorm();
  }
  std::vector<int> inputs() const { return {pc, pc + 1, pc + 2, pt, pt + 1, pt + 2}; }
};

// |u_c|^2, the fuel rate.
struct FuelRate {
  static constexpr int kDim = 1;
  int uc;
  template <class T>
  void operator()(double, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w,
                  Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    c(0) = w.template segment<3>(uc).squaredNorm();
  }
  std::vector<int> inputs() const { return {uc, uc + 1, uc + 2}; }
};

// The truth's fuel: F' = |u_c|^2 on the plant input.
class Fuel final : public CoupledState {
 public:
  explicit Fuel(int chaser) : chaser_(chaser), vars_({{"fuel", 1, "m2/s3"}}) {}
  const VectorLayout& layout() const override { return vars_; }
  Eigen::VectorXd initial_value() const override { return Eigen::VectorXd::Zero(1); }
  void rate(double, const std::vector<Eigen::VectorXd>&, const std::vector<Eigen::VectorXd>& u,
            const VecRef&, VecOut ydot) const override {
    ydot(0) = u[static_cast<std::size_t>(chaser_)].squaredNorm();
  }

 private:
  int chaser_;
  VectorLayout vars_;
};

class RendezvousInstance final : public GameInstance {
 public:
  RendezvousInstance(const RendezvousSection& s, const GameContext& c)
      : section_(s), layout_(c.layout), fuel_(std::make_shared<Fuel>(s.chaser)) {}
  void add_terms(Game& game) const override {
    const auto& s = section_;
    game.players[s.chaser].costs.push_back(std::make_shared<AutoDiffStageCost<SquaredRange>>(
        SquaredRange{layout_.x_offset(s.chaser), layout_.x_offset(s.target)}, s.weight));
    Constraint budget;
    budget.name = "fuel_budget";
    budget.function =
        std::make_shared<AutoDiffConstraint<FuelRate>>(FuelRate{layout_.w_u_offset(s.chaser)});
    budget.owner = s.chaser;
    budget.timing = Constraint::Timing::kIntegral;
    budget.integral_bound = s.fuel_budget;
    budget.truth_integral = s.fuel;
    game.constraints.push_back(std::move(budget));
  }
  std::vector<GameTruthState> truth_states() const override { return {{fuel_, section_.fuel}}; }
  std::string write_metrics(Hdf5Writer& h5, const TruthResult& truth,
                            const GameTruthStates& states) const override {
    h5.write_vector("/metrics/rendezvous/fuel", states.history(*fuel_, truth).col(0));
    return "rendezvous: fuel written\n";
  }

 private:
  RendezvousSection section_;
  JointLayout layout_;
  std::shared_ptr<const Fuel> fuel_;
};

std::unique_ptr<GameInstance> RendezvousSection::build(const GameContext& context) const {
  return std::make_unique<RendezvousInstance>(*this, context);
}

int agent_index(MapReader& r, const std::string& key, const std::vector<AgentInfo>& agents) {
  const std::string name = r.string(key);
  for (std::size_t i = 0; i < agents.size(); ++i)
    if (agents[i].name == name) return static_cast<int>(i);
  r.error(key, "no agent named '" + name + "'");
  return -1;
}

class RendezvousPlugin final : public GamePlugin {
 public:
  std::string key() const override { return "rendezvous"; }
  std::shared_ptr<const GameSection> read(MapReader r,
                                          const SectionContext& context) const override {
    auto s = std::make_shared<RendezvousSection>();
    s->chaser = agent_index(r, "chaser", context.agents);
    s->target = agent_index(r, "target", context.agents);
    s->weight = r.number("weight", 1.0, positive());
    s->fuel_budget = r.number("fuel_budget_m2_s3", positive());
    r.finish();
    return s;
  }
  std::vector<OutputDataset> outputs() const override {
    return {{"/metrics/rendezvous/fuel", "K", "m2/s3", "the chaser's fuel, integrated"}};
  }
  std::vector<SummaryField> summary_fields() const override { return {{"final_fuel"}}; }
  RunFields summarize_run(const Hdf5Reader& h5) const override {
    const Eigen::VectorXd fuel = read_series(h5, "/metrics/rendezvous/fuel");
    return {{"final_fuel", fuel(fuel.size() - 1)}};
  }
  std::string summary_text(const CampaignFields& f) const override {
    return "  rendezvous: final fuel " + median_text(f, "final_fuel") + "\n";
  }
};

// --- Tests --------------------------------------------------------------------

// Two double integrators (3-D), `extra` zero-rate states appended to each
// player (as WOLF's tube states are).
JointLayout players_layout(int extra, std::vector<Player>& players) {
  static const LinearModel plain = make_double_integrator(3);
  static const LinearModel augmented(Eigen::MatrixXd::Zero(8, 8), Eigen::MatrixXd::Zero(8, 3));
  players.assign(2, Player{});
  for (auto& p : players)
    p.model = std::shared_ptr<const DynamicsModel>(extra ? &augmented : &plain, [](auto*) {});
  return JointLayout(players);
}

TEST(GamePlugin, ASectionIsReadWithLocatedErrors) {
  YamlDocument doc =
      YamlDocument::load_string("chaser: chaser\ntarget: nobody\nweight: -1\n", "example.yaml", {});
  Diagnostics diag(doc);
  SectionContext context;
  context.agents = {{"chaser"}, {"target"}};
  RendezvousPlugin().read(MapReader(doc.root(), "game.rendezvous", diag), context);
  std::set<std::string> messages;
  for (const Diagnostic& d : diag.list()) messages.insert(d.key_path + ": " + d.message);
  EXPECT_EQ(diag.list().size(), 3u);
  EXPECT_TRUE(messages.count("game.rendezvous.target: no agent named 'nobody'"));
  EXPECT_TRUE(messages.count("game.rendezvous.fuel_budget_m2_s3: missing required key"));
  for (const Diagnostic& d : diag.list()) EXPECT_EQ(d.file, "example.yaml");
}

// The tag, not the build, links a constraint to its truth state: WOLF plans
// on one build (tube states appended) and flies the truth states of another.
TEST(GamePlugin, AConstraintFindsItsTruthStateFromAnyBuild) {
  YamlDocument doc = YamlDocument::load_string(
      "chaser: chaser\ntarget: target\nfuel_budget_m2_s3: 2.5\n", "example.yaml", {});
  Diagnostics diag(doc);
  const auto section = RendezvousPlugin().read(MapReader(doc.root(), "game.rendezvous", diag),
                                               {{{"chaser"}, {"target"}}, std::nullopt});
  ASSERT_TRUE(diag.empty());
  KeplerElements leo;
  leo.semi_major_axis_m = 6.9e6;
  const ChiefOrbit chief(leo);
  std::vector<Player> truth_players, planning_players;
  const JointLayout truth_layout = players_layout(0, truth_players);
  const JointLayout planning_layout = players_layout(2, planning_players);
  const std::shared_ptr<const GameInstance> flown =
      section->build({chief, truth_layout, truth_layout});
  const std::shared_ptr<const GameInstance> planned =
      section->build({chief, planning_layout, truth_layout});
  Game game;
  game.players = planning_players;
  planned->add_terms(game);
  ASSERT_EQ(game.constraints.size(), 1u);
  const Constraint& budget = game.constraints[0];
  EXPECT_DOUBLE_EQ(budget.integral_bound, 2.5);

  // Another game's state first (agent 1's fuel): the chaser's is column 1.
  class Other final : public GameInstance {
   public:
    void add_terms(Game&) const override {}
    std::vector<GameTruthState> truth_states() const override { return {{state_, nullptr}}; }

   private:
    std::shared_ptr<const Fuel> state_ = std::make_shared<Fuel>(1);
  };
  const GameTruthStates states({std::make_shared<Other>(), flown});
  ASSERT_EQ(states.states().size(), 2u);
  const std::vector<Eigen::VectorXd> values = {Eigen::VectorXd::Constant(1, 7.0),
                                               Eigen::VectorXd::Constant(1, 0.75)};
  ASSERT_TRUE(states.spent(budget, values).has_value());
  EXPECT_DOUBLE_EQ(*states.spent(budget, values), 0.75);
  Constraint untagged = budget;
  untagged.truth_integral = std::make_shared<TruthIntegral>(TruthIntegral{"fuel"});
  EXPECT_FALSE(states.spent(untagged, values).has_value());  // same words, another tag

  // Flown: the chaser (agent 0) at constant control (1, 2, 2) m/s^2 spends
  // 9 per second, the target none.
  const LinearModel di = make_double_integrator(3);
  const PiecewiseConstantControl push(3, {{0.0, 4.0, Eigen::Vector3d(1, 2, 2)}});
  const PiecewiseConstantControl none(3, {});
  const TruthResult truth = simulate_truth({{&di, &push, nullptr, Eigen::VectorXd::Zero(6)},
                                            {&di, &none, nullptr, Eigen::VectorXd::Zero(6)}},
                                           states.states(), 0.0, 4.0, 1.0, IntegratorSettings{});
  ASSERT_EQ(truth.status, SimStatus::kSuccess);
  const Eigen::VectorXd spent = *states.spent_history(budget, truth);
  for (Eigen::Index k = 0; k < truth.t_s.size(); ++k) {
    EXPECT_NEAR(spent(k), 9.0 * truth.t_s(k), 1e-6) << truth.t_s(k);
    EXPECT_EQ(truth.coupled(k, 0), 0.0);
  }
}

TEST(GamePlugin, TheShippedRegistryHasUniqueKeysAndSummaryFields) {
  std::set<std::string> keys, fields;
  for (const auto& g : game_plugins()) {
    EXPECT_TRUE(keys.insert(g->key()).second) << g->key();
    for (const SummaryField& f : g->summary_fields())
      EXPECT_TRUE(fields.insert(f.name).second) << f.name;
  }
  for (const auto& c : constraint_plugins()) EXPECT_TRUE(keys.insert(c->type()).second);
  EXPECT_EQ(keys, (std::set<std::string>{"jamming", "sun_blocking", "keep_out"}));
}

TEST(StoryHelpers, TimesSwitchesAndMeansOverTheSampleIntervals) {
  Eigen::VectorXd t(5), v(5);
  t << 0.0, 1.0, 3.0, 4.0, 7.0;
  v << 10.0, 20.0, 30.0, 40.0, 50.0;
  const std::vector<bool> on = {true, false, true, true, false};
  EXPECT_DOUBLE_EQ(time_where(t, on), 1.0 + 1.0 + 3.0);  // [0,1), [3,4), [4,7)
  EXPECT_EQ(switch_times(t, on, false), (std::vector<double>{1.0, 7.0}));
  EXPECT_EQ(switch_times(t, on, true), (std::vector<double>{3.0}));
  EXPECT_DOUBLE_EQ(mean_where(t, v, on), (10.0 * 1 + 30.0 * 1 + 40.0 * 3) / 5.0);
  EXPECT_TRUE(std::isnan(mean_where(t, v, std::vector<bool>(5, false))));
  EXPECT_EQ(times_text({}), "none");
  EXPECT_EQ(times_text({240.4, 1020.0}), "240, 1020 s");
}

}  // namespace
}  // namespace wolf
