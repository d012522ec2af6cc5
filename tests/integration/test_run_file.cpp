// A propagation run end to end: the HDF5 file read back equals the truth
// simulation, carries the documented attributes, and a failed run leaves no
// file behind.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>

#include "../support/scratch_directory.hpp"
#include "wolf/core/error.hpp"
#include "wolf/core/version.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/build_agents.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/scenario/scenario.hpp"

namespace wolf {
namespace {

const char* kScenario = R"(name: roundtrip
duration_s: 20.5
chief:
  semi_major_axis_m: 6878137.0
  eccentricity: 0.01
agents:
  - name: sc
    model: spacecraft
    mass_kg: 50.0
    inertia_kg_m2: [[5, 0, 0], [0, 6, 0], [0, 0, 4]]
    thrust_max_N: 1.0
    torque_max_N_m: 0.1
    initial_state:
      r_DC_H_m: [10.0, -20.0, 5.0]
      v_DC_H_m_s: [0.01, 0.0, -0.02]
      sigma_BN: [0.1, 0.2, -0.1]
      omega_BN_B_rad_s: [0.01, 0.0, 0.02]
    schedule:
      - {t_start_s: 2.0, t_end_s: 7.5, thrust_H_N: [0.5, 0.0, 0.0], torque_B_N_m: [0.0, 0.05, 0.0]}
  - name: di
    model: double_integrator
    dim: 2
    initial_state: {position_m: [1.0, 2.0], velocity_m_s: [0.0, -1.0]}
    schedule:
      - {t_start_s: 0.0, t_end_s: 4.0, accel_m_s2: [0.1, 0.2]}
)";

class RunFile : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::scratch_directory(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(RunFile, RoundTripMatchesTheTruthSimulation) {
  const ScenarioSpec scenario = load_scenario_text(kScenario, "roundtrip.yaml", {});
  const ConfigSpec config = load_config(std::nullopt, {parse_override("output.dt_s=0.5", 1)});
  const std::string path = (dir_ / "run.h5").string();
  run_propagation(scenario, config, {path, 1234});

  // Independent propagation of the same scenario.
  const BuiltScenario built = build_scenario(scenario);
  std::vector<TruthAgent> agents;
  for (const auto& a : built.agents)
    agents.push_back({a.model.get(), a.schedule.get(), nullptr, a.x0});
  const TruthResult truth = simulate_truth(agents, 0.0, 20.5, 0.5, config.integrator);

  const Hdf5Reader h5(path);
  EXPECT_EQ(h5.int_attribute("/", "complete"), 1);
  EXPECT_EQ(h5.int_attribute("/", "schema_version"), kSchemaVersion);
  EXPECT_EQ(h5.int_attribute("/", "seed"), 1234);
  EXPECT_EQ(h5.string_attribute("/", "mode"), "propagate");
  EXPECT_EQ(h5.string_attribute("/", "wolf_version"), kVersion);
  EXPECT_EQ(h5.string_attribute("/", "scenario_yaml"), scenario.effective_yaml);
  EXPECT_EQ(h5.string_attribute("/", "config_yaml"), config.effective_yaml);
  EXPECT_NE(config.effective_yaml.find("dt_s: 0.5"), std::string::npos);

  const Eigen::MatrixXd t = h5.read_matrix("/agents/sc/truth/t_s");
  ASSERT_EQ(t.rows(), 42);  // 0, 0.5, ..., 20.0, 20.5
  EXPECT_EQ(t(41, 0), 20.5);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string base = "/agents/" + built.agents[i].name + "/truth/";
    EXPECT_EQ(h5.read_matrix(base + "x"), truth.agents[i].x);
    EXPECT_EQ(h5.read_matrix(base + "u"), truth.agents[i].u);
    EXPECT_EQ(h5.read_matrix(base + "d"), truth.agents[i].d);
    EXPECT_EQ(h5.string_list_attribute(base + "x", "columns"),
              built.agents[i].model->state_layout().column_names());
    EXPECT_EQ(h5.string_list_attribute(base + "u", "units"),
              built.agents[i].model->control_layout().column_units());
  }
  EXPECT_EQ(h5.string_attribute("/agents/di", "model"), "double_integrator");
  const Eigen::MatrixXd r_chief = h5.read_matrix("/chief/r_CN_N_m");
  EXPECT_EQ(r_chief.rows(), 42);
  EXPECT_NEAR(r_chief.row(0).norm(), 6878137.0 * 0.99, 1.0);  // starts at periapsis
  EXPECT_FALSE(h5.exists("/agents/missing/truth"));
  EXPECT_TRUE(h5.exists("/agents/sc/truth/x"));
}

TEST_F(RunFile, FailedRunLeavesNoFile) {
  const ScenarioSpec scenario = load_scenario_text(kScenario, "roundtrip.yaml", {});
  const ConfigSpec config = load_config(std::nullopt, {parse_override("integrator.max_steps=2", 1),
                                                       parse_override("output.dt_s=20", 2)});
  const std::string path = (dir_ / "run.h5").string();
  EXPECT_THROW(run_propagation(scenario, config, {path, 0}), RunError);
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

TEST_F(RunFile, UnwritableOutputIsAnInputError) {
  EXPECT_THROW(check_output_writable((dir_ / "no_such_dir" / "run.h5").string()), InputError);
  EXPECT_THROW(check_output_writable(dir_.string()), InputError);
  EXPECT_NO_THROW(check_output_writable((dir_ / "run.h5").string()));
}

// SIGTERM and SIGINT while a result file is written remove its temporary
// and exit with 128 + the signal; nothing is left under any name.
TEST_F(RunFile, ASignalDuringTheWriteRemovesTheTemporary) {
  const std::string target = (dir_ / "interrupted.h5").string();
  for (const int signal : {SIGTERM, SIGINT}) {
    EXPECT_EXIT(
        {
          install_interrupt_cleanup();
          AtomicOutputPath output(target);
          std::FILE* f = std::fopen(output.temporary().c_str(), "w");
          std::fputs("partial", f);
          std::fclose(f);
          std::raise(signal);
        },
        ::testing::ExitedWithCode(128 + signal), "");
    for (const auto& entry : std::filesystem::directory_iterator(dir_))
      EXPECT_EQ(entry.path().filename().string().rfind("interrupted.h5", 0), std::string::npos)
          << entry.path();
  }
}

}  // namespace
}  // namespace wolf
