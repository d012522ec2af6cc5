// wolf: command-line front end. Parses arguments, loads and validates the
// input files, dispatches to the runner; no simulation logic of its own.
//
// Exit status: 0 success, 1 the run failed, 2 invalid input (scenario,
// config or arguments).
#include <CLI/CLI.hpp>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <optional>

#include "wolf/core/error.hpp"
#include "wolf/core/version.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/game_run.hpp"
#include "wolf/runner/output_schema.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/runner/summarize.hpp"
#include "wolf/scenario/scenario.hpp"

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitInvalidInput = 2;

struct InputOptions {
  std::string scenario;
  std::string config;
  std::vector<std::string> sets;
};

void add_input_options(CLI::App& cmd, InputOptions& in) {
  cmd.add_option("SCENARIO", in.scenario, "Scenario YAML file (what is simulated)")->required();
  cmd.add_option("--config", in.config,
                 "Config YAML file (how it is computed); default: the config the scenario "
                 "names (key `config`), else the built-in defaults (those of "
                 "configs/default.yaml)");
  cmd.add_option(
      "--set", in.sets,
      "Override a value before validation: key.path=value (YAML value). Paths whose "
      "first key is a config section (integrator, output, falcon, receding_horizon, wolf, "
      "limits) go to "
      "the config, others to "
      "the scenario; list elements by index (agents[0]) or name (agents.inspector)");
}

struct LoadedInput {
  wolf::ScenarioSpec scenario;
  wolf::ConfigSpec config;
};

// Loads both files; collects the diagnostics of both before failing.
LoadedInput load(const InputOptions& in) {
  std::vector<wolf::Override> overrides;
  for (std::size_t i = 0; i < in.sets.size(); ++i)
    overrides.push_back(wolf::parse_override(in.sets[i], static_cast<int>(i) + 1));
  std::vector<wolf::Diagnostic> errors;
  LoadedInput loaded;
  try {
    loaded.scenario = wolf::load_scenario(in.scenario, overrides);
  } catch (const wolf::InputError& e) {
    errors.insert(errors.end(), e.diagnostics().begin(), e.diagnostics().end());
  }
  // --config, else the config the scenario names, else the built-in defaults.
  const std::string config = in.config.empty() ? loaded.scenario.config_file : in.config;
  try {
    loaded.config = wolf::load_config(
        config.empty() ? std::nullopt : std::optional<std::string>(config), overrides);
  } catch (const wolf::InputError& e) {
    errors.insert(errors.end(), e.diagnostics().begin(), e.diagnostics().end());
  }
  if (!errors.empty()) throw wolf::InputError(std::move(errors));
  return loaded;
}

// --seed as an unsigned 64-bit integer: no sign, no overflow (which would
// saturate or wrap into another seed than the one asked for).
std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, seed);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw wolf::InputError(
        {{"--seed", 0, 0, "",
          "expected an integer in [0, 18446744073709551615], got '" + text + "'"}});
  return seed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "WOLF: robust game-theoretic motion planning of spacecraft (batch simulation).\n"
      "Exit status: 0 success, 1 the run failed, 2 invalid input."};
  app.set_version_flag("--version", std::string("wolf ") + wolf::kVersion);
  app.require_subcommand(1);

  InputOptions run_in;
  std::string output;
  std::string seed_text = "0";
  bool quiet = false;
  std::string mode;
  CLI::App* run = app.add_subcommand(
      "run",
      "Run a scenario (a game with WOLF by default, scripted controls otherwise) through the "
      "truth simulation and write an HDF5 result file");
  add_input_options(*run, run_in);
  run->add_option("-o,--output", output, "Result file (HDF5); default: <scenario stem>.h5");
  run->add_option("--seed", seed_text,
                  "Seed of every random draw of the run, recorded in the result file "
                  "(default 0)");
  run->add_flag("--quiet", quiet, "Print nothing but errors");
  bool force = false;
  run->add_flag("--force", force,
                "Replace an output path that is a symbolic link (the link, not its target) or "
                "a read-only file; devices, pipes, sockets and directories are never replaced");
  run->add_option("--mode", mode,
                  "wolf (default for scenarios with a game): receding-horizon FALCON with "
                  "dynamic tubes, tightened constraints and the sliding-mode ancillary "
                  "controller (config sections receding_horizon, wolf); falcon: solve the game "
                  "once over its duration (open-loop generalized Nash equilibrium) and fly the "
                  "plan; falcon-rh: the receding-horizon loop without tubes or feedback; "
                  "propagate (default without a game): fly the scripted schedules")
      ->check(CLI::IsMember({"propagate", "falcon", "falcon-rh", "wolf"}));

  InputOptions validate_in;
  CLI::App* validate =
      app.add_subcommand("validate", "Check a scenario and config; print every located error");
  add_input_options(*validate, validate_in);
  std::string validate_mode;
  validate
      ->add_option("--mode", validate_mode,
                   "The mode to check for (as `run`; default: wolf for a game, else propagate): "
                   "builds what that mode builds before it solves")
      ->check(CLI::IsMember({"propagate", "falcon", "falcon-rh", "wolf"}));

  std::vector<std::string> summarize_inputs;
  bool json = false;
  CLI::App* summarize = app.add_subcommand(
      "summarize", "Statistics per mode of result files or campaign manifests (CSV)");
  summarize->add_option("INPUTS", summarize_inputs, "Result files (.h5) or manifests (.csv)")
      ->required();
  summarize->add_flag("--json", json, "Machine-readable output");

  CLI::App* schema = app.add_subcommand(
      "schema", "Print the result files' format (every dataset, shape, unit) as Markdown");

  wolf::install_interrupt_cleanup();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitInvalidInput;
  }

  try {
    if (schema->parsed()) {
      std::cout << wolf::output_format_document();
      return 0;
    }
    if (summarize->parsed()) {
      const auto summaries = wolf::summarize_runs(summarize_inputs);
      std::cout << (json ? wolf::format_summary_json(summaries)
                         : wolf::format_summary_text(summaries));
      return 0;
    }
    if (validate->parsed()) {
      const LoadedInput in = load(validate_in);
      if (validate_mode.empty()) validate_mode = in.scenario.game ? "wolf" : "propagate";
      wolf::validate_run(in.scenario, in.config, validate_mode);
      std::cout << validate_in.scenario << ": valid (" << in.scenario.agents.size() << " agents, "
                << in.scenario.duration_s << " s)\n";
      return 0;
    }
    const std::uint64_t seed = parse_seed(seed_text);
    const LoadedInput in = load(run_in);
    if (run->count("--output") == 0)
      output = std::filesystem::path(run_in.scenario).stem().string() + ".h5";
    wolf::check_output_writable(output, force);
    const wolf::RunOptions options{output, seed, /*progress=*/!quiet};
    if (mode.empty()) mode = in.scenario.game ? "wolf" : "propagate";
    wolf::validate_run(in.scenario, in.config, mode);
    const wolf::RunReport report =
        mode == "falcon"      ? wolf::run_falcon(in.scenario, in.config, options)
        : mode == "falcon-rh" ? wolf::run_receding_horizon(in.scenario, in.config, options)
        : mode == "wolf"      ? wolf::run_wolf(in.scenario, in.config, options)
                              : wolf::run_propagation(in.scenario, in.config, options);
    if (!quiet) std::cout << report.summary;
    return 0;
  } catch (const wolf::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const wolf::RunError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRunFailed;
  }
}
