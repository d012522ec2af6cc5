#include "wolf/runner/run_file.hpp"

#include "wolf/core/version.hpp"
#include "wolf/io/hdf5_file.hpp"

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

void write_with_columns(Hdf5Writer& h5, const std::string& path, const Eigen::MatrixXd& data,
                        const VectorLayout& layout) {
  h5.write_matrix(path, data);
  h5.set_attribute(path, "columns", layout.column_names());
  h5.set_attribute(path, "units", layout.column_units());
}

}  // namespace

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
      h5.set_attribute(base, "model", agent.model_kind);
    }
    h5.create_group("/run");
    h5.set_attribute("/run", "integrator_steps", static_cast<std::int64_t>(truth.steps));
    h5.set_attribute("/run", "state_events", static_cast<std::int64_t>(truth.events));
    h5.set_attribute("/run", "wall_time_s", rec.wall_time_s);
    h5.set_attribute("/", "complete", static_cast<std::int64_t>(1));
    h5.close();
  }
  output.commit();
}

}  // namespace wolf
