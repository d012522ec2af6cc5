// Both shipped games solve with --mode falcon over a short horizon (a
// minute): converged, Nash gaps below tolerance, every documented metric
// written. (Open-loop FALCON does not converge on the sun-blocking game over
// 90 s and more with its shipped config; see docs/method.md, "The space games".)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "../support/scratch_directory.hpp"
#include "wolf/games/jamming/plugin.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/scenario/scenario.hpp"

namespace wolf {
namespace {

struct ShortRun {
  std::string scenario;
  std::string config;
  std::string duration;
  std::vector<std::string> metrics;
};

class SpaceGameRun : public ::testing::TestWithParam<ShortRun> {};

// scenarios/<scenario>.yaml with configs/<config> and the overrides
// (key=value), solved open loop (--mode falcon) into `path`.
void run_open_loop(const std::string& scenario, const std::string& config,
                   const std::vector<std::string>& settings, const std::string& path) {
  const std::string source = WOLF_SOURCE_DIR;
  std::vector<Override> overrides;
  for (std::size_t i = 0; i < settings.size(); ++i)
    overrides.push_back(parse_override(settings[i], static_cast<int>(i) + 1));
  run_falcon(load_scenario(source + "/scenarios/" + scenario + ".yaml", overrides),
             load_config(source + "/configs/" + config, overrides), {path, 0});
}

// A converged solve whose two players' certificates solved, each relative
// Nash gap below `max_relative_gap`.
void expect_certified(const Hdf5Reader& h5, double max_relative_gap) {
  EXPECT_EQ(h5.string_attribute("/solver/summary", "status"), "converged");
  const Eigen::MatrixXd gaps = h5.read_matrix("/solver/nash_gap");
  ASSERT_EQ(gaps.rows(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(gaps(i, 5), 0.0) << "certificate Ipopt status of player " << i;
    EXPECT_LT(gaps(i, 3), max_relative_gap) << "relative Nash gap of player " << i;
  }
}

// The stories' attributes recomputed from the written series (left-point
// sums over the sample intervals).
void expect_jamming_story(const Hdf5Reader& h5) {
  const std::string g = "/metrics/jamming";
  const Eigen::VectorXd t = h5.read_matrix(g + "/t_s").col(0);
  const Eigen::VectorXd db = h5.read_matrix(g + "/sinr_dB").col(0);
  const Eigen::VectorXd dep = h5.read_matrix(g + "/ground_pointing_departure_deg").col(0);
  double below = 0.0, first = NAN, before = 0.0, before_t = 0.0, after = 0.0, after_t = 0.0;
  for (Eigen::Index k = 0; k + 1 < t.size(); ++k) {
    const double dt = t(k + 1) - t(k);
    if (db(k) < 5.0) below += dt;
    if (db(k) < 5.0 && std::isnan(first)) first = t(k);
    (std::isnan(first) ? before : after) += dep(k) * dt;
    (std::isnan(first) ? before_t : after_t) += dt;
  }
  if (db(t.size() - 1) < 5.0 && std::isnan(first)) first = t(t.size() - 1);
  EXPECT_NEAR(h5.double_attribute(g, "time_below_5dB_s"), below, 1e-9);
  const double first_written = h5.double_attribute(g, "first_below_5dB_s");
  EXPECT_EQ(std::isnan(first_written), std::isnan(first));
  if (!std::isnan(first)) {
    EXPECT_EQ(first_written, first);
  }
  EXPECT_NEAR(h5.double_attribute(g, "departure_mean_before_deg"), before / before_t, 1e-9);
  if (after_t > 0.0) {
    EXPECT_NEAR(h5.double_attribute(g, "departure_mean_after_deg"), after / after_t, 1e-9);
  }
}

void expect_sun_blocking_story(const Hdf5Reader& h5) {
  const std::string g = "/metrics/sun_blocking";
  const Eigen::VectorXd t = h5.read_matrix(g + "/t_s").col(0);
  const Eigen::VectorXd kp = h5.read_matrix(g + "/kappa_plus").col(0);
  const Eigen::VectorXd km = h5.read_matrix(g + "/kappa_minus").col(0);
  const Eigen::VectorXd flag = h5.read_matrix(g + "/shadowed").col(0);
  double shadowed = 0.0;
  int escapes = 0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const bool in = (kp(k) + km(k)) / 2.0 > 0.5;
    EXPECT_EQ(flag(k), in ? 1.0 : 0.0) << k;
    if (in && k + 1 < t.size()) shadowed += t(k + 1) - t(k);
    if (k > 0 && !in && (kp(k - 1) + km(k - 1)) / 2.0 > 0.5) ++escapes;
  }
  EXPECT_NEAR(h5.double_attribute(g, "shadowed_fraction"), shadowed / (t(t.size() - 1) - t(0)),
              1e-12);
  EXPECT_EQ(h5.int_attribute(g, "escapes"), escapes);
}

TEST_P(SpaceGameRun, SolvesWithSmallNashGapAndWritesMetrics) {
  const ShortRun& run = GetParam();
  const auto dir = test::scratch_directory();
  const std::string path = (dir / "run.h5").string();
  run_open_loop(run.scenario, run.config, {"duration_s=" + run.duration}, path);

  const Hdf5Reader h5(path);
  expect_certified(h5, 1e-4);
  for (const auto& m : run.metrics) {
    const Eigen::MatrixXd v = h5.read_matrix(m);
    EXPECT_EQ(v.rows(), h5.read_matrix("/agents/target/truth/t_s").rows()) << m;
    EXPECT_TRUE(v.allFinite()) << m;
  }
  if (run.scenario == "jamming")
    expect_jamming_story(h5);
  else
    expect_sun_blocking_story(h5);
  std::filesystem::remove_all(dir);
}

// The jamming game with its detection budget binding (P_bar 0.02 over 60 s)
// is a generalized Nash equilibrium with the budget as the jammer's private
// constraint: both players' relative Nash gaps at most 1e-6, the budget
// active with a positive multiplier. A Nash gap is about the stopping
// tolerances times the multipliers: at the shipped eps_opt (1e-5) the
// jammer's gap is 1.4e-6, at 1e-6 it is 2e-7.
TEST(JammingGame, ABindingBudgetIsAnEquilibriumCertifiedTo1e6) {
  const auto dir = test::scratch_directory();
  const std::string path = (dir / "run.h5").string();
  run_open_loop("jamming", "space_games.yaml",
                {"duration_s=60", "game.jamming.detection.p_bar=0.02", "falcon.eps_opt=1e-6"},
                path);

  const Hdf5Reader h5(path);
  expect_certified(h5, 1e-6);
  const Eigen::VectorXd mu = h5.read_matrix("/solver/private_multipliers").col(0);
  ASSERT_EQ(mu.size(), 1);
  EXPECT_GT(mu(0), 0.0);  // the budget binds
  const double p_det = h5.read_matrix("/metrics/jamming/p_det").bottomRows(1)(0, 0);
  EXPECT_NEAR(p_det, 0.02, 1e-3);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    ShippedGames, SpaceGameRun,
    ::testing::Values(
        ShortRun{"jamming",
                 "default.yaml",
                 "60",
                 {"/metrics/jamming/sinr", "/metrics/jamming/sinr_dB", "/metrics/jamming/p_det",
                  "/metrics/jamming/c_Tg", "/metrics/jamming/c_JT",
                  "/metrics/jamming/ground_pointing_departure_deg", "/metrics/jamming/range_m"}},
        ShortRun{"sun_blocking",
                 "space_games.yaml",
                 "60",
                 {"/metrics/sun_blocking/kappa_plus", "/metrics/sun_blocking/kappa_minus",
                  "/metrics/sun_blocking/shadowed", "/metrics/sun_blocking/panel_gain",
                  "/metrics/sun_blocking/p_gen_W", "/metrics/sun_blocking/p_net_W",
                  "/metrics/sun_blocking/state_of_charge"}}),
    [](const auto& info) { return info.param.scenario; });

}  // namespace
}  // namespace wolf

namespace wolf {
namespace {

// The shipped jamming game over half its pass: the jammer spends its whole
// detection budget (the integral constraint is active with a positive
// multiplier) and the SINR falls below 5 dB. The open-loop solve of this game
// does not converge (docs/results.md, "Receding-horizon convergence"): at
// 300 iterations the candidates' infeasibility still oscillates about
// eps_feas (4e-6 .. 1.1e-5, where it stops depends on rounding), so the test
// gives it 1000, where the plan is feasible to 1.2e-6.
TEST(JammingGame, DetectionBoundIsActiveInTheFalconSolution) {
  const std::string source = WOLF_SOURCE_DIR;
  const std::vector<Override> overrides = {parse_override("duration_s=300", 1),
                                           parse_override("falcon.nash_certificate=off", 2),
                                           parse_override("falcon.max_iterations=1000", 3)};
  const ScenarioSpec scenario = load_scenario(source + "/scenarios/jamming.yaml", overrides);
  const ConfigSpec config = load_config(source + "/configs/space_games.yaml", overrides);
  const auto dir = test::scratch_directory();
  const std::string path = (dir / "run.h5").string();
  const RunReport report = run_falcon(scenario, config, {path, 0});

  const Hdf5Reader h5(path);
  EXPECT_LT(h5.double_attribute("/solver/summary", "final_infeasibility"), 1e-5);
  const Eigen::MatrixXd sinr_db = h5.read_matrix("/metrics/jamming/sinr_dB");
  EXPECT_LT(sinr_db.minCoeff(), 5.0);
  // The plan's budget row: value ~ 0 and a positive multiplier.
  const Eigen::VectorXd rows = h5.read_matrix("/solver/private_multipliers").col(0);
  ASSERT_EQ(rows.size(), 1);
  EXPECT_GT(rows(0), 0.0);
  double p_bar = NAN;  // the jamming section's, after the keep-out's
  for (const auto& section : scenario.game->sections)
    if (const auto* jamming = dynamic_cast<const JammingSection*>(section.get()))
      p_bar = jamming->params.detection_bound;
  ASSERT_TRUE(std::isfinite(p_bar));
  const double p_det = h5.read_matrix("/metrics/jamming/p_det").bottomRows(1)(0, 0);
  EXPECT_NEAR(p_det, p_bar, 0.02) << report.summary;
  // The truth accounting reads the budget off the integrated intensity (not
  // a quadrature of the sampled rate, which is off by ~1e-5 here).
  const std::vector<std::string> names =
      h5.string_list_attribute("/metrics/constraints", "constraints");
  const auto row = std::find(names.begin(), names.end(), "detection_budget") - names.begin();
  ASSERT_LT(row, static_cast<long>(names.size()));
  const Eigen::MatrixXd table = h5.read_matrix("/metrics/constraints");
  const double lambda_max = h5.read_matrix("/metrics/jamming/lambda_detection").maxCoeff();
  const double bound = -std::log(1.0 - p_bar);
  EXPECT_NEAR(table(row, 0), bound - lambda_max, 1e-12);
  EXPECT_EQ(table(row, 1), lambda_max > bound ? 1.0 : 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wolf
