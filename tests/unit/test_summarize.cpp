// `wolf summarize` statistics against hand-computed values on synthetic
// result files and a manifest with a failed run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>

#include "../support/scratch_directory.hpp"
#include "wolf/core/error.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/summarize.hpp"

namespace wolf {
namespace {

// /solver/steps with the column names a receding-horizon run writes.
void write_named_steps(Hdf5Writer& h5, const Eigen::MatrixXd& steps) {
  h5.write_matrix("/solver/steps", steps);
  h5.set_attribute(
      "/solver/steps", "columns",
      std::vector<std::string>{"t_s", "scp_iterations", "ipopt_iterations", "wall_time_s", "status",
                               "infeasibility", "fallback", "nash_gap_relative", "borrowed"});
}

class Summarize : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest runs the tests of this file in parallel.
    dir_ = test::scratch_directory();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // A falcon run: constraint table with the given violation flag, SCP
  // iterations and solve time, and a jamming SINR profile.
  std::string falcon_file(int index, bool violated, int iterations, double time_s,
                          const Eigen::VectorXd& sinr_dB, double p_det_final) {
    const std::string path = (dir_ / ("run_" + std::to_string(index) + ".h5")).string();
    Hdf5Writer h5(path);
    h5.set_attribute("/", "mode", std::string("falcon"));
    h5.set_attribute("/", "complete", static_cast<std::int64_t>(1));
    h5.create_group("/run");  // what every run's file has
    h5.create_group("/agents");
    Eigen::MatrixXd table(2, 3);
    table << 5.0, 0.0, NAN, (violated ? -0.2 : 0.1), (violated ? 1.0 : 0.0), 12.0;
    h5.write_matrix("/metrics/constraints", table);
    h5.set_attribute("/metrics/constraints", "constraints",
                     std::vector<std::string>{"keep_out_a_b", "budget"});
    h5.create_group("/solver/summary");
    h5.set_attribute("/solver/summary", "iterations", static_cast<std::int64_t>(iterations));
    h5.set_attribute("/solver/summary", "total_time_s", time_s);
    h5.write_vector("/metrics/jamming/sinr_dB", sinr_dB);
    Eigen::VectorXd p(sinr_dB.size());
    p.setLinSpaced(0.0, p_det_final);
    h5.write_vector("/metrics/jamming/p_det", p);
    h5.close();
    return path;
  }
  std::filesystem::path dir_;
};

// Damaged or forged result files count as failed runs, once each, whatever
// their datasets' shapes: never a crash, an out-of-bounds read or a success.
TEST_F(Summarize, DamagedFilesAreFailedRunsNotCrashes) {
  auto file = [&](const std::string& name, const std::function<void(Hdf5Writer&)>& fill) {
    const std::string path = (dir_ / name).string();
    Hdf5Writer h5(path);
    h5.set_attribute("/", "mode", std::string("wolf"));
    h5.set_attribute("/", "complete", static_cast<std::int64_t>(1));
    fill(h5);
    h5.close();
    return path;
  };
  auto run = [](Hdf5Writer& h5) {
    h5.create_group("/run");
    h5.create_group("/agents");
  };
  const std::vector<std::string> damaged = {
      file("only_flags.h5", [](Hdf5Writer&) {}),
      file("empty_p_det.h5",
           [&](Hdf5Writer& h5) {
             run(h5);
             h5.write_vector("/metrics/jamming/sinr_dB", Eigen::VectorXd::Constant(3, 1.0));
             h5.write_vector("/metrics/jamming/p_det", Eigen::VectorXd(0));
           }),
      file("empty_utilisation.h5",
           [&](Hdf5Writer& h5) {
             run(h5);
             h5.write_matrix("/metrics/tube/worst_utilisation", Eigen::MatrixXd(0, 2));
           }),
      file("narrow_steps.h5",
           [&](Hdf5Writer& h5) {
             run(h5);
             h5.write_matrix("/solver/steps", Eigen::MatrixXd::Ones(200000, 1));
           }),
      file("narrow_constraints.h5",
           [&](Hdf5Writer& h5) {
             run(h5);
             h5.write_matrix("/metrics/constraints", Eigen::MatrixXd::Ones(2, 1));
           }),
      file("unnamed_constraints.h5",
           [&](Hdf5Writer& h5) {
             run(h5);
             h5.write_matrix("/metrics/constraints", Eigen::MatrixXd::Ones(2, 4));
             h5.set_attribute("/metrics/constraints", "constraints",
                              std::vector<std::string>{"one"});
           }),
      file("unnamed_steps.h5",
           [&](Hdf5Writer& h5) {
             run(h5);
             h5.write_matrix("/solver/steps", Eigen::MatrixXd::Ones(2, 9));
           }),
      file("names_beyond_the_steps.h5",
           [&](Hdf5Writer& h5) {
             run(h5);
             write_named_steps(h5, Eigen::MatrixXd::Ones(2, 3));
           }),
      file("more_uncovered_than_steps.h5", [&](Hdf5Writer& h5) {
        run(h5);
        write_named_steps(h5, Eigen::MatrixXd::Ones(2, 9));
        h5.create_group("/solver/summary");
        h5.set_attribute("/solver/summary", "steps_beyond_flyable_plans",
                         static_cast<std::int64_t>(3));
      })};
  for (const std::string& path : damaged) {
    const std::vector<ModeSummary> s = summarize_runs({path});
    ASSERT_EQ(s.size(), 1u) << path;
    EXPECT_EQ(s[0].runs, 1) << path;
    EXPECT_EQ(s[0].failures, 1) << path;
    EXPECT_EQ(s[0].accounted, 0) << path;
    EXPECT_TRUE(s[0].scp_iterations.empty()) << path;
  }
  // A mode name that needs escaping stays valid JSON.
  const std::string quoted = file("quoted.h5", [&](Hdf5Writer& h5) {
    run(h5);
    h5.set_attribute("/", "mode", std::string("w\"o\\lf\n"));
  });
  const std::string json = format_summary_json(summarize_runs({quoted}));
  EXPECT_NE(json.find(R"("mode": "w\"o\\lf\u000a")"), std::string::npos) << json;
  // A malformed manifest line is a located error, not skipped.
  const std::string manifest = (dir_ / "manifest.csv").string();
  std::ofstream(manifest) << "index,seed,mode,status,path,wall_time_s\n"
                          << "0,7,wolf,ok\n";
  try {
    summarize_runs({manifest});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.csv:2:1"), std::string::npos) << e.what();
  }
}

TEST_F(Summarize, StatisticsMatchHandComputedValues) {
  const std::string a = falcon_file(0, true, 10, 1.0, Eigen::Vector3d(2.0, 4.0, 6.0), 0.1);
  const std::string b = falcon_file(1, false, 20, 3.0, Eigen::Vector3d(1.0, 1.0, 1.0), 0.2);
  const std::string c = falcon_file(2, false, 30, 2.0, Eigen::Vector3d(5.0, 9.0, 10.0), 0.3);
  const std::string manifest = (dir_ / "manifest.csv").string();
  std::ofstream(manifest) << "index,seed,mode,status,path,wall_time_s\n"
                          << "0,7,falcon,ok," << a << ",1.0\n"
                          << "1,8,falcon,ok," << b << ",1.0\n"
                          << "2,9,falcon,ok," << c << ",1.0\n"
                          << "3,10,falcon,failed," << (dir_ / "run_3.h5").string() << ",0.5\n";
  const std::vector<ModeSummary> s = summarize_runs({manifest});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].mode, "falcon");
  EXPECT_EQ(s[0].runs, 4);
  EXPECT_EQ(s[0].failures, 1);
  EXPECT_EQ(s[0].accounted, 3);
  EXPECT_EQ(s[0].violations, 1);
  // Wilson 95 % for 1 of 3: centre (p + z^2/2n) / (1 + z^2/n), by hand 0.0615 .. 0.7923.
  EXPECT_NEAR(s[0].violation_ci.low, 0.0615, 5e-4);
  EXPECT_NEAR(s[0].violation_ci.high, 0.7923, 5e-4);
  EXPECT_DOUBLE_EQ(percentile(s[0].scp_iterations, 0.5), 20.0);
  EXPECT_DOUBLE_EQ(percentile(s[0].scp_iterations, 0.9), 28.0);  // 20 + 0.8 (30 - 20)
  EXPECT_DOUBLE_EQ(percentile(s[0].step_times_s, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(percentile(s[0].games.at("jamming").at("sinr_min_dB"), 0.5),
                   2.0);  // mins 2, 1, 5
  EXPECT_DOUBLE_EQ(percentile(s[0].games.at("jamming").at("sinr_mean_dB"), 0.5),
                   4.0);  // means 4, 1, 8
  EXPECT_DOUBLE_EQ(percentile(s[0].games.at("jamming").at("final_p_det"), 0.5), 0.2);
  // The one violation, by constraint: run a's budget row, margin -0.2.
  ASSERT_EQ(s[0].violated_margins.size(), 1u);
  EXPECT_EQ(s[0].violated_margins.at("budget"), std::vector<double>{-0.2});
  const std::string json = format_summary_json(s);
  EXPECT_NE(json.find("\"violations\": 1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"violations_by_constraint\": {\"budget\": {\"runs\": 1, "
                      "\"worst_margin\": -0.2"),
            std::string::npos)
      << json;
  EXPECT_NE(format_summary_text(s).find("budget: 1 runs, worst margin -0.2"), std::string::npos);
  EXPECT_NE(json.find("\"failures\": 1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"fallbacks\": null"), std::string::npos) << json;
  EXPECT_EQ(format_summary_text(s).find("fallbacks:"), std::string::npos);
  EXPECT_NE(format_summary_text(s).find("1 of 3 (33.3 %"), std::string::npos);
}

// Fallbacks per receding-horizon run from /solver/steps' flag, and the steps
// flown past the last flyable plan from /solver/summary (a file written
// before that count existed adds none).
TEST_F(Summarize, CountsFallbacksAndTheStepsNoSolvedPlanCovered) {
  auto wolf_file = [&](int index, const std::vector<double>& fallback,
                       std::optional<std::int64_t> uncovered) {
    const std::string path = (dir_ / ("wolf_" + std::to_string(index) + ".h5")).string();
    Hdf5Writer h5(path);
    h5.set_attribute("/", "mode", std::string("wolf"));
    h5.set_attribute("/", "complete", static_cast<std::int64_t>(1));
    h5.create_group("/run");
    h5.create_group("/agents");
    Eigen::MatrixXd steps = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(fallback.size()), 9);
    for (std::size_t k = 0; k < fallback.size(); ++k) {
      steps(static_cast<Eigen::Index>(k), 0) = 10.0 * static_cast<double>(k);
      steps(static_cast<Eigen::Index>(k), 1) = 5.0;
      steps(static_cast<Eigen::Index>(k), 6) = fallback[k];
    }
    write_named_steps(h5, steps);
    h5.create_group("/solver/summary");
    if (uncovered) h5.set_attribute("/solver/summary", "steps_beyond_flyable_plans", *uncovered);
    h5.close();
    return path;
  };
  const std::vector<ModeSummary> s =
      summarize_runs({wolf_file(0, {0, 1, 1, 1, 0}, 1), wolf_file(1, {0, 0, 0, 0, 0}, 0),
                      wolf_file(2, {1, 0, 0, 0, 0}, std::nullopt)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].failures, 0);
  EXPECT_EQ(s[0].receding_horizon_runs, 3);
  EXPECT_EQ(s[0].fallback_steps, 4);
  EXPECT_EQ(s[0].runs_with_fallbacks, 2);
  EXPECT_EQ(s[0].uncovered_steps, 1);
  EXPECT_EQ(s[0].runs_with_uncovered_steps, 1);
  EXPECT_NE(format_summary_text(s).find("fallbacks: 4 steps in 2 of 3 runs; flown past the last "
                                        "flyable plan: 1 steps in 1 runs"),
            std::string::npos)
      << format_summary_text(s);
  const std::string json = format_summary_json(s);
  EXPECT_NE(json.find("\"fallbacks\": {\"steps\": 4, \"runs\": 2, "
                      "\"steps_beyond_flyable_plans\": 1, "
                      "\"runs_with_steps_beyond_flyable_plans\": 1}"),
            std::string::npos)
      << json;
}

TEST_F(Summarize, MissingInputIsAnInputError) {
  EXPECT_THROW(summarize_runs({(dir_ / "none.h5").string()}), InputError);
  const std::string bad = (dir_ / "bad.csv").string();
  std::ofstream(bad) << "not,a,manifest\n";
  EXPECT_THROW(summarize_runs({bad}), InputError);
}

TEST(Statistics, PercentileAndWilsonEdgeCases) {
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0}, 0.25), 1.25);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
  const Interval none = wilson_interval(0, 50);
  EXPECT_NEAR(none.low, 0.0, 1e-15);     // zero up to roundoff
  EXPECT_NEAR(none.high, 0.0714, 5e-4);  // 0 of 50: z^2 / (n + z^2)
  EXPECT_THROW(wilson_interval(1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace wolf
