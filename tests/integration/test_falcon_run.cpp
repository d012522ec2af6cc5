// `wolf run --mode falcon` end to end on the shipped LQ game: the plan in the
// HDF5 file reproduces the stacked-KKT open-loop Nash equilibrium, and the
// file carries the solver records.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/lq_games.hpp"
#include "../support/scratch_directory.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/scenario/scenario.hpp"

#ifndef WOLF_SOURCE_DIR
#error "WOLF_SOURCE_DIR must be defined"
#endif

namespace wolf {
namespace {

TEST(FalconRun, ShippedLqGameReproducesTheStackedKktEquilibrium) {
  const std::string source = WOLF_SOURCE_DIR;
  const ScenarioSpec scenario = load_scenario(source + "/scenarios/lq_game.yaml", {});
  const ConfigSpec config = load_config(source + "/configs/ground_truth.yaml", {});
  const auto dir = test::scratch_directory();
  const std::string path = (dir / "lq.h5").string();
  run_falcon(scenario, config, {path, 0});

  std::vector<test::LqPlayer> players;
  for (const auto& a : scenario.agents)
    players.push_back(
        {a.A, a.B, a.costs[0].Q, a.costs[0].R, a.costs[0].Qf, a.x0, a.costs[0].x_ref});
  const int K = static_cast<int>(std::lround(scenario.duration_s / scenario.game->dt_s));
  const Eigen::MatrixXd U_ref = test::lq_nash_controls(players, K, scenario.game->dt_s);

  const Hdf5Reader h5(path);
  Eigen::MatrixXd U(2, K);
  U.row(0) = h5.read_matrix("/agents/pursuer/plan/u").col(0).transpose();
  U.row(1) = h5.read_matrix("/agents/evader/plan/u").col(0).transpose();
  EXPECT_LT((U - U_ref).norm(), 1e-6 * U_ref.norm()) << "plan\n" << U << "\nKKT\n" << U_ref;
  EXPECT_EQ(h5.string_attribute("/solver/summary", "status"), "converged");
  EXPECT_EQ(h5.string_attribute("/", "mode"), "falcon");
  const Eigen::MatrixXd gaps = h5.read_matrix("/solver/nash_gap");
  EXPECT_EQ(gaps.rows(), 2);
  EXPECT_LT(gaps.col(3).cwiseAbs().maxCoeff(), 1e-5);  // relative Nash gap
  EXPECT_GT(h5.read_matrix("/solver/iterations").rows(), 1);
  std::filesystem::remove_all(dir);
}

// The best-response iteration from an unconverged plan (two SCP iterations)
// on the same game: it certifies the equilibrium, and the file records each
// move and the outcome.
TEST(FalconRun, BestResponsesFromAnUnconvergedPlanAreRecorded) {
  const std::string source = WOLF_SOURCE_DIR;
  const ScenarioSpec scenario = load_scenario(source + "/scenarios/lq_game.yaml", {});
  const ConfigSpec config = load_config(source + "/configs/ground_truth.yaml",
                                        {parse_override("falcon.max_iterations=2", 1),
                                         parse_override("falcon.best_response_rounds=20", 2)});
  const auto dir = test::scratch_directory();
  const std::string path = (dir / "lq.h5").string();
  const std::string summary = run_falcon(scenario, config, {path, 0}).summary;
  EXPECT_NE(summary.find("best responses from the plan: certified after"), std::string::npos)
      << summary;

  const Hdf5Reader h5(path);
  EXPECT_EQ(h5.string_attribute("/solver/summary", "status"), "max_iterations");
  EXPECT_GT(h5.read_matrix("/solver/nash_gap").col(3).maxCoeff(), 1e-6) << "unconverged plan";
  const Eigen::MatrixXd moves = h5.read_matrix("/solver/best_responses");
  EXPECT_EQ(h5.string_attribute("/solver/best_responses", "outcome"), "certified");
  ASSERT_GE(moves.rows(), 1);
  ASSERT_EQ(moves.cols(), 5);  // player, its gap, two costs, largest gap after
  EXPECT_GT(moves(0, 1), 1e-6);
  EXPECT_LE(moves(moves.rows() - 1, 4), 1e-6);
  for (Eigen::Index j = 0; j < moves.rows(); ++j)
    EXPECT_TRUE(moves(j, 0) == 0.0 || moves(j, 0) == 1.0) << moves;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wolf
