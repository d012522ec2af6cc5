// --mode falcon-rh: without disturbance and with a look-ahead reaching the
// end, re-solving from the measured state reproduces the single open-loop
// solve (open-loop Nash equilibria are time-consistent along their path);
// with a short look-ahead every step is recorded.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/scratch_directory.hpp"
#include "wolf/core/error.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/scenario/scenario.hpp"

namespace wolf {
namespace {

class RecedingHorizon : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::scratch_directory(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
  const std::string source_ = WOLF_SOURCE_DIR;
};

TEST_F(RecedingHorizon, ReproducesTheSingleSolveWhereTheHorizonsCoincide) {
  const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/lq_game.yaml", {});
  const std::vector<Override> rh = {parse_override("receding_horizon.horizon_s=5", 1),
                                    parse_override("receding_horizon.replan_interval_s=1", 2),
                                    parse_override("output.dt_s=0.25", 3)};
  const ConfigSpec config = load_config(source_ + "/configs/ground_truth.yaml", rh);
  run_receding_horizon(scenario, config, {path("rh.h5"), 0});
  run_falcon(scenario, config, {path("single.h5"), 0});
  const Hdf5Reader a(path("rh.h5")), b(path("single.h5"));
  for (const std::string agent : {"pursuer", "evader"}) {
    const Eigen::MatrixXd ua = a.read_matrix("/agents/" + agent + "/truth/u");
    const Eigen::MatrixXd ub = b.read_matrix("/agents/" + agent + "/truth/u");
    ASSERT_EQ(ua.rows(), ub.rows());
    EXPECT_LT((ua - ub).cwiseAbs().maxCoeff(), 1e-6 * ub.cwiseAbs().maxCoeff()) << agent;
    EXPECT_LT((a.read_matrix("/agents/" + agent + "/truth/x") -
               b.read_matrix("/agents/" + agent + "/truth/x"))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6)
        << agent;
  }
  const Eigen::MatrixXd steps = a.read_matrix("/solver/steps");
  ASSERT_EQ(steps.rows(), 5);
  for (Eigen::Index j = 0; j < steps.rows(); ++j) {
    EXPECT_DOUBLE_EQ(steps(j, 0), static_cast<double>(j));  // replan times
    EXPECT_EQ(steps(j, 4), 0.0);                            // converged
    EXPECT_EQ(steps(j, 6), 0.0);                            // no fallback
  }
  EXPECT_EQ(a.string_attribute("/", "mode"), "falcon-rh");
}

TEST_F(RecedingHorizon, ShortLookAheadOnTheCrossingGame) {
  const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/crossing_game.yaml", {});
  const ConfigSpec config =
      load_config(std::nullopt, {parse_override("receding_horizon.horizon_s=3", 1),
                                 parse_override("receding_horizon.replan_interval_s=1", 2)});
  const RunReport report = run_receding_horizon(scenario, config, {path("crossing.h5"), 0});
  EXPECT_NE(report.summary.find("falcon-rh: 10 steps"), std::string::npos) << report.summary;
  const Hdf5Reader h5(path("crossing.h5"));
  EXPECT_EQ(h5.read_matrix("/solver/steps").rows(), 10);
  EXPECT_EQ(h5.read_matrix("/agents/a/truth/t_s").rows(), 11);
  EXPECT_EQ(h5.int_attribute("/", "complete"), 1);
  EXPECT_EQ(h5.int_attribute("/solver/summary", "steps_beyond_flyable_plans"), 0);
  EXPECT_EQ(report.summary.find("past the look-ahead"), std::string::npos) << report.summary;
}

// One SCP iteration per step leaves every step short of the dynamics: every
// step flies a fallback, none covered by a solved plan, and the run says so.
TEST_F(RecedingHorizon, ReportsFallbacksThatNoSolvedPlanCovered) {
  const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/crossing_game.yaml", {});
  const ConfigSpec config =
      load_config(std::nullopt, {parse_override("receding_horizon.horizon_s=3", 1),
                                 parse_override("receding_horizon.replan_interval_s=1", 2),
                                 parse_override("falcon.max_iterations=1", 3)});
  const RunReport report = run_receding_horizon(scenario, config, {path("stale.h5"), 0});
  EXPECT_NE(report.summary.find("10 fallbacks"), std::string::npos) << report.summary;
  EXPECT_NE(report.summary.find("warning: 10 steps (the first at t = 0 s) flew a fallback past "
                                "the look-ahead of the last flyable plan"),
            std::string::npos)
      << report.summary;
  const Hdf5Reader h5(path("stale.h5"));
  EXPECT_EQ(h5.int_attribute("/solver/summary", "steps_beyond_flyable_plans"), 10);
}

// A truth simulation that fails while a fallback flies says so, with the
// steps flown past the last flyable plan (here every step: none converges).
TEST_F(RecedingHorizon, ATruthFailureUnderAFallbackNamesTheUncoveredSteps) {
  const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/crossing_game.yaml", {});
  const ConfigSpec config =
      load_config(std::nullopt, {parse_override("receding_horizon.horizon_s=3", 1),
                                 parse_override("receding_horizon.replan_interval_s=1", 2),
                                 parse_override("falcon.max_iterations=1", 3),
                                 parse_override("integrator.max_steps=1", 4)});
  try {
    run_receding_horizon(scenario, config, {path("failed.h5"), 0});
    FAIL() << "expected the truth simulation to fail";
  } catch (const RunError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("truth propagation failed"), std::string::npos) << what;
    EXPECT_NE(what.find("(in the step at t = 0 s, which flew a fallback; 1 steps so far (the "
                        "first at t = 0 s) flew past the last flyable plan's look-ahead, covered "
                        "by no solved plan)"),
              std::string::npos)
        << what;
  }
  EXPECT_FALSE(std::filesystem::exists(path("failed.h5")));
}

TEST_F(RecedingHorizon, IntervalsMustBeWholeKnots) {
  const ScenarioSpec scenario = load_scenario(source_ + "/scenarios/lq_game.yaml", {});
  const ConfigSpec config =
      load_config(std::nullopt, {parse_override("receding_horizon.replan_interval_s=0.3", 1)});
  EXPECT_THROW(run_receding_horizon(scenario, config, {path("x.h5"), 0}), InputError);
}

}  // namespace
}  // namespace wolf

namespace wolf {
namespace {

// The shipped crossing game states the keep-out's continuous-time tolerance
// as a depth (5 cm): the open-loop plan flown on the truth enters the
// keep-out between the knots by no more, and the accounting sees that dip at
// the default output spacing (1 s, where the recorded samples miss it): its
// check grid (output.check_dt_s) finds what a 0.01 s output finds.
TEST(ConstraintAccounting, SeesTheDipBetweenRecordedSamplesWithinTheStatedDepth) {
  const std::string source = WOLF_SOURCE_DIR;
  const auto dir = test::scratch_directory();
  auto run = [&](const std::vector<std::string>& sets, const std::string& name) {
    std::vector<Override> o;
    for (std::size_t j = 0; j < sets.size(); ++j)
      o.push_back(parse_override(sets[j], static_cast<int>(j) + 1));
    const ScenarioSpec scenario = load_scenario(source + "/scenarios/crossing_game.yaml", o);
    const ConfigSpec config = load_config(std::nullopt, o);
    const std::string path = (dir / name).string();
    run_falcon(scenario, config, {path, 0});
    return path;
  };
  const Hdf5Reader coarse(run({"falcon.nash_certificate=off"}, "coarse.h5"));
  const Hdf5Reader fine(run(
      {"falcon.nash_certificate=off", "output.dt_s=0.01", "output.check_dt_s=0.01"}, "fine.h5"));
  const double depth = 0.05;
  const double margin = coarse.read_matrix("/metrics/constraints")(0, 0);
  EXPECT_LT(margin, 0.0);     // the plan dips between knots
  EXPECT_GT(margin, -depth);  // by less than the stated depth
  EXPECT_NEAR(margin, fine.read_matrix("/metrics/constraints")(0, 0), 1e-3);
  EXPECT_EQ(coarse.read_matrix("/metrics/constraints")(0, 1), 1.0);  // and counts it
  // The recorded 1 s samples alone miss the dip.
  const Eigen::MatrixXd a = coarse.read_matrix("/agents/a/truth/x"),
                        b = coarse.read_matrix("/agents/b/truth/x");
  EXPECT_GT((a.leftCols(2) - b.leftCols(2)).rowwise().norm().minCoeff() - 1.0, margin + 0.02);
  std::filesystem::remove_all(dir);
}

// /metrics/constraints: the keep-out's worst margin is the smallest
// separation on the recorded truth minus the radius.
TEST(ConstraintAccounting, KeepOutMarginOnTheTruthSamples) {
  const std::string source = WOLF_SOURCE_DIR;
  const ScenarioSpec scenario = load_scenario(source + "/scenarios/crossing_game.yaml", {});
  const ConfigSpec config = load_config(std::nullopt, {parse_override("output.dt_s=0.01", 1)});
  const auto dir = test::scratch_directory();
  const std::string path = (dir / "run.h5").string();
  run_falcon(scenario, config, {path, 0});
  const Hdf5Reader h5(path);
  const Eigen::MatrixXd a = h5.read_matrix("/agents/a/truth/x"),
                        b = h5.read_matrix("/agents/b/truth/x");
  const double min_separation = (a.leftCols(2) - b.leftCols(2)).rowwise().norm().minCoeff();
  const Eigen::MatrixXd table = h5.read_matrix("/metrics/constraints");
  // The keep-out, then each double integrator's acceleration limit.
  ASSERT_EQ(table.rows(), 3);
  ASSERT_EQ(table.cols(), 4);
  EXPECT_NEAR(table(0, 0), min_separation - 1.0, 1e-12);
  // Violated beyond the integrator's tolerance only (10 (rtol |c| + atol)).
  EXPECT_GT(table(0, 3), 0.0);
  EXPECT_LT(table(0, 3), 1e-6);
  EXPECT_EQ(table(0, 1), table(0, 0) < -table(0, 3) ? 1.0 : 0.0);
  EXPECT_EQ(h5.string_list_attribute("/metrics/constraints", "constraints"),
            (std::vector<std::string>{"keep_out_a_b", "accel_bound_a", "accel_bound_b"}));
  // The plan's accelerations on the truth, no disturbance: the limit 2 m/s^2.
  const Eigen::MatrixXd u_a = h5.read_matrix("/agents/a/truth/u");
  EXPECT_NEAR(table(1, 0), 2.0 - u_a.rowwise().norm().maxCoeff(), 1e-12);
  EXPECT_GE(table(1, 0), -table(1, 3));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wolf
