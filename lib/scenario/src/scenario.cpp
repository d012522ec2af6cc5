#include "wolf/scenario/scenario.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>

#include "wolf/dynamics/linear_model.hpp"
#include "wolf/games/registry.hpp"

namespace wolf {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kEarthEquatorialRadius_m = 6378137.0;
// Masses a spacecraft of WOLF's scenarios may have (kg): beyond them the
// control effectiveness 1/m under- or overflows the planner's numerics.
constexpr double kMinSpacecraftMass_kg = 1e-3;
constexpr double kMaxSpacecraftMass_kg = 1e9;
// The fastest initial body rate read (rad/s, about 95 rpm): beyond it the
// attitude is not a spacecraft's and the integrator's steps shrink without end.
constexpr double kMaxBodyRate_rad_s = 10.0;

// Overrides addressed to the scenario (first key not a config section) or to the config.
std::vector<Override> select_overrides(const std::vector<Override>& all, bool for_config) {
  std::vector<Override> selected;
  for (const auto& o : all) {
    const std::string first = o.path.substr(0, o.path.find_first_of(".["));
    const auto& sections = config_sections();
    const bool is_config = std::find(sections.begin(), sections.end(), first) != sections.end();
    if (is_config == for_config) selected.push_back(o);
  }
  return selected;
}

KeplerElements read_chief(MapReader r) {
  KeplerElements el;
  el.mu_m3_s2 = r.number("mu_m3_s2", 3.986004418e14, positive());
  el.semi_major_axis_m = r.number("semi_major_axis_m", positive());
  el.eccentricity = r.number("eccentricity", 0.0, in_half_open(0.0, 1.0));
  el.inclination_rad = r.number("inclination_deg", 0.0, in_range(0.0, 180.0)) * kDegToRad;
  el.raan_rad = r.number("raan_deg", 0.0) * kDegToRad;
  el.arg_periapsis_rad = r.number("arg_periapsis_deg", 0.0) * kDegToRad;
  el.true_anomaly_rad = r.number("true_anomaly_deg", 0.0) * kDegToRad;
  const double periapsis_m = el.semi_major_axis_m * (1.0 - el.eccentricity);
  if (el.semi_major_axis_m > 0.0 && el.eccentricity >= 0.0 && el.eccentricity < 1.0 &&
      periapsis_m <= kEarthEquatorialRadius_m) {
    r.error("semi_major_axis_m", "periapsis radius " + std::to_string(periapsis_m) +
                                     " m is inside the Earth (6378137 m)");
  }
  r.finish();
  return el;
}

// Principal moments a rigid body of WOLF's scenarios may have (kg m^2): from a
// gram-sized bead to far beyond a space station (~1e8); outside them the
// attitude dynamics are an input error, not a stiff problem to integrate.
constexpr double kMinPrincipalMoment_kg_m2 = 1e-9;
constexpr double kMaxPrincipalMoment_kg_m2 = 1e12;

// Whether M is symmetric to rounding, measured entrywise so that huge entries
// cannot pass by overflow (M - M' of +-1e308 is inf).
bool is_symmetric(const Eigen::MatrixXd& M) {
  if (M.rows() != M.cols()) return false;
  const double scale = M.cwiseAbs().maxCoeff();
  return (M - M.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale;
}

// Reads a symmetric positive-definite inertia tensor that a rigid body can have.
Eigen::Matrix3d read_inertia(MapReader& r) {
  const std::size_t reported = r.diagnostics().list().size();
  const Eigen::MatrixXd J = r.matrix("inertia_kg_m2", 3, 3);
  if (r.diagnostics().list().size() != reported) return J;  // malformed, already reported
  if (!is_symmetric(J)) {
    r.error("inertia_kg_m2", "inertia tensor must be symmetric");
    return J;
  }
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
  if (!(p.minCoeff() >= kMinPrincipalMoment_kg_m2) ||
      !(p.maxCoeff() <= kMaxPrincipalMoment_kg_m2)) {
    std::ostringstream text;
    text << "principal moments must lie in [" << kMinPrincipalMoment_kg_m2 << ", "
         << kMaxPrincipalMoment_kg_m2 << "] kg m^2 (positive definite), got " << p(0) << ", "
         << p(1) << ", " << p(2);
    r.error("inertia_kg_m2", text.str());
  } else if (p(0) + p(1) < p(2) * (1.0 - 1e-12)) {
    r.error("inertia_kg_m2", "principal moments violate the triangle inequality J1 + J2 >= J3");
  }
  return J;
}

// A cost weight: symmetric, and positive definite (a control weight R: each
// player's own block must be strictly convex) or semidefinite (Q, Qf).
void check_weight(MapReader& r, const std::string& key, const Eigen::MatrixXd& M, bool definite) {
  if (M.size() == 0) return;  // malformed, already reported
  if (!is_symmetric(M)) {
    r.error(key, "must be symmetric");
    return;
  }
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues();
  const double scale = eig.cwiseAbs().maxCoeff();
  if (definite && !(eig.minCoeff() > 1e-12 * scale))
    r.error(key, "must be positive definite (smallest eigenvalue " + format_number(eig.minCoeff()) +
                     ")");
  if (!definite && eig.minCoeff() < -1e-12 * scale)
    r.error(key, "must be positive semidefinite (smallest eigenvalue " +
                     format_number(eig.minCoeff()) + ")");
}

// Reads a state from named blocks ({r_DC_H_m: [...], ...}).
Eigen::VectorXd read_blocks(MapReader r, const VectorLayout& layout) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(layout.size());
  int offset = 0;
  for (const auto& b : layout.blocks()) {
    x.segment(offset, b.size) = r.vector(b.name, b.size);
    offset += b.size;
  }
  r.finish();
  return x;
}

// Control norms are bounded like the planner's second-order cones.
void check_segment_bounds(MapReader& s, const AgentSpec& a, const Eigen::VectorXd& u) {
  if (a.model != ModelKind::kSpacecraft) return;
  const double thrust = u.segment<3>(spacecraft::kThrust).norm();
  const double torque = u.segment<3>(spacecraft::kTorque).norm();
  if (thrust > a.thrust_max_N * (1.0 + 1e-12))
    s.error("thrust_H_N", "norm " + std::to_string(thrust) +
                              " N exceeds thrust_max_N = " + std::to_string(a.thrust_max_N) + " N");
  if (torque > a.torque_max_N_m * (1.0 + 1e-12))
    s.error("torque_B_N_m", "norm " + std::to_string(torque) + " N m exceeds torque_max_N_m = " +
                                std::to_string(a.torque_max_N_m) + " N m");
}

std::vector<ControlSegmentSpec> read_schedule(MapReader& agent, const AgentSpec& a,
                                              const VectorLayout& controls, double duration_s) {
  std::vector<ControlSegmentSpec> schedule;
  for (const auto& [node, path] : agent.sequence("schedule", /*optional=*/true)) {
    MapReader s(node, path, agent.diagnostics());
    ControlSegmentSpec seg;
    seg.t_start_s = s.number("t_start_s", non_negative());
    seg.t_end_s = s.number("t_end_s", positive());
    if (seg.t_end_s <= seg.t_start_s)
      s.error("t_end_s", "must be greater than t_start_s (" + std::to_string(seg.t_start_s) + ")");
    if (seg.t_end_s > duration_s && duration_s > 0.0)
      s.error("t_end_s",
              "segment ends after the scenario duration (" + std::to_string(duration_s) + " s)");
    seg.u = Eigen::VectorXd::Zero(controls.size());
    int offset = 0;
    for (const auto& b : controls.blocks()) {
      if (auto v = s.optional_vector(b.name, b.size)) seg.u.segment(offset, b.size) = *v;
      offset += b.size;
    }
    check_segment_bounds(s, a, seg.u);
    if (!schedule.empty() && seg.t_start_s < schedule.back().t_end_s)
      s.error("t_start_s", "segment starts before the previous one ends (" +
                               std::to_string(schedule.back().t_end_s) + " s)");
    s.finish();
    schedule.push_back(std::move(seg));
  }
  return schedule;
}

bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

AgentSpec read_agent(MapReader r, double duration_s) {
  AgentSpec a;
  a.name = r.string("name");
  if (!a.name.empty() && !valid_name(a.name))
    r.error("name", "must use only letters, digits, '_' and '-', got " + quote(a.name));
  const std::string model =
      r.choice("model", {"spacecraft", "double_integrator", "linear"}, /*default=*/"");
  VectorLayout controls;
  if (model == "spacecraft") {
    a.model = ModelKind::kSpacecraft;
    a.spacecraft.mass_kg =
        r.number("mass_kg", in_range(kMinSpacecraftMass_kg, kMaxSpacecraftMass_kg));
    a.spacecraft.inertia_kg_m2 = read_inertia(r);
    a.thrust_max_N = r.number("thrust_max_N", positive());
    a.torque_max_N_m = r.number("torque_max_N_m", positive());
    a.x0 = read_blocks(r.map("initial_state"), spacecraft_state_layout());
    const double sigma = a.x0.segment<3>(spacecraft::kAttitude).norm();
    const double omega = a.x0.segment<3>(spacecraft::kBodyRate).norm();
    if (sigma > 1.0)
      r.error("initial_state", "|sigma_BN| must be <= 1 (use the shadow set -sigma/|sigma|^2)");
    if (omega > kMaxBodyRate_rad_s)
      r.error("initial_state", "|omega_BN_B| must be at most " + format_number(kMaxBodyRate_rad_s) +
                                   " rad/s, got " + format_number(omega));
    controls = spacecraft_control_layout();
  } else if (model == "double_integrator") {
    a.model = ModelKind::kDoubleIntegrator;
    a.dim = static_cast<int>(r.integer("dim", 3, 1, 3));
    a.accel_max_m_s2 = r.number("accel_max_m_s2", 0.0, non_negative());
    a.x0 = read_blocks(r.map("initial_state"), double_integrator_state_layout(a.dim));
    controls = double_integrator_control_layout(a.dim);
  } else if (model == "linear") {
    a.model = ModelKind::kLinear;
    a.A = r.matrix("A", -1, -1);
    const int n = static_cast<int>(a.A.rows());
    if (a.A.rows() != a.A.cols()) r.error("A", "must be square");
    a.B = r.matrix("B", n, -1);
    if (a.B.rows() > 0 && a.B.cols() == 0) r.error("B", "a player needs at least one control");
    a.x0 = r.vector("x0", n);
    controls = VectorLayout({{"u", static_cast<int>(a.B.cols()), "1"}});
  } else {
    // Without a known model the other keys cannot be interpreted; the model
    // error has been reported.
    return a;
  }
  a.schedule = read_schedule(r, a, controls, duration_s);
  r.allow("cost");  // read once every agent's state size is known
  r.finish();
  return a;
}

int state_dim(const AgentSpec& a) {
  switch (a.model) {
    case ModelKind::kSpacecraft:
      return spacecraft::kStateDim;
    case ModelKind::kDoubleIntegrator:
      return 2 * a.dim;
    case ModelKind::kLinear:
      return static_cast<int>(a.A.rows());
  }
  return 0;
}

int control_dim(const AgentSpec& a) {
  switch (a.model) {
    case ModelKind::kSpacecraft:
      return 6;
    case ModelKind::kDoubleIntegrator:
      return a.dim;
    case ModelKind::kLinear:
      return static_cast<int>(a.B.cols());
  }
  return 0;
}

// Player costs: sizes follow the joint state (all agents stacked in order).
void read_costs(MapReader agent, AgentSpec& a, int joint_nx) {
  for (const auto& [node, path] : agent.sequence("cost", /*optional=*/true)) {
    MapReader c(node, path, agent.diagnostics());
    const std::string type = c.choice("type", {"quadratic", "control_effort"}, "");
    QuadraticCostSpec q;
    if (type == "control_effort") {  // 0.5 u' diag(weights) u
      q.Q = q.Qf = Eigen::MatrixXd::Zero(joint_nx, joint_nx);
      q.R = c.vector("weights", control_dim(a), positive()).asDiagonal();
      q.x_ref = Eigen::VectorXd::Zero(joint_nx);
      c.finish();
      a.costs.push_back(std::move(q));
      continue;
    }
    q.Q = c.matrix("Q", joint_nx, joint_nx);
    q.R = c.matrix("R", -1, -1);
    q.Qf = c.matrix("Qf", joint_nx, joint_nx);
    q.x_ref = c.optional_vector("x_ref", joint_nx).value_or(Eigen::VectorXd::Zero(joint_nx));
    check_weight(c, "Q", q.Q, /*definite=*/false);
    check_weight(c, "R", q.R, /*definite=*/true);
    check_weight(c, "Qf", q.Qf, /*definite=*/false);
    c.finish();
    a.costs.push_back(std::move(q));
  }
}

// What the game sections may know of an agent.
AgentInfo agent_info(const AgentSpec& a) {
  AgentInfo info;
  info.name = a.name;
  info.spacecraft = a.model == ModelKind::kSpacecraft;
  info.mass_kg = a.spacecraft.mass_kg;
  info.thrust_max_N = a.thrust_max_N;
  switch (a.model) {
    case ModelKind::kSpacecraft:
      info.position_dim = 3;
      info.acceleration_max_m_s2 = a.thrust_max_N / a.spacecraft.mass_kg;
      break;
    case ModelKind::kDoubleIntegrator:
      info.position_dim = a.dim;
      info.acceleration_max_m_s2 = a.accel_max_m_s2;
      break;
    case ModelKind::kLinear:
      break;
  }
  return info;
}

GameSpec read_game(MapReader r, const std::vector<AgentSpec>& agents, double duration_s) {
  GameSpec g;
  g.dt_s = r.number("dt_s", positive());
  if (g.dt_s > 0.0 && duration_s > 0.0) {
    const double knots = duration_s / g.dt_s;
    if (std::abs(knots - std::round(knots)) > 1e-9 * knots)
      r.error("dt_s", "duration_s (" + std::to_string(duration_s) +
                          " s) must be a whole number of intervals");
  }
  const bool eps_given = r.has("continuous_time_eps");
  g.continuous_time_eps = r.number("continuous_time_eps", 1e-3, positive());
  if (r.has("continuous_time_depth_m")) {
    if (eps_given)
      r.error("continuous_time_depth_m", "give continuous_time_eps or continuous_time_depth_m");
    // An invalid depth has its located error and gives no value to the
    // constraint types that derive their accumulator bounds from it.
    const double depth = r.number("continuous_time_depth_m", 0.0, positive());
    if (depth > 0.0) g.continuous_time_depth_m = depth;
  }
  g.continuous_time_substeps = static_cast<int>(r.integer("continuous_time_substeps", 4, 1, 64));
  SectionContext context;
  for (const AgentSpec& a : agents) context.agents.push_back(agent_info(a));
  context.continuous_time_depth_m = g.continuous_time_depth_m;
  std::vector<std::string> types;
  for (const auto& plugin : constraint_plugins()) types.push_back(plugin->type());
  for (const auto& [node, path] : r.sequence("constraints", /*optional=*/true)) {
    MapReader c(node, path, r.diagnostics());
    const std::string type = c.choice("type", types, "");
    for (const auto& plugin : constraint_plugins())
      if (plugin->type() == type) g.sections.push_back(plugin->read(c, context));
  }
  std::string first;  // the first game section read
  for (const auto& plugin : game_plugins()) {
    const std::string key = plugin->key();
    if (!r.has(key)) continue;
    g.sections.push_back(plugin->read(r.map(key), context));
    if (first.empty())
      first = key;
    else
      r.error(key, "a scenario plays one game: it has " + first + " already");
  }
  r.finish();
  return g;
}

ScenarioSpec read_scenario(YamlDocument doc) {
  Diagnostics diag(doc);
  MapReader root(doc.root(), "", diag);
  ScenarioSpec spec;
  spec.file = doc.file();
  spec.name = root.string("name");
  if (!spec.name.empty() && !valid_name(spec.name))
    root.error("name", "must use only letters, digits, '_' and '-', got " + quote(spec.name));
  if (root.has("description")) spec.description = root.string("description");
  if (root.has("config")) {
    const std::string named = root.string("config");
    if (!named.empty()) {
      namespace fs = std::filesystem;
      const fs::path folder = fs::path(doc.file()).parent_path();
      spec.config_file = fs::path(named).is_absolute() ? named : (folder / named).string();
      std::error_code ec;
      if (!fs::is_regular_file(spec.config_file, ec))
        root.error("config", "no config file " + quote(spec.config_file) +
                                 " (a path relative to the scenario's folder)");
    }
  } else {
    root.allow("config");
  }
  spec.duration_s = root.number("duration_s", positive());
  if (root.has("chief")) spec.chief = read_chief(root.map("chief"));
  const auto agents = root.sequence("agents");
  if (agents.empty() && root.has("agents")) root.error("agents", "at least one agent is required");
  std::set<std::string> names;
  for (const auto& [node, path] : agents) {
    AgentSpec a = read_agent(MapReader(node, path, diag), spec.duration_s);
    if (!a.name.empty() && !names.insert(a.name).second)
      diag.add_at(path + ".name", "duplicate agent name " + quote(a.name));
    if (a.model == ModelKind::kSpacecraft && !spec.chief)
      diag.add(node, path, "spacecraft agents need a 'chief' orbit");
    const bool chief_clear_of_the_earth =
        spec.chief &&
        spec.chief->semi_major_axis_m * (1.0 - spec.chief->eccentricity) > kEarthEquatorialRadius_m;
    if (a.model == ModelKind::kSpacecraft && a.x0.size() == spacecraft::kStateDim &&
        chief_clear_of_the_earth) {
      // Hill frame: x along the chief's position, at r_C = p / (1 + e cos nu).
      const KeplerElements& c = *spec.chief;
      const double r_C = c.semi_major_axis_m * (1.0 - c.eccentricity * c.eccentricity) /
                         (1.0 + c.eccentricity * std::cos(c.true_anomaly_rad));
      const Eigen::Vector3d r_DN_H =
          Eigen::Vector3d(r_C, 0.0, 0.0) + a.x0.segment<3>(spacecraft::kPosition);
      if (r_DN_H.norm() <= kEarthEquatorialRadius_m)
        diag.add_at(path + ".initial_state.r_DC_H_m",
                    "puts the agent " + format_number(r_DN_H.norm()) +
                        " m from the Earth's centre, inside the Earth (6378137 m)");
    }
    spec.agents.push_back(std::move(a));
  }
  int joint_nx = 0;
  for (const auto& a : spec.agents) joint_nx += state_dim(a);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    AgentSpec& a = spec.agents[i];
    read_costs(MapReader(agents[i].first, agents[i].second, diag), a, joint_nx);
    for (std::size_t c = 0; c < a.costs.size(); ++c) {
      const int m = control_dim(a);
      if (a.costs[c].R.rows() != m || a.costs[c].R.cols() != m)
        diag.add_at(agents[i].second + ".cost[" + std::to_string(c) + "].R",
                    "expected a " + std::to_string(m) + " x " + std::to_string(m) +
                        " matrix (the agent's own control)");
    }
  }
  if (root.has("game")) spec.game = read_game(root.map("game"), spec.agents, spec.duration_s);
  if (root.has("disturbance")) {
    MapReader d = root.map("disturbance");
    DisturbanceSettings s;
    s.fraction = d.number("fraction_of_control", in_range(0.0, 1.0));
    s.interval_s = d.number("interval_s", positive());
    s.process = d.choice("process", {"random", "worst_case"}, "random") == "worst_case"
                    ? DisturbanceSettings::Process::kWorstCase
                    : DisturbanceSettings::Process::kRandom;
    d.finish();
    spec.disturbance = s;
  }
  if (root.has("model_error")) {
    MapReader e = root.map("model_error");
    ModelErrorSettings s;
    s.mass_fraction = e.number("mass_fraction", 0.0, in_range(0.0, 0.5));
    s.inertia_fraction = e.number("inertia_fraction", 0.0, in_range(0.0, 0.5));
    s.process = e.choice("process", {"random", "worst_case"}, "random") == "worst_case"
                    ? ModelErrorSettings::Process::kWorstCase
                    : ModelErrorSettings::Process::kRandom;
    e.finish();
    spec.model_error = s;
  }
  root.finish();
  diag.throw_if_any();
  spec.effective_yaml = doc.emit();
  spec.sources = diag.sources();
  return spec;
}

}  // namespace

const std::vector<std::string>& config_sections() {
  static const std::vector<std::string> sections = {"integrator",       "output", "falcon",
                                                    "receding_horizon", "wolf",   "limits"};
  return sections;
}

ScenarioSpec load_scenario(const std::string& path, const std::vector<Override>& overrides) {
  return read_scenario(YamlDocument::load_file(path, select_overrides(overrides, false)));
}

ScenarioSpec load_scenario_text(const std::string& text, const std::string& name,
                                const std::vector<Override>& overrides) {
  return read_scenario(YamlDocument::load_string(text, name, select_overrides(overrides, false)));
}

ConfigSpec load_config(const std::optional<std::string>& path,
                       const std::vector<Override>& overrides) {
  const auto selected = select_overrides(overrides, true);
  YamlDocument doc = path ? YamlDocument::load_file(*path, selected)
                          : YamlDocument::defaults("built-in config (no --config)", selected);
  // Absent sections are created so that their defaults appear in the effective file.
  doc.ensure_mappings(config_sections());
  Diagnostics diag(doc);
  MapReader root(doc.root(), "", diag);
  ConfigSpec spec;
  spec.file = path.value_or("");
  spec.integrator = read_integrator_config(root.map("integrator", /*optional=*/true));
  {
    MapReader r = root.map("output", /*optional=*/true);
    spec.output_dt_s = r.number("dt_s", 1.0, positive());
    spec.output_check_dt_s = r.number("check_dt_s", 0.1, positive());
    r.finish();
  }
  {
    MapReader r = root.map("limits", /*optional=*/true);
    constexpr long kMax = 1000000000000L;
    ResourceLimits& l = spec.limits;
    l.max_output_samples = r.integer("max_output_samples", l.max_output_samples, 1, kMax);
    l.max_game_intervals = r.integer("max_game_intervals", l.max_game_intervals, 1, kMax);
    l.max_disturbance_draws = r.integer("max_disturbance_draws", l.max_disturbance_draws, 1, kMax);
    r.finish();
  }
  spec.falcon = read_falcon_config(root.map("falcon", /*optional=*/true));
  spec.receding_horizon =
      read_receding_horizon_config(root.map("receding_horizon", /*optional=*/true));
  spec.wolf = read_wolf_config(root.map("wolf", /*optional=*/true));
  root.finish();
  diag.throw_if_any();
  spec.effective_yaml = doc.emit();
  spec.sources = diag.sources();
  return spec;
}

}  // namespace wolf
