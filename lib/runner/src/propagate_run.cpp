#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "wolf/core/error.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/runner/run_file.hpp"
#include "wolf/runner/run_modes.hpp"
#include "wolf/sim/sampled_disturbance.hpp"

namespace wolf {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c);
  return buffer;
}

}  // namespace

TruthResult fly(const ScenarioSpec& scenario, const ConfigSpec& config, const BuiltScenario& built,
                const std::vector<const ControlLaw*>& laws, std::uint64_t seed,
                const std::vector<const CoupledState*>& coupled, int subdivision) {
  std::vector<Eigen::VectorXd> x0;
  for (const auto& a : built.agents) x0.push_back(a.x0);
  return fly_segment(scenario, config, built, laws, seed, coupled, 0.0, scenario.duration_s, x0, {},
                     subdivision);
}

int check_subdivision(const ConfigSpec& config) {
  return std::max(
      1, static_cast<int>(std::ceil(config.output_dt_s / config.output_check_dt_s - 1e-9)));
}

TruthResult every_nth(const TruthResult& fine, int m) {
  if (m == 1) return fine;
  const Eigen::Index K = fine.t_s.size();
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < K; k += m) keep.push_back(k);
  if (keep.back() != K - 1) keep.push_back(K - 1);
  TruthResult coarse = fine;
  coarse.t_s = fine.t_s(keep);
  for (std::size_t i = 0; i < fine.agents.size(); ++i) {
    coarse.agents[i].x = fine.agents[i].x(keep, Eigen::all);
    coarse.agents[i].u = fine.agents[i].u(keep, Eigen::all);
    coarse.agents[i].d = fine.agents[i].d(keep, Eigen::all);
  }
  coarse.coupled = fine.coupled(keep, Eigen::all);
  return coarse;
}

TruthResult fly_segment(const ScenarioSpec& scenario, const ConfigSpec& config,
                        const BuiltScenario& built, const std::vector<const ControlLaw*>& laws,
                        std::uint64_t seed, const std::vector<const CoupledState*>& coupled,
                        double t0, double tf, const std::vector<Eigen::VectorXd>& x0,
                        const std::vector<Eigen::VectorXd>& coupled_initial, int subdivision) {
  std::vector<std::unique_ptr<SampledDisturbance>> disturbances;
  std::vector<TruthAgent> agents;
  for (std::size_t i = 0; i < built.agents.size(); ++i) {
    const DynamicsModel& model = *built.agents[i].model;
    if (scenario.disturbance)
      disturbances.push_back(
          std::make_unique<SampledDisturbance>(model.control_layout(), *scenario.disturbance, seed,
                                               static_cast<int>(i), scenario.duration_s));
    agents.push_back({&model,
                      laws[i],
                      disturbances.empty() ? nullptr : disturbances.back().get(),
                      x0[i],
                      {},
                      built.agents[i].actuator_limits});
    if (scenario.model_error)
      agents.back().input_scale =
          control_effectiveness(model.control_layout(),
                                draw_model_error(*scenario.model_error, seed, static_cast<int>(i)));
  }
  TruthResult truth = simulate_truth(agents, coupled, t0, tf, config.output_dt_s / subdivision,
                                     config.integrator, coupled_initial);
  if (truth.status != SimStatus::kSuccess) {
    throw RunError("truth propagation failed at t = " + std::to_string(truth.t_reached_s) + " s (" +
                   to_string(truth.status) + "): " + truth.message);
  }
  return truth;
}

std::string truth_summary(const BuiltScenario& built, const TruthResult& truth) {
  std::string s = format("truth: %.0f integrator steps, %.0f shadow-set switches\n",
                         static_cast<double>(truth.steps), truth.events);
  for (std::size_t i = 0; i < built.agents.size(); ++i) {
    const BuiltAgent& a = built.agents[i];
    const Eigen::VectorXd x_final = truth.agents[i].x.bottomRows(1).transpose();
    s += "  " + a.name + " (" + to_string(a.kind) + "): ";
    if (a.kind == ModelKind::kSpacecraft) {
      s += format("final |r_DC_H| = %.3f m, |v_DC_H| = %.4f m/s, |omega_BN_B| = %.3e rad/s\n",
                  x_final.segment<3>(spacecraft::kPosition).norm(),
                  x_final.segment<3>(spacecraft::kVelocity).norm(),
                  x_final.segment<3>(spacecraft::kBodyRate).norm());
    } else {
      s += format("final |x| = %.6g\n", x_final.norm());
    }
  }
  return s;
}

RunReport run_propagation(const ScenarioSpec& scenario, const ConfigSpec& config,
                          const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const BuiltScenario built = build_scenario(scenario);
  std::vector<const ControlLaw*> laws;
  for (const auto& a : built.agents) laws.push_back(a.schedule.get());
  const TruthResult truth = fly(scenario, config, built, laws, options.seed);
  const double wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RunRecord record{&scenario,   &config,     &built,  &truth, options.seed,
                   "propagate", wall_time_s, nullptr, {}};
  write_run_file(options.output_path, record);
  const std::string summary = "scenario " + scenario.name + " (mode propagate): " +
                              format("%.1f s simulated\n", scenario.duration_s) +
                              truth_summary(built, truth) + "wrote " + options.output_path +
                              format(" in %.3f s\n", wall_time_s);
  return {summary, wall_time_s};
}

}  // namespace wolf
