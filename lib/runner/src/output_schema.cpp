#include "wolf/runner/output_schema.hpp"

#include "wolf/core/version.hpp"
#include "wolf/games/registry.hpp"

namespace wolf {

std::vector<OutputSection> output_schema() {
  std::vector<OutputSection> s;
  s.push_back(
      {"Datasets (K = number of recorded samples: every `output.dt_s` from 0, and the final time)",
       {{"/agents/<name>/truth/t_s", "K", "s", "sample times"},
        {"/agents/<name>/truth/x", "K x n", "per column",
         "true state; attributes `columns` (e.g. `r_DC_H_m[0]`) and `units` (e.g. `m`)"},
        {"/agents/<name>/truth/u", "K x m", "per column",
         "control applied (law output, feedback included); `columns`, `units`"},
        {"/agents/<name>/truth/d", "K x m", "per column",
         "disturbance applied (added to u); `columns`, `units`"},
        {"/chief/t_s", "K", "s", "sample times (only when the scenario has a chief)"},
        {"/chief/r_CN_N_m", "K x 3", "m", "chief position, inertial frame"},
        {"/chief/v_CN_N_m_s", "K x 3", "m/s", "chief velocity, inertial frame"}}});
  s.push_back(
      {"In `--mode falcon` (N = number of knot intervals)",
       {{"/agents/<name>/plan/t_s", "N+1", "s", "knot times"},
        {"/agents/<name>/plan/x", "(N+1) x n", "per column", "planned states; `columns`, `units`"},
        {"/agents/<name>/plan/u", "N x m", "per column",
         "planned controls (held over each interval); `columns`, `units`"},
        {output_path::kIterations, "iterations x 13", "",
         "per SCP iteration (attribute `columns`): iteration, merit, actual and predicted "
         "reduction, ratio, trust radius, trust-region usage (largest step over its trust bound; "
         "1 where the region binds), infeasibility of the candidate (NaN when rejected), accepted "
         "(0/1), penalty weight, Ipopt iterations, Ipopt status (code; names in attribute "
         "`ipopt_status_names`), wall time (s)"},
        {"/solver/nash_gap", "players x 7", "",
         "equilibrium cost, best-response cost, gap, relative gap, best-response infeasibility, "
         "Ipopt status code, Ipopt iterations; attribute `players` (absent when the certificate "
         "is off)"},
        {"/solver/best_responses", "moves x (P+3)", "",
         "the best-response iteration from the plan (`falcon.best_response_rounds` > 0), one row "
         "per move: the player who moved (index into attribute `players`), its relative gap "
         "before the move, every player's cost after it, the largest relative gap of the "
         "certificate after it; attributes `columns`, `players`, `outcome` (certified, stuck or "
         "round_limit)"},
        {"/solver/shared_multipliers", "R", "",
         "multipliers (>= 0) of the shared constraints' rows, the same for all players"},
        {"/solver/shared_multiplier_rows", "R x 3", "",
         "constraint index, knot (-1 for integral rows), kind (0 at a knot, 1 between knots, 2 "
         "integral over the horizon); attribute `constraints` names them"},
        {"/solver/private_multipliers", "P", "",
         "the same for the private constraints (each read by its owner alone)"},
        {"/solver/private_multiplier_rows", "P x 3", "", "their rows, as the shared ones'"}}});
  s.push_back(
      {"In `--mode falcon-rh` and `--mode wolf` (S steps), instead of the plan and the iteration "
       "log",
       {{"/agents/<name>/nominal/t_s", "F+1", "s",
         "the flown nominal's knots: each step's plan (or fallback) up to the next replan, then "
         "the last step's end"},
        {"/agents/<name>/nominal/x", "(F+1) x n", "per column",
         "the flown nominal's states at those knots; `columns`, `units`"},
        {"/agents/<name>/nominal/u", "F x m", "per column",
         "its controls, held over each interval; `columns`, `units`"},
        {"/agents/<name>/tube/x", "(F+1) x z", "per column",
         "`--mode wolf`: the flown nominal's tube states at the same knots (Phi per sliding "
         "pair, P per kinematic pair, the attitude bound Gamma, alpha); `columns`, `units`"},
        {output_path::kSteps, "S x 9", "",
         "per step (attribute `columns`): replan time (s), SCP iterations, Ipopt iterations, "
         "wall time of the solve (s), FALCON status (0 converged, 1 max_iterations, 2 failed, 3 "
         "infeasible), infeasibility of the returned plan, fallback (0/1), largest relative Nash "
         "gap of the step's plan (with `receding_horizon.nash_certificate: every_step`; "
         "NaN otherwise), planned on a budget share widened by `receding_horizon.borrow_factor` "
         "(0/1)"},
        {output_path::kStepIterations, "iterations x 14", "",
         "with `receding_horizon.iteration_log: true`: every step's SCP iterations, the columns "
         "of `/solver/iterations` after a leading `step` (row of `/solver/steps`)"},
        {output_path::kUtilisation, "K x N", "",
         "`--mode wolf`: per agent (attribute `columns`) max over its sliding pairs of "
         "`|s_j| / Phi_j` at each sample (1 = on the tube boundary; NaN once a truth event "
         "switched the agent off)"},
        {output_path::kWorstUtilisation, "1 x N", "",
         "the worst per agent over every segment's samples (including each segment's last, "
         "which the junction replaces); group attributes `worst_utilisation`, "
         "`largest_body_rate_rad_s` and `rate_bound_rad_s` (the rates the correction bound "
         "covers; the summary warns when the truth exceeded it)"},
        {output_path::kBoundRatios, "K x 5N", "",
         "`--mode wolf`: the truth's audit of every bound the tightening assumed, per agent "
         "(columns `<agent>.sliding`, `.position`, `.attitude`, `.rate`, `.correction`): max "
         "`|s_j| / Phi_j`, max `|p~_j| / P_j` (translation), `|sigma - sigma*|_2 / Gamma` (NaN "
         "without an MRP), max `|v~_j| / (Phi_j + lambda bound_j)`, max `|u_k - u*_k| / du_k`; "
         "above 1 the truth left that bound (the summary flags it)"},
        {output_path::kWorstBoundRatios, "1 x 5N", "",
         "their worst over every segment's samples"}}});
  s.push_back(
      {"The constraint accounting on the truth, in the falcon modes",
       {{output_path::kConstraints, "C x 4", "per row",
         "per game constraint, then per actuator limit of each agent (`thrust_bound_<agent>`, "
         "`torque_bound_<agent>`, `accel_bound_<agent>`: limit minus `|u + d|`, what the plant "
         "was asked for, unclipped) (attribute `constraints` names them): worst margin over the "
         "run (> 0 satisfied; in the constraint's unit: metres for a distance, N or N m for "
         "actuators), violated (0/1: the margin below minus the tolerance), first violation "
         "time (s, NaN if none), tolerance (the margin's numerical accuracy: `10 (rtol |c| + "
         "atol)` of the truth integrator for game constraints, `1e-9` of the limit plus `10 "
         "falcon.ipopt_tol / (2 limit)` for actuators, the accuracy to which the subproblem "
         "meets its hard cone `|u|^2 <= limit^2`). Path constraints are checked on the truth "
         "every `output.check_dt_s` (0.1 s, between the recorded samples too, whatever "
         "`output.dt_s` is), integral constraints on the truth state that integrates their rate "
         "(CVODE), terminal ones at the end."}}});
  for (const auto& game : game_plugins())
    s.push_back(
        {"Game `" + game->key() + "`, in the falcon modes (K recorded samples)", game->outputs()});
  return s;
}

std::string output_format_document() {
  return "# Output format (HDF5, schema version " + std::to_string(kSchemaVersion) +
         ")\n\n"
         "Generated by `wolf schema` from the table the writer checks every dataset against\n"
         "(lib/runner/src/output_schema.cpp and each game's plug-in).\n\n"
         "Root attributes:\n\n"
         "| attribute | type | meaning |\n"
         "|---|---|---|\n"
         "| `wolf_version` | string | version of the program that wrote the file |\n"
         "| `schema_version` | int64 | " +
         std::to_string(kSchemaVersion) +
         " |\n"
         "| `scenario_name` | string | the scenario's `name` |\n"
         "| `scenario_yaml` | string | effective scenario (after overrides, defaults filled in) "
         "|\n"
         "| `config_yaml` | string | effective config (after overrides, defaults filled in) |\n"
         "| `seed` | int64 | `--seed` |\n"
         "| `mode` | string | `propagate`, `falcon`, `falcon-rh` or `wolf` |\n"
         "| `complete` | int64 | 1 once everything is written (files are written under a "
         "temporary name and renamed only then) |\n\n" +
         output_sections_markdown(output_schema()) +
         "Group attributes: `/agents/<name>@model` (model kind); `/chief@` orbital\n"
         "elements (`mu_m3_s2`, `semi_major_axis_m`, `eccentricity`, `inclination_rad`,\n"
         "`raan_rad`, `arg_periapsis_rad`, `true_anomaly_rad`, `period_s`);\n"
         "`/solver/summary@` (`--mode falcon`: `status`, `message`, `iterations`,\n"
         "`ipopt_iterations`, `total_time_s`, `final_infeasibility`; the receding-horizon\n"
         "modes: `steps`, `median_step_time_s`, `p90_step_time_s`, `median_scp_iterations`,\n"
         "`p90_scp_iterations`, `steps_beyond_flyable_plans`: the steps that flew a fallback\n"
         "past the look-ahead of the last flyable plan, which no solved plan covered);\n"
         "`/run@integrator_steps`, `/run@state_events` (shadow-set switches),\n"
         "`/run@wall_time_s` (machine-dependent; exclude it from comparisons).\n";
}

}  // namespace wolf
