// Every key of every shipped scenario and config, replaced through `--set`
// by values a hostile but fair user would try (nothing, text, zero, negative,
// huge, NaN, a sequence, a mapping, a tag, a complex key): loading and the
// validation of the scenario's mode either accept the input or throw one
// InputError whose diagnostics are all located (FILE:LINE:COL or
// --set[i]:1:COL). Any other exception or a crash fails the test with the
// case that caused it.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "wolf/runner/game_run.hpp"
#include "wolf/scenario/scenario.hpp"

#ifndef WOLF_SOURCE_DIR
#error "WOLF_SOURCE_DIR must be defined"
#endif

namespace wolf {
namespace {

const std::vector<std::string> kHostileValues = {"",
                                                 "x",
                                                 "0",
                                                 "-1",
                                                 "1e308",
                                                 "-1e308",
                                                 ".nan",
                                                 "[]",
                                                 "{}",
                                                 "[1, 2]",
                                                 "[[1], [2, 3]]",
                                                 "!evil 1",
                                                 "{[a, b]: 1}",
                                                 "\"a\\nb\""};

// Every key path of a YAML tree ("game.jamming.detection.p_bar",
// "agents[1].cost[0].weights[3]"), interior nodes included.
std::vector<std::string> key_paths(const YAML::Node& node, const std::string& prefix = "") {
  std::vector<std::string> paths;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string path =
          prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
      paths.push_back(path);
      for (auto& p : key_paths(kv.second, path)) paths.push_back(std::move(p));
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string path = prefix + "[" + std::to_string(i) + "]";
      paths.push_back(path);
      for (auto& p : key_paths(node[i], path)) paths.push_back(std::move(p));
    }
  }
  return paths;
}

struct Case {
  std::string scenario, config, mode;
};

class HostileInputs : public ::testing::TestWithParam<Case> {};

TEST_P(HostileInputs, AreAcceptedOrRefusedWithLocatedErrors) {
  const std::string source = WOLF_SOURCE_DIR;
  const Case& c = GetParam();
  const std::string scenario_file = source + "/scenarios/" + c.scenario;
  const std::string config_file = source + "/configs/" + c.config;
  std::vector<std::string> paths = key_paths(YAML::LoadFile(scenario_file));
  for (auto& p : key_paths(YAML::LoadFile(config_file))) paths.push_back(std::move(p));

  // The shipped input itself is valid (so refusals below are the values').
  validate_run(load_scenario(scenario_file, {}), load_config(config_file, {}), c.mode);
  int refused = 0, accepted = 0;
  for (const std::string& path : paths) {
    int refused_here = 0;
    for (const std::string& value : kHostileValues) {
      const std::string argument = path + "=" + value;
      SCOPED_TRACE("--set '" + argument + "'");
      try {
        const std::vector<Override> overrides = {parse_override(argument, 1)};
        const ScenarioSpec scenario = load_scenario(scenario_file, overrides);
        const ConfigSpec config = load_config(config_file, overrides);
        validate_run(scenario, config, c.mode);
        ++accepted;
      } catch (const InputError& e) {
        ++refused;
        ++refused_here;
        for (const Diagnostic& d : e.diagnostics())
          EXPECT_GT(d.line, 0) << "unlocated: " << d.to_string();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not an input error: " << e.what();
      }
    }
    // Every key is checked: some value of the list is wrong for it.
    EXPECT_GT(refused_here, 0) << path << " accepts every hostile value";
  }
  std::cout << c.scenario << " (" << c.mode << "): " << paths.size() << " key paths x "
            << kHostileValues.size() << " values: " << refused << " refused with located errors, "
            << accepted << " accepted\n";
}

INSTANTIATE_TEST_SUITE_P(
    ShippedInputs, HostileInputs,
    ::testing::Values(Case{"formation_demo.yaml", "default.yaml", "propagate"},
                      Case{"lq_game.yaml", "ground_truth.yaml", "falcon"},
                      Case{"crossing_game.yaml", "default.yaml", "wolf"},
                      Case{"jamming.yaml", "space_games.yaml", "wolf"},
                      Case{"sun_blocking.yaml", "space_games.yaml", "falcon-rh"}),
    [](const auto& info) { return info.param.scenario.substr(0, info.param.scenario.find('.')); });

}  // namespace
}  // namespace wolf
