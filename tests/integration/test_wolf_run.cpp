// --mode wolf end to end: the crossing double integrators under a worst-case
// disturbance at the bound (3 % of the applied control, always on the
// bound's sphere) keep the keep-out on the continuous truth and their true
// error inside the tube; the boundary layer is used (not vacuous); every
// step converges. Short runs of both space games in all three game modes
// complete and write their metrics. Bad WOLF settings are located errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "../support/scratch_directory.hpp"
#include "wolf/core/error.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/scenario/scenario.hpp"

namespace wolf {
namespace {

class WolfRun : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::scratch_directory(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
  const std::string source_ = WOLF_SOURCE_DIR;
};

std::vector<Override> overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  for (std::size_t i = 0; i < texts.size(); ++i)
    out.push_back(parse_override(texts[i], static_cast<int>(i) + 1));
  return out;
}

// The crossing game with a worst-case disturbance; tubes fast enough for its
// 0.5 s knots (alpha dt <= 1), sampled densely for the utilisation. The
// continuous-time keep-out tolerance is tightened too: eps bounds the
// interval's integral of max(0, c)^3, and the default 1e-3 m^3 s lets the
// nominal dip ~0.1 m into the (tightened) keep-out between knots.
struct Crossing {
  ScenarioSpec scenario;
  ConfigSpec config;
};

Crossing crossing(const std::string& source, bool certify,
                  const std::vector<std::string>& extra = {}) {
  std::vector<std::string> settings = {
      "disturbance.fraction_of_control=0.03",
      "disturbance.interval_s=0.5",
      "disturbance.process=worst_case",
      "receding_horizon.horizon_s=5",
      "receding_horizon.replan_interval_s=1",
      "output.dt_s=0.05",
      "wolf.lambda_translation_1_s=1.0",
      "wolf.lambda_rotation_1_s=1.0",
      "wolf.alpha_min_1_s=0.1",
      "wolf.alpha_max_1_s=1.0",
      "wolf.alpha_initial_1_s=1.0",
      "wolf.v_max_1_s2=0.1",
      "game.continuous_time_depth_m=0.007",  // the accumulator's eps 9.6e-9
      std::string("receding_horizon.nash_certificate=") + (certify ? "every_step" : "off")};
  settings.insert(settings.end(), extra.begin(), extra.end());
  const auto o = overrides(settings);
  return {load_scenario(source + "/scenarios/crossing_game.yaml", o), load_config(std::nullopt, o)};
}

TEST_F(WolfRun, CrossingGameKeepsTheKeepOutAndTheErrorInsideTheTube) {
  const Crossing c = crossing(source_, /*certify=*/true);
  run_wolf(c.scenario, c.config, {path("wolf.h5"), 5});
  const Hdf5Reader h5(path("wolf.h5"));
  EXPECT_EQ(h5.string_attribute("/", "mode"), "wolf");
  const Eigen::MatrixXd steps = h5.read_matrix("/solver/steps");
  ASSERT_EQ(steps.rows(), 10);
  // The steps converge but for the last one or two (one or two intervals
  // left: they stop at the iteration limit with infeasibility ~1e-4 and fly
  // their last iterate); none falls back.
  for (Eigen::Index j = 0; j < steps.rows(); ++j) {
    if (j < 8) {
      EXPECT_EQ(steps(j, 4), 0.0) << "step " << j;  // converged
      // No player improves on its step's plan by more than 1e-4 (relative);
      // the certificate ran (finite).
      EXPECT_LT(steps(j, 7), 1e-4) << "step " << j;
      EXPECT_TRUE(std::isfinite(steps(j, 7))) << "step " << j;
    }
    EXPECT_LT(steps(j, 5), 1e-3) << "step " << j;  // infeasibility
    EXPECT_EQ(steps(j, 6), 0.0) << "step " << j;   // no fallback
  }
  const Eigen::MatrixXd constraints = h5.read_matrix("/metrics/constraints");
  ASSERT_EQ(constraints.rows(), 3);   // the keep-out, both acceleration limits
  EXPECT_EQ(constraints(0, 1), 0.0);  // not violated on the truth
  EXPECT_GT(constraints(0, 0), 0.0);  // worst margin
  // What the actuators delivered, u + d (the worst-case disturbance at 3 %
  // of the control), stayed within the limits: the authority rows hold
  // (1 + f) (|u*| + |du|) within them.
  for (Eigen::Index r = 1; r < 3; ++r) {
    EXPECT_EQ(constraints(r, 1), 0.0) << r;
    EXPECT_GE(constraints(r, 0), 0.0) << r;
  }
  // Every bound the tightening assumed held on the truth.
  const Eigen::MatrixXd ratios = h5.read_matrix("/metrics/tube/worst_bound_ratios");
  const std::vector<std::string> columns =
      h5.string_list_attribute("/metrics/tube/worst_bound_ratios", "columns");
  ASSERT_EQ(ratios.cols(), 10);
  for (Eigen::Index c = 0; c < ratios.cols(); ++c)
    EXPECT_LE(ratios(0, c), 1.0) << columns[static_cast<std::size_t>(c)];
  const Eigen::MatrixXd worst = h5.read_matrix("/metrics/tube/worst_utilisation");
  ASSERT_EQ(worst.cols(), 2);
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_LT(worst(0, i), 1.0) << "agent " << i;  // inside the layer
    EXPECT_GT(worst(0, i), 0.2) << "agent " << i;  // and the disturbance fills it
  }
  EXPECT_EQ(h5.read_matrix("/metrics/tube/utilisation").rows(),
            h5.read_matrix("/agents/a/truth/t_s").size());
}

// The paper's comparison in miniature: under the same disturbance draws the
// receding-horizon baseline (nominal constraints, no feedback) violates the
// keep-out, WOLF does not.
TEST_F(WolfRun, TheBaselineViolatesWhereWolfDoesNot) {
  const Crossing c = crossing(source_, /*certify=*/false);
  run_wolf(c.scenario, c.config, {path("wolf.h5"), 5});
  run_receding_horizon(c.scenario, c.config, {path("rh.h5"), 5});
  const Hdf5Reader wolf(path("wolf.h5")), rh(path("rh.h5"));
  EXPECT_EQ(wolf.read_matrix("/metrics/constraints")(0, 1), 0.0);
  EXPECT_EQ(rh.read_matrix("/metrics/constraints")(0, 1), 1.0);
  EXPECT_LT(rh.read_matrix("/metrics/constraints")(0, 0), 0.0);

  // The flown nominal and its tube: every knot of the 10 s game (0.5 s), each
  // replan (1 s) starting at the measured truth with a fresh layer, and the
  // truth's position error inside the tube's bound P at every knot.
  for (const std::string agent : {"a", "b"}) {
    const std::string base = "/agents/" + agent;
    const Eigen::VectorXd t = wolf.read_matrix(base + "/nominal/t_s").col(0);
    const Eigen::MatrixXd x = wolf.read_matrix(base + "/nominal/x");
    const Eigen::MatrixXd tube = wolf.read_matrix(base + "/tube/x");
    const Eigen::MatrixXd truth = wolf.read_matrix(base + "/truth/x");
    const std::vector<std::string> columns =
        wolf.string_list_attribute(base + "/tube/x", "columns");
    ASSERT_EQ(t.size(), 21);
    ASSERT_EQ(tube.rows(), 21);
    EXPECT_EQ(wolf.read_matrix(base + "/nominal/u").rows(), 20);
    const auto column = [&](const std::string& name) {
      const auto it = std::find(columns.begin(), columns.end(), name);
      EXPECT_NE(it, columns.end()) << name;
      return static_cast<Eigen::Index>(it - columns.begin());
    };
    const int dim = static_cast<int>(x.cols()) / 2;  // positions, then velocities
    for (Eigen::Index r = 0; r < t.size(); ++r) {
      EXPECT_NEAR(t(r), 0.5 * static_cast<double>(r), 1e-12);
      const auto sample = static_cast<Eigen::Index>(std::lround(t(r) / 0.05));
      for (int j = 0; j < dim; ++j) {
        const double error = std::abs(truth(sample, j) - x(r, j));
        const double P = tube(r, column("position_bound_m[" + std::to_string(j) + "]"));
        EXPECT_LE(error, P + 1e-12) << agent << " knot " << r << " axis " << j;
        if (r % 2 == 0 && r < 20) {  // a replan: the measured state, a fresh layer
          EXPECT_NEAR(error, 0.0, 1e-12) << agent << " knot " << r;
          EXPECT_EQ(P, 0.0) << agent << " knot " << r;
          EXPECT_EQ(tube(r, column("phi_m_s[" + std::to_string(j) + "]")),
                    c.config.wolf.phi_initial_translation_m_s);
        }
      }
    }
  }
}

// Tubes sized for a tenth of the flown disturbance (0.3 % planned, 3 % worst
// case flown): the truth leaves the boundary layer, the audit reports a
// ratio above 1 and the summary flags it.
TEST_F(WolfRun, TheAuditFlagsATubeSizedBelowTheFlownDisturbance) {
  const Crossing c =
      crossing(source_, /*certify=*/false, {"wolf.planned_disturbance_fraction=0.003"});
  const RunReport report = run_wolf(c.scenario, c.config, {path("wolf.h5"), 5});
  const Hdf5Reader h5(path("wolf.h5"));
  const Eigen::MatrixXd ratios = h5.read_matrix("/metrics/tube/worst_bound_ratios");
  EXPECT_GT(ratios(0, 0), 1.0);  // a.sliding
  EXPECT_GT(ratios(0, 5), 1.0);  // b.sliding
  EXPECT_NE(report.summary.find("EXCEEDED"), std::string::npos) << report.summary;
  EXPECT_NE(report.summary.find("a.sliding"), std::string::npos) << report.summary;
}

// A truth 10 % lighter than planned on top of the worst-case disturbance: the
// applied control is off by up to 3 % + 11 % (1.03) = 14.4 %, almost five
// times the disturbance alone (whose worst utilisation is already ~0.9), and
// the tubes, grown by the model error's bound, still hold it and the keep-out.
TEST_F(WolfRun, TheTubesCoverAModelErrorInMass) {
  const Crossing c = crossing(source_, /*certify=*/false,
                              {"model_error.mass_fraction=0.1", "model_error.process=worst_case"});
  run_wolf(c.scenario, c.config, {path("wolf.h5"), 5});
  const Hdf5Reader h5(path("wolf.h5"));
  EXPECT_DOUBLE_EQ(h5.double_attribute("/agents/a/truth", "mass_error"), -0.1);
  EXPECT_EQ(h5.read_matrix("/metrics/constraints")(0, 1), 0.0);
  const Eigen::MatrixXd worst = h5.read_matrix("/metrics/tube/worst_utilisation");
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_LT(worst(0, i), 1.0) << "agent " << i;
    EXPECT_GT(worst(0, i), 0.2) << "agent " << i;
  }
}

// A detection budget that binds (P_bar 0.06 over 150 s: the jammer on
// boresight would spend it in ~60 s): the receding horizon paces it, every
// step converges and the truth ends on the bound without crossing it. With
// the rate's thruster term linearised, the steps stalled at the iteration
// limit once the budget bound unless the rows' curvature was in the model;
// kept exact (Constraint::convex_terms), they converge with the rows'
// curvature off as well (falcon.row_curvature=false).
TEST_F(WolfRun, ABindingBudgetIsPacedKeptAndSpentByTheRecedingHorizon) {
  for (const bool curvature : {true, false}) {
    const auto o = overrides(
        {"duration_s=150", "game.jamming.detection.p_bar=0.06", "falcon.max_iterations=100",
         std::string("falcon.row_curvature=") + (curvature ? "true" : "false")});
    const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/jamming.yaml", o);
    const ConfigSpec config = load_config(source_ + "/configs/space_games.yaml", o);
    const std::string file = path(curvature ? "with.h5" : "without.h5");
    run_receding_horizon(scenario, config, {file, 1});
    const Hdf5Reader h5(file);
    const Eigen::MatrixXd steps = h5.read_matrix("/solver/steps");
    for (Eigen::Index j = 0; j < steps.rows(); ++j)
      EXPECT_EQ(steps(j, 4), 0.0) << "step " << j << ", row curvature " << curvature;
    const Eigen::MatrixXd constraints = h5.read_matrix("/metrics/constraints");
    ASSERT_EQ(constraints.rows(), 6);  // keep-out, detection budget, thrust and torque limits
    EXPECT_EQ(constraints(1, 1), 0.0);
    const double bound = -std::log(1.0 - 0.06);
    const Eigen::MatrixXd lambda = h5.read_matrix("/metrics/jamming/lambda_detection");
    EXPECT_GT(lambda(lambda.size() - 1), 0.99 * bound) << curvature;  // spent
    EXPECT_LT(lambda(lambda.size() - 1), bound) << curvature;         // and kept
  }
}

TEST_F(WolfRun, AlphaTooFastForTheKnotsIsALocatedError) {
  const auto o = overrides({"wolf.alpha_max_1_s=0.5", "wolf.alpha_initial_1_s=0.5",
                            "wolf.lambda_translation_1_s=0.5", "wolf.lambda_rotation_1_s=0.5"});
  const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/jamming.yaml", o);
  const ConfigSpec config = load_config(source_ + "/configs/space_games.yaml", o);
  try {
    run_wolf(scenario, config, {path("x.h5"), 0});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wolf.alpha_max_1_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("game.dt_s"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path("x.h5")));
}

TEST_F(WolfRun, AConstraintWithoutAHessianBoundIsALocatedError) {
  const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/jamming.yaml", {});
  const ConfigSpec config = load_config(std::nullopt, {});  // no wolf.hessian_bounds
  try {
    run_wolf(scenario, config, {path("x.h5"), 0});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wolf.hessian_bounds.detection_budget"), std::string::npos)
        << e.what();
  }
}

TEST_F(WolfRun, AlphaAboveTheSlidingSlopeIsRejectedByTheConfig) {
  EXPECT_THROW(load_config(std::nullopt, overrides({"wolf.alpha_max_1_s=0.2"})), InputError);
}

// Both space games over two minutes in every game mode: the runs complete and
// write their game metrics; WOLF also its tube.
TEST_F(WolfRun, SpaceGamesRunInEveryMode) {
  struct Case {
    std::string scenario;
    std::vector<std::string> settings;
    std::string metric;
  };
  const std::vector<Case> cases = {{"jamming", {"duration_s=120"}, "/metrics/jamming/p_det"},
                                   {"sun_blocking",
                                    {"duration_s=120", "game.dt_s=10", "falcon.max_iterations=40",
                                     "falcon.nash_certificate=off"},
                                    "/metrics/sun_blocking/state_of_charge"}};
  for (const Case& c : cases) {
    const auto o = overrides(c.settings);
    const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/" + c.scenario + ".yaml", o);
    const ConfigSpec config = load_config(source_ + "/configs/space_games.yaml", o);
    for (const std::string mode : {"falcon", "falcon-rh", "wolf"}) {
      const std::string file = path(c.scenario + "_" + mode + ".h5");
      if (mode == "falcon") run_falcon(scenario, config, {file, 2});
      if (mode == "falcon-rh") run_receding_horizon(scenario, config, {file, 2});
      if (mode == "wolf") run_wolf(scenario, config, {file, 2});
      const Hdf5Reader h5(file);
      EXPECT_EQ(h5.int_attribute("/", "complete"), 1) << c.scenario << " " << mode;
      EXPECT_EQ(h5.read_matrix(c.metric).size(), 121) << c.scenario << " " << mode;
      EXPECT_EQ(h5.exists("/metrics/tube/utilisation"), mode == "wolf")
          << c.scenario << " " << mode;
    }
  }
}

}  // namespace
}  // namespace wolf
