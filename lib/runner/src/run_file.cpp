#include "wolf/runner/run_file.hpp"

#include <array>
#include <stdexcept>

#include "wolf/core/version.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/output_schema.hpp"

namespace wolf {
namespace {

void write_chief(Hdf5Writer& h5, const ChiefOrbit& chief, const Eigen::VectorXd& t_s) {
  const auto K = t_s.size();
  Eigen::MatrixXd r(K, 3), v(K, 3);
  for (Eigen::Index k = 0; k < K; ++k) {
    const ChiefState c = chief.at(t_s(k));
    r.row(k) = c.r_CN_N.transpose();
    v.row(k) = c.v_CN_N.transpose();
  }
  h5.write_vector("/chief/t_s", t_s);
  h5.write_matrix("/chief/r_CN_N_m", r);
  h5.write_matrix("/chief/v_CN_N_m_s", v);
  const KeplerElements& el = chief.elements();
  h5.set_attribute("/chief", "mu_m3_s2", el.mu_m3_s2);
  h5.set_attribute("/chief", "semi_major_axis_m", el.semi_major_axis_m);
  h5.set_attribute("/chief", "eccentricity", el.eccentricity);
  h5.set_attribute("/chief", "inclination_rad", el.inclination_rad);
  h5.set_attribute("/chief", "raan_rad", el.raan_rad);
  h5.set_attribute("/chief", "arg_periapsis_rad", el.arg_periapsis_rad);
  h5.set_attribute("/chief", "true_anomaly_rad", el.true_anomaly_rad);
  h5.set_attribute("/chief", "period_s", chief.period_s());
}

void write_plan(Hdf5Writer& h5, const FalconRecord& f, const BuiltScenario& built) {
  const Game& game = *f.game;
  Eigen::VectorXd t(game.intervals + 1);
  for (int k = 0; k <= game.intervals; ++k) t(k) = game.time(k);
  for (std::size_t i = 0; i < built.agents.size(); ++i) {
    const std::string base = "/agents/" + built.agents[i].name + "/plan/";
    h5.write_vector(base + "t_s", t);
    write_with_columns(h5, base + "x", f.result->trajectory.X[i].transpose(),
                       built.agents[i].model->state_layout());
    write_with_columns(h5, base + "u", f.result->trajectory.U[i].transpose(),
                       built.agents[i].model->control_layout());
  }
}

// Multipliers of the shared rows (one vector for all players: the v-NE's) or
// of the private rows, with a row index naming constraint, knot and kind.
void write_multipliers(Hdf5Writer& h5, const FalconRecord& f, bool shared,
                       const std::string& path) {
  std::vector<double> values;
  std::vector<std::array<double, 3>> rows;
  for (const auto& b : f.blocks) {
    if (f.game->constraints[b.constraint].owner.has_value() == shared) continue;
    for (int j = 0; j < b.dim; ++j) {
      values.push_back(f.result->inequality_multipliers(b.first_row + j));
      rows.push_back({static_cast<double>(b.constraint), static_cast<double>(b.knot),
                      static_cast<double>(b.kind)});
    }
  }
  const Eigen::VectorXd mult = Eigen::Map<const Eigen::VectorXd>(values.data(), values.size());
  Eigen::MatrixXd index(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t j = 0; j < rows.size(); ++j)
    index.row(static_cast<Eigen::Index>(j)) << rows[j][0], rows[j][1], rows[j][2];
  const std::string rows_path = path.substr(0, path.size() - 1) + "_rows";  // "..._multiplier_rows"
  h5.write_vector(path, mult);
  h5.write_matrix(rows_path, index);
  h5.set_attribute(
      rows_path, "columns",
      std::vector<std::string>{"constraint", "knot",
                               "kind (0 at a knot, 1 between knots, 2 integral over the horizon)"});
  std::vector<std::string> names;
  for (const auto& c : f.game->constraints) names.push_back(c.name);
  h5.set_attribute(rows_path, "constraints", names);
}

// One row per move: who moved, its gap before, every cost and the largest gap after.
void write_best_responses(Hdf5Writer& h5, const BestResponseIteration& it, const Game& game) {
  std::vector<std::string> columns = {"player", "mover_relative_gap"}, players;
  for (const Player& p : game.players) {
    columns.push_back("cost_" + p.name);
    players.push_back(p.name);
  }
  columns.push_back("largest_relative_gap");
  const auto P = static_cast<Eigen::Index>(players.size());
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(it.rounds.size()), columns.size());
  for (std::size_t j = 0; j < it.rounds.size(); ++j) {
    const BestResponseRound& r = it.rounds[j];
    const auto row = static_cast<Eigen::Index>(j);
    rows(row, 0) = r.player;
    rows(row, 1) = r.relative_gap;
    for (Eigen::Index i = 0; i < P; ++i) rows(row, 2 + i) = r.costs[static_cast<std::size_t>(i)];
    rows(row, 2 + P) = r.largest_relative_gap;
  }
  h5.write_matrix("/solver/best_responses", rows);
  h5.set_attribute("/solver/best_responses", "columns", columns);
  h5.set_attribute("/solver/best_responses", "players", players);
  h5.set_attribute("/solver/best_responses", "outcome", std::string(to_string(it.outcome)));
}

void write_solver(Hdf5Writer& h5, const FalconRecord& f) {
  const FalconResult& r = *f.result;
  write_iteration_log(h5, output_path::kIterations, r.log);

  h5.create_group(output_path::kSolverSummary);
  h5.set_attribute(output_path::kSolverSummary, "status", std::string(to_string(r.status)));
  h5.set_attribute(output_path::kSolverSummary, "message", r.message);
  h5.set_attribute(output_path::kSolverSummary, "iterations",
                   static_cast<std::int64_t>(r.iterations));
  h5.set_attribute(output_path::kSolverSummary, "ipopt_iterations",
                   static_cast<std::int64_t>(r.ipopt_iterations));
  h5.set_attribute(output_path::kSolverSummary, "total_time_s", r.total_time_s);
  h5.set_attribute(output_path::kSolverSummary, "final_infeasibility", r.final_infeasibility);

  if (!f.nash_gaps->empty()) {
    const std::vector<std::string> gap_columns = {
        "equilibrium_cost", "best_response_cost",          "gap",
        "relative_gap",     "best_response_infeasibility", "ipopt_status",
        "ipopt_iterations"};
    Eigen::MatrixXd gaps(static_cast<Eigen::Index>(f.nash_gaps->size()), gap_columns.size());
    std::vector<std::string> players;
    for (std::size_t i = 0; i < f.nash_gaps->size(); ++i) {
      const NashGap& g = (*f.nash_gaps)[i];
      gaps.row(static_cast<Eigen::Index>(i)) << g.equilibrium_cost, g.best_response_cost, g.gap,
          g.relative_gap, g.best_response_infeasibility, static_cast<double>(g.status),
          g.iterations;
      players.push_back(g.player);
    }
    h5.write_matrix("/solver/nash_gap", gaps);
    h5.set_attribute("/solver/nash_gap", "columns", gap_columns);
    h5.set_attribute("/solver/nash_gap", "players", players);
  }
  if (f.best_responses) write_best_responses(h5, *f.best_responses, *f.game);

  write_multipliers(h5, f, /*shared=*/true, "/solver/shared_multipliers");
  write_multipliers(h5, f, /*shared=*/false, "/solver/private_multipliers");
}

}  // namespace

void write_iteration_log(Hdf5Writer& h5, const std::string& path,
                         const std::vector<IterationRecord>& log, const std::vector<int>& steps) {
  std::vector<std::string> columns = {
      "iteration",  "merit",          "actual_reduction",   "predicted_reduction",
      "ratio",      "trust_radius",   "trust_region_usage", "infeasibility",
      "accepted",   "penalty_weight", "ipopt_iterations",   "ipopt_status",
      "wall_time_s"};
  const bool with_steps = !steps.empty();
  if (with_steps) columns.insert(columns.begin(), "step");
  const int first = with_steps ? 1 : 0;
  Eigen::MatrixXd m(static_cast<Eigen::Index>(log.size()), columns.size());
  for (std::size_t j = 0; j < log.size(); ++j) {
    const IterationRecord& it = log[j];
    const auto row = static_cast<Eigen::Index>(j);
    if (with_steps) m(row, 0) = steps[j];
    m.row(row).tail(columns.size() - first) << it.iteration, it.merit, it.actual_reduction,
        it.predicted_reduction, it.ratio, it.trust_radius, it.trust_region_usage, it.infeasibility,
        it.accepted ? 1.0 : 0.0, it.penalty_weight, it.ipopt_iterations,
        static_cast<double>(it.ipopt_status), it.wall_time_s;
  }
  h5.write_matrix(path, m);
  h5.set_attribute(path, "columns", columns);
  std::vector<std::string> status_names;
  for (int s = 0; s <= static_cast<int>(NlpStatus::kInternalError); ++s)
    status_names.push_back(to_string(static_cast<NlpStatus>(s)));
  h5.set_attribute(path, "ipopt_status_names", status_names);
}

void write_with_columns(Hdf5Writer& h5, const std::string& path, const Eigen::MatrixXd& data,
                        const VectorLayout& layout, int first_column) {
  const std::vector<std::string> names = layout.column_names(), units = layout.column_units();
  if (first_column < 0 || first_column + data.cols() != static_cast<Eigen::Index>(names.size()))
    throw std::logic_error("columns of " + path + " do not match their layout");
  h5.write_matrix(path, data);
  h5.set_attribute(path, "columns",
                   std::vector<std::string>(names.begin() + first_column, names.end()));
  h5.set_attribute(path, "units",
                   std::vector<std::string>(units.begin() + first_column, units.end()));
}

void write_run_file(const std::string& path, const RunRecord& rec) {
  AtomicOutputPath output(path);
  {
    Hdf5Writer h5(output.temporary());
    h5.set_attribute("/", "wolf_version", std::string(kVersion));
    h5.set_attribute("/", "schema_version", static_cast<std::int64_t>(kSchemaVersion));
    h5.set_attribute("/", "scenario_name", rec.scenario->name);
    h5.set_attribute("/", "scenario_yaml", rec.scenario->effective_yaml);
    h5.set_attribute("/", "config_yaml", rec.config->effective_yaml);
    h5.set_attribute("/", "seed", static_cast<std::int64_t>(rec.seed));
    h5.set_attribute("/", "mode", rec.mode);
    h5.set_attribute("/", "complete", static_cast<std::int64_t>(0));

    const TruthResult& truth = *rec.truth;
    if (rec.built->chief) write_chief(h5, *rec.built->chief, truth.t_s);
    for (std::size_t i = 0; i < rec.built->agents.size(); ++i) {
      const BuiltAgent& agent = rec.built->agents[i];
      const std::string base = "/agents/" + agent.name;
      const AgentTrajectory& traj = truth.agents[i];
      h5.write_vector(base + "/truth/t_s", truth.t_s);
      write_with_columns(h5, base + "/truth/x", traj.x, agent.model->state_layout());
      write_with_columns(h5, base + "/truth/u", traj.u, agent.model->control_layout());
      write_with_columns(h5, base + "/truth/d", traj.d, agent.model->control_layout());
      h5.set_attribute(base, "model", std::string(to_string(agent.kind)));
      if (rec.scenario->model_error) {
        const ModelErrorDraw e =
            draw_model_error(*rec.scenario->model_error, rec.seed, static_cast<int>(i));
        h5.set_attribute(base + "/truth", "mass_error", e.mass_error);
        h5.set_attribute(base + "/truth", "inertia_error", e.inertia_error);
      }
    }
    if (rec.falcon) {
      write_plan(h5, *rec.falcon, *rec.built);
      write_solver(h5, *rec.falcon);
    }
    if (rec.write_metrics) rec.write_metrics(h5);
    h5.create_group("/run");
    h5.set_attribute("/run", "integrator_steps", static_cast<std::int64_t>(truth.steps));
    h5.set_attribute("/run", "state_events", static_cast<std::int64_t>(truth.events));
    h5.set_attribute("/run", "wall_time_s", rec.wall_time_s);
    // A file in the documented format only.
    const std::vector<std::string> undeclared = undeclared_datasets(output_schema(), h5.datasets());
    if (!undeclared.empty())
      throw std::logic_error("dataset " + undeclared.front() +
                             " is not in the output schema (runner/output_schema.hpp)");
    h5.set_attribute("/", "complete", static_cast<std::int64_t>(1));
    h5.close();
  }
  output.commit();
}

}  // namespace wolf
