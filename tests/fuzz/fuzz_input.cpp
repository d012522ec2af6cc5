// Fuzzes what `wolf validate` reads: a scenario text and `--set` arguments
// through the strict loader, then the validation of a run mode (which builds
// the game, the tubes and the tightening). Input: the scenario text, then
// NUL-separated `--set` arguments; the first byte picks the mode.
//
// Allowed outcomes: success or InputError (a located input error). Anything
// else (a crash, a sanitizer report, another exception escaping) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wolf/core/error.hpp"
#include "wolf/runner/game_run.hpp"
#include "wolf/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kModes[] = {"propagate", "falcon", "falcon-rh", "wolf"};
  const std::string mode = kModes[data[0] % 4];
  std::vector<std::string> parts(1);
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == 0) {
      parts.emplace_back();
    } else {
      parts.back() += static_cast<char>(data[i]);
    }
  }
  try {
    std::vector<wolf::Override> overrides;
    for (std::size_t i = 1; i < parts.size(); ++i)
      overrides.push_back(wolf::parse_override(parts[i], static_cast<int>(i)));
    const wolf::ScenarioSpec scenario = wolf::load_scenario_text(parts[0], "fuzz.yaml", overrides);
    const wolf::ConfigSpec config = wolf::load_config(std::nullopt, overrides);
    wolf::validate_run(scenario, config, mode);
  } catch (const wolf::InputError&) {
  }
  return 0;
}
