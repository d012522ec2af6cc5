// Strict YAML loading: exact located messages for unknown keys, wrong types,
// wrong sizes, non-physical values, several errors at once, and overrides.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wolf/scenario/scenario.hpp"

namespace wolf {
namespace {

// A valid scenario; tests break one line at a time.
const char* kValid = R"(name: t
duration_s: 100.0
chief:
  semi_major_axis_m: 6878137.0
agents:
  - name: a
    model: spacecraft
    mass_kg: 100.0
    inertia_kg_m2: [[10, 0, 0], [0, 12, 0], [0, 0, 8]]
    thrust_max_N: 1.0
    torque_max_N_m: 0.1
    initial_state:
      r_DC_H_m: [1.0, 2.0, 3.0]
      v_DC_H_m_s: [0.0, 0.0, 0.0]
      sigma_BN: [0.0, 0.0, 0.0]
      omega_BN_B_rad_s: [0.0, 0.0, 0.0]
    schedule:
      - {t_start_s: 0.0, t_end_s: 10.0, thrust_H_N: [0.5, 0.0, 0.0]}
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

// All diagnostics of loading `text`, one per line.
std::vector<std::string> errors_of(const std::string& text,
                                   const std::vector<Override>& overrides = {}) {
  try {
    load_scenario_text(text, "s.yaml", overrides);
  } catch (const InputError& e) {
    std::vector<std::string> lines;
    for (const auto& d : e.diagnostics()) lines.push_back(d.to_string());
    return lines;
  }
  return {};
}

using ::testing::ElementsAre;

TEST(ScenarioLoading, ValidFileLoadsWithDefaultsFilledIn) {
  const ScenarioSpec s = load_scenario_text(kValid, "s.yaml", {});
  ASSERT_EQ(s.agents.size(), 1u);
  EXPECT_EQ(s.agents[0].x0.size(), 12);
  EXPECT_EQ(s.agents[0].x0(2), 3.0);
  ASSERT_EQ(s.agents[0].schedule.size(), 1u);
  EXPECT_EQ(s.agents[0].schedule[0].u(0), 0.5);
  EXPECT_EQ(s.agents[0].schedule[0].u(3), 0.0);  // absent torque block is zero
  EXPECT_DOUBLE_EQ(s.chief->mu_m3_s2, 3.986004418e14);
  EXPECT_NE(s.effective_yaml.find("mu_m3_s2"), std::string::npos);
  EXPECT_NE(s.effective_yaml.find("eccentricity"), std::string::npos);
}

TEST(ScenarioLoading, UnknownKey) {
  EXPECT_THAT(
      errors_of(
          replace(kValid, "    thrust_max_N: 1.0\n", "    thrust_max_N: 1.0\n    colour: red\n")),
      ElementsAre("s.yaml:11:5: agents[0].colour: unknown key (allowed: cost, "
                  "inertia_kg_m2, initial_state, mass_kg, model, name, schedule, thrust_max_N, "
                  "torque_max_N_m)"));
}

TEST(ScenarioLoading, WrongType) {
  EXPECT_THAT(errors_of(replace(kValid, "mass_kg: 100.0", "mass_kg: heavy")),
              ElementsAre("s.yaml:8:14: agents[0].mass_kg: expected a number, got 'heavy'"));
  EXPECT_THAT(
      errors_of(replace(kValid, "chief:\n  semi_major_axis_m: 6878137.0\n", "chief: 6878137.0\n")),
      ElementsAre("s.yaml:3:8: chief: expected a mapping, got '6878137.0'"));
}

TEST(ScenarioLoading, WrongSize) {
  EXPECT_THAT(errors_of(replace(kValid, "r_DC_H_m: [1.0, 2.0, 3.0]", "r_DC_H_m: [1.0, 2.0]")),
              ElementsAre("s.yaml:13:17: agents[0].initial_state.r_DC_H_m: expected 3 values, "
                          "got 2"));
  EXPECT_THAT(errors_of(replace(kValid, "[0, 0, 8]]", "[0, 8]]")),
              ElementsAre("s.yaml:9:45: agents[0].inertia_kg_m2[2]: expected a row of 3 numbers, "
                          "got 2 values"));
}

// An integer out of its range is reported and never sizes a state: a
// double integrator of dimension -2 stopped the fuzzer on a negative vector
// size (the reader returned the value it had just refused).
TEST(ScenarioLoading, AnIntegerOutOfRangeIsLocatedAndSizesNothing) {
  const std::string agent = R"(
  - name: b
    model: double_integrator
    dim: -2
    initial_state: {position_m: [3.0, -0.05], velocity_m_s: [0.0, 0.0]}
)";
  const std::vector<std::string> errors = errors_of(kValid + agent);
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors.front(), "s.yaml:22:10: agents[1].dim: must be in [1, 3], got -2");
}

TEST(ScenarioLoading, NonPhysicalValues) {
  EXPECT_THAT(
      errors_of(replace(kValid, "mass_kg: 100.0", "mass_kg: -5")),
      ElementsAre("s.yaml:8:14: agents[0].mass_kg: must be in [0.001, 1000000000], got -5"));
  EXPECT_THAT(errors_of(replace(kValid, "[[10, 0, 0], [0, 12, 0], [0, 0, 8]]",
                                "[[1, 0, 0], [0, 1, 0], [0, 0, 3]]")),
              ElementsAre("s.yaml:9:20: agents[0].inertia_kg_m2: principal moments violate the "
                          "triangle inequality J1 + J2 >= J3"));
  EXPECT_THAT(
      errors_of(replace(kValid, "semi_major_axis_m: 6878137.0", "semi_major_axis_m: 6000000.0")),
      ElementsAre("s.yaml:4:22: chief.semi_major_axis_m: periapsis radius 6000000.000000 "
                  "m is inside the Earth (6378137 m)"));
  EXPECT_THAT(
      errors_of(replace(kValid, "thrust_H_N: [0.5, 0.0, 0.0]", "thrust_H_N: [3.0, 0.0, 4.0]")),
      ElementsAre("s.yaml:18:53: agents[0].schedule[0].thrust_H_N: norm 5.000000 N "
                  "exceeds thrust_max_N = 1.000000 N"));
  EXPECT_THAT(errors_of(replace(kValid, "t_end_s: 10.0", "t_end_s: 200.0")),
              ElementsAre("s.yaml:18:35: agents[0].schedule[0].t_end_s: segment ends after the "
                          "scenario duration (100.000000 s)"));
}

// Values a spacecraft or a game cannot have, which the solvers would take.
TEST(ScenarioLoading, NonPhysicalBodiesAndWeights) {
  // A deputy 7000 km below the chief (6878 km up) is inside the Earth.
  EXPECT_THAT(errors_of(replace(kValid, "r_DC_H_m: [1.0, 2.0, 3.0]", "r_DC_H_m: [-7000000, 0, 0]")),
              ElementsAre("s.yaml:13:17: agents[0].initial_state.r_DC_H_m: puts the agent 121863 m "
                          "from the Earth's centre, inside the Earth (6378137 m)"));
  const std::string inertia = "[[10, 0, 0], [0, 12, 0], [0, 0, 8]]";
  // Antisymmetric entries of 1e308 passed a norm-based symmetry test by overflow.
  EXPECT_THAT(
      errors_of(replace(kValid, inertia, "[[1e308, 1e308, 0], [-1e308, 1e308, 0], [0, 0, 1]]")),
      ElementsAre("s.yaml:9:20: agents[0].inertia_kg_m2: inertia tensor must be symmetric"));
  // A near-zero indefinite tensor passed as "zero" (isZero's relative test).
  EXPECT_THAT(
      errors_of(replace(kValid, inertia, "[[1e-13, 0, 0], [0, -1e-13, 0], [0, 0, 1e-13]]")),
      ElementsAre("s.yaml:9:20: agents[0].inertia_kg_m2: principal moments must lie in [1e-09, "
                  "1e+12] kg m^2 (positive definite), got -1e-13, 1e-13, 1e-13"));
  EXPECT_THAT(errors_of(replace(kValid, inertia, "[[0, 0, 0], [0, 0, 0], [0, 0, 0]]")),
              ElementsAre("s.yaml:9:20: agents[0].inertia_kg_m2: principal moments must lie in "
                          "[1e-09, 1e+12] kg m^2 (positive definite), got 0, 0, 0"));
  EXPECT_THAT(
      errors_of(
          replace(kValid, "omega_BN_B_rad_s: [0.0, 0.0, 0.0]", "omega_BN_B_rad_s: [1e6, 0, 0]")),
      ElementsAre("s.yaml:13:7: agents[0].initial_state: |omega_BN_B| must be at most 10 rad/s, "
                  "got 1000000"));
}

TEST(ScenarioLoading, CostWeightsMakeEachPlayersProblemConvex) {
  const char* kLinear = R"(name: t
duration_s: 5.0
agents:
  - name: a
    model: linear
    A: [[0, 1], [0, 0]]
    B: [[0], [1]]
    x0: [1, 0]
    cost:
      - {type: quadratic, Q: [[1, 0], [0, 1]], R: [[1]], Qf: [[1, 0], [0, 1]]}
)";
  EXPECT_TRUE(errors_of(kLinear).empty());
  EXPECT_THAT(errors_of(replace(kLinear, "R: [[1]]", "R: [[-0.5]]")),
              ElementsAre("s.yaml:10:51: agents[0].cost[0].R: must be positive definite "
                          "(smallest eigenvalue -0.5)"));
  EXPECT_THAT(errors_of(replace(kLinear, "Q: [[1, 0], [0, 1]]", "Q: [[1, 2], [2, 1]]")),
              ElementsAre("s.yaml:10:30: agents[0].cost[0].Q: must be positive semidefinite "
                          "(smallest eigenvalue -1)"));
  EXPECT_THAT(errors_of(replace(kLinear, "Qf: [[1, 0], [0, 1]]", "Qf: [[1, 1], [0, 1]]")),
              ElementsAre("s.yaml:10:62: agents[0].cost[0].Qf: must be symmetric"));
  EXPECT_THAT(
      errors_of(replace(replace(kLinear, "B: [[0], [1]]", "B: [[], []]"), "R: [[1]]", "R: [[]]")),
      ::testing::Contains("s.yaml:7:8: agents[0].B: a player needs at least one control"));
}

// A missing mapping is one located error beside the file's others (yaml-cpp's
// "invalid node" exception hid them all).
TEST(ScenarioLoading, MissingRequiredMappingIsLocatedBesideOtherErrors) {
  std::string text = replace(kValid,
                             "    initial_state:\n"
                             "      r_DC_H_m: [1.0, 2.0, 3.0]\n"
                             "      v_DC_H_m_s: [0.0, 0.0, 0.0]\n"
                             "      sigma_BN: [0.0, 0.0, 0.0]\n"
                             "      omega_BN_B_rad_s: [0.0, 0.0, 0.0]\n",
                             "");
  text = replace(text, "mass_kg: 100.0", "mass_kg: -5");
  EXPECT_THAT(
      errors_of(text),
      ElementsAre("s.yaml:6:5: agents[0].initial_state: missing required key",
                  "s.yaml:8:14: agents[0].mass_kg: must be in [0.001, 1000000000], got -5"));
}

TEST(ScenarioLoading, UnknownModelReportsOnlyTheModel) {
  std::string text = replace(kValid, "duration_s: 100.0\n", "");
  text = replace(text, "model: spacecraft", "model: rocket");
  EXPECT_THAT(errors_of(text),
              ElementsAre("s.yaml:1:1: duration_s: missing required key",
                          "s.yaml:6:12: agents[0].model: must be one of spacecraft, "
                          "double_integrator, linear; got 'rocket'"));
}

TEST(ScenarioLoading, SeveralIndependentErrors) {
  std::string text = replace(kValid, "mass_kg: 100.0", "mass_kg: 0");
  text = replace(text, "sigma_BN: [0.0, 0.0, 0.0]", "sigma_BN: [0.0, x, 0.0]");
  text = replace(text, "torque_max_N_m: 0.1", "torque_max_N_m: [0.1]");
  EXPECT_THAT(errors_of(text),
              ElementsAre("s.yaml:8:14: agents[0].mass_kg: must be in [0.001, 1000000000], got 0",
                          "s.yaml:11:21: agents[0].torque_max_N_m: expected a number, got a "
                          "sequence",
                          "s.yaml:15:23: agents[0].initial_state.sigma_BN[1]: expected a number, "
                          "got 'x'"));
}

TEST(ScenarioLoading, SyntaxErrorIsLocated) {
  const auto errors = errors_of("name: t\nagents: [\n  {a: 1\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("s.yaml:4:1: YAML syntax error: ", 0), 0u) << errors[0];
}

// YAML::LoadAll never returned on "," (yaml-cpp 0.7 repeats an empty
// document without consuming input; found by tests/fuzz/fuzz_input).
TEST(ScenarioLoading, InputThatStallsTheYamlParserIsASyntaxError) {
  EXPECT_THAT(errors_of(","),
              ElementsAre("s.yaml:1:1: YAML syntax error: no document can start here"));
  EXPECT_THAT(errors_of("name: t\n---\nname: u\n"),
              ElementsAre("s.yaml:2:1: a second YAML document: a file holds one scenario or "
                          "config"));
}

TEST(ScenarioLoading, DuplicateKeysAndAgentNames) {
  std::string text =
      replace(kValid, "    mass_kg: 100.0\n", "    mass_kg: 100.0\n    mass_kg: 90.0\n");
  EXPECT_THAT(errors_of(text), ElementsAre("s.yaml:9:5: agents[0].mass_kg: duplicate key"));
}

TEST(ScenarioLoading, OverridesApplyBeforeValidationAndAreLocated) {
  const ScenarioSpec s = load_scenario_text(
      kValid, "s.yaml",
      {parse_override("agents.a.mass_kg=42", 1), parse_override("duration_s=50", 2),
       parse_override("agents[0].initial_state.r_DC_H_m=[7, 8, 9]", 3)});
  EXPECT_EQ(s.agents[0].spacecraft.mass_kg, 42.0);
  EXPECT_EQ(s.duration_s, 50.0);
  EXPECT_EQ(s.agents[0].x0(1), 8.0);
  EXPECT_NE(s.effective_yaml.find("42"), std::string::npos);

  EXPECT_THAT(
      errors_of(kValid, {parse_override("agents[0].mass_kg=-5", 1)}),
      ElementsAre("--set[1]:1:19: agents[0].mass_kg: must be in [0.001, 1000000000], got -5"));
  EXPECT_THAT(errors_of(kValid, {parse_override("agents.a.r_DC_H_m=[1, 2, 3]", 1)}),
              ElementsAre("--set[1]:1:19: agents[0].r_DC_H_m: unknown key (allowed: "
                          "cost, inertia_kg_m2, initial_state, mass_kg, model, name, schedule, "
                          "thrust_max_N, torque_max_N_m)"));
  EXPECT_THAT(errors_of(kValid, {parse_override("agents[0].initial_state.sigma_BN=[0, 0, y]", 2)}),
              ElementsAre("--set[2]:1:41: agents[0].initial_state.sigma_BN[2]: expected a number, "
                          "got 'y'"));
  try {
    load_scenario_text(kValid, "s.yaml", {parse_override("agents[3].mass_kg=1", 1)});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--set[1]:1:1: agents[3].mass_kg: no element '[3]' in 'agents'");
  }
  EXPECT_THROW(parse_override("no_equals_sign", 1), InputError);
}

// Key paths of --set are parsed strictly and located at the faulty character.
TEST(ScenarioLoading, MalformedOverridePathsAreRefusedNotNormalised) {
  const auto error = [](const std::string& argument) {
    const auto errors = errors_of(kValid, {parse_override(argument, 1)});
    return errors.size() == 1 ? errors[0] : "(" + std::to_string(errors.size()) + " errors)";
  };
  EXPECT_EQ(error("duration_s..=700"),
            "--set[1]:1:12: duration_s..: malformed key path: empty key");
  EXPECT_EQ(error(".duration_s=700"), "--set[1]:1:1: .duration_s: malformed key path: empty key");
  EXPECT_EQ(error("agents[99999999999999999999].mass_kg=1"),
            "--set[1]:1:8: agents[99999999999999999999].mass_kg: malformed key path: index "
            "99999999999999999999 is out of range");
  EXPECT_EQ(error("agents[-1].mass_kg=1"),
            "--set[1]:1:8: agents[-1].mass_kg: malformed key path: an index is a non-negative "
            "whole number, got '-1'");
  EXPECT_EQ(error("agents[0.mass_kg=1"),
            "--set[1]:1:7: agents[0.mass_kg: malformed key path: '[' without ']'");
  EXPECT_EQ(error("agents[0]mass_kg=1"),
            "--set[1]:1:10: agents[0]mass_kg: malformed key path: expected '.' or '[' after ']'");
  EXPECT_EQ(error("agents[0].mass kg=1"),
            "--set[1]:1:15: agents[0].mass kg: malformed key path: unexpected ' ' in a key");
}

// Explicit tags and non-scalar keys mean nothing to WOLF and are refused
// wherever they appear; scalars are quoted on one line.
TEST(ScenarioLoading, TagsAndComplexKeysAreRefused) {
  EXPECT_THAT(errors_of(replace(kValid, "name: t", "name: !evil t")),
              ElementsAre("s.yaml:1:7: name: YAML tag '!evil' is not allowed here"));
  EXPECT_THAT(errors_of(replace(kValid, "mass_kg: 100.0", "mass_kg: !!float 100.0")),
              ElementsAre("s.yaml:8:14: agents[0].mass_kg: YAML tag 'tag:yaml.org,2002:float' is "
                          "not allowed here"));
  EXPECT_THAT(errors_of(kValid, {parse_override("duration_s=!evil 700", 1)}),
              ElementsAre("--set[1]:1:12: duration_s: YAML tag '!evil' is not allowed here"));
  EXPECT_THAT(errors_of(kValid + std::string("? [a, b]\n: 1\n")),
              ElementsAre("s.yaml:19:3: a key must be a name, got a sequence"));
  EXPECT_THAT(errors_of(kValid, {parse_override("name=\"a\\nb\"", 1)}),
              ElementsAre("--set[1]:1:6: name: must use only letters, digits, '_' and '-', got "
                          "'a\\nb'"));
}

TEST(ConfigLoading, DefaultsAndErrors) {
  const ConfigSpec c = load_config(std::nullopt, {});
  EXPECT_EQ(c.integrator.rtol, 1e-9);
  EXPECT_EQ(c.output_dt_s, 1.0);
  EXPECT_NE(c.effective_yaml.find("max_steps: 100000"), std::string::npos) << c.effective_yaml;

  const ConfigSpec o = load_config(std::nullopt, {parse_override("integrator.rtol=1e-11", 1),
                                                  parse_override("agents[0].mass_kg=1", 2)});
  EXPECT_EQ(o.integrator.rtol, 1e-11);
  try {
    load_config(std::nullopt,
                {parse_override("integrator.method=rk45", 1), parse_override("output.dt_s=0", 2),
                 parse_override("output.every_s=2", 3)});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--set[1]:1:19: integrator.method: must be one of adams, bdf; got 'rk45'\n"
                 "--set[2]:1:13: output.dt_s: must be positive, got 0\n"
                 "--set[3]:1:16: output.every_s: unknown key (allowed: check_dt_s, dt_s)");
  }
}

// The best-response iteration: off by default, and refused without the
// certificate it starts from.
TEST(ConfigLoading, BestResponseIterationNeedsTheCertificate) {
  EXPECT_EQ(load_config(std::nullopt, {}).falcon.best_responses.max_rounds, 0);
  EXPECT_EQ(load_config(std::nullopt, {parse_override("falcon.best_response_rounds=4", 1)})
                .falcon.best_responses.max_rounds,
            4);
  try {
    load_config(std::nullopt, {parse_override("falcon.best_response_rounds=4", 1),
                               parse_override("falcon.nash_certificate=off", 2)});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("falcon.best_response_rounds: the best-response "
                                         "iteration needs nash_certificate: final"),
              std::string::npos)
        << e.what();
  }
}

// The receding-horizon steps' own initial penalty weight: unset by default
// (the steps use falcon.w_init), positive when set.
TEST(ConfigLoading, RecedingHorizonPenaltyWeight) {
  EXPECT_FALSE(load_config(std::nullopt, {}).receding_horizon.w_init.has_value());
  const ConfigSpec c =
      load_config(std::nullopt, {parse_override("receding_horizon.w_init=1e7", 1)});
  ASSERT_TRUE(c.receding_horizon.w_init.has_value());
  EXPECT_EQ(*c.receding_horizon.w_init, 1e7);
  try {
    load_config(std::nullopt, {parse_override("receding_horizon.w_init=-1", 1)});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("receding_horizon.w_init: must be positive"),
              std::string::npos)
        << e.what();
  }
}

// The steps' carried multipliers and budget borrowing: on by default, read
// from their keys, out-of-range values refused with their location.
TEST(ConfigLoading, RecedingHorizonWarmMultipliersAndBorrowing) {
  const RecedingHorizonConfig defaults = load_config(std::nullopt, {}).receding_horizon;
  EXPECT_TRUE(defaults.warm_multipliers);
  EXPECT_EQ(defaults.carried_weight_fraction, 0.01);
  EXPECT_EQ(defaults.borrow_factor, 2.0);
  const RecedingHorizonConfig set =
      load_config(std::nullopt, {parse_override("receding_horizon.warm_multipliers=false", 1),
                                 parse_override("receding_horizon.carried_weight_fraction=0.5", 2),
                                 parse_override("receding_horizon.borrow_factor=1", 3)})
          .receding_horizon;
  EXPECT_FALSE(set.warm_multipliers);
  EXPECT_EQ(set.carried_weight_fraction, 0.5);
  EXPECT_EQ(set.borrow_factor, 1.0);
  for (const char* bad :
       {"receding_horizon.carried_weight_fraction=2", "receding_horizon.borrow_factor=0.5"}) {
    try {
      load_config(std::nullopt, {parse_override(bad, 1)});
      FAIL() << bad;
    } catch (const InputError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(key + ": must be"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace wolf
