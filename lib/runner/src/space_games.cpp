#include "wolf/runner/space_games.hpp"

#include <cmath>
#include <cstdio>

namespace wolf {
namespace {

// The jammer's detection budget: a planning constraint and the truth state
// that integrates its rate.
constexpr const char* kDetectionBudget = "detection_budget";

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c, d);
  return buffer;
}

}  // namespace

Eigen::VectorXd truth_stage(const JointLayout& L, const TruthResult& truth, Eigen::Index k) {
  std::vector<Eigen::VectorXd> x, u;
  for (const auto& a : truth.agents) {
    x.push_back(a.x.row(k).transpose());
    u.push_back((a.u.row(k) + a.d.row(k)).transpose());
  }
  Eigen::VectorXd w;
  joint_stage_vector(L, x, u, w);
  return w;
}

void joint_stage_vector(const JointLayout& L, const std::vector<Eigen::VectorXd>& x,
                        const std::vector<Eigen::VectorXd>& u, Eigen::VectorXd& w) {
  w.resize(L.nw());
  for (int i = 0; i < L.players(); ++i) {
    w.segment(L.x_offset(i), L.n(i)) = x[i].head(L.n(i));
    w.segment(L.w_u_offset(i), L.m(i)) = u[i];
  }
}

DetectionIntensity::DetectionIntensity(std::shared_ptr<const JammingModel> model,
                                       const JointLayout& layout)
    : model_(std::move(model)), layout_(layout), vars_({{"lambda_detection", 1, "1"}}) {}

void DetectionIntensity::rate(double t, const std::vector<Eigen::VectorXd>& x,
                              const std::vector<Eigen::VectorXd>& u, const VecRef&,
                              VecOut ydot) const {
  joint_stage_vector(layout_, x, u, w_);
  ydot(0) = model_->evaluate<double>(t, w_).detection_rate_per_s;
}

BatteryEnergy::BatteryEnergy(std::shared_ptr<const SunBlockingModel> model,
                             const JointLayout& layout, BatterySpec battery,
                             std::shared_ptr<SafeMode> safe_mode)
    : model_(std::move(model)),
      layout_(layout),
      battery_(battery),
      safe_mode_(std::move(safe_mode)),
      vars_({{"battery_energy_J", 1, "J"}}) {}

Eigen::VectorXd BatteryEnergy::initial_value() const {
  return Eigen::VectorXd::Constant(1, battery_.initial_soc * battery_.capacity_J);
}

void BatteryEnergy::rate(double t, const std::vector<Eigen::VectorXd>& x,
                         const std::vector<Eigen::VectorXd>& u, const VecRef& y,
                         VecOut ydot) const {
  joint_stage_vector(layout_, x, u, w_);
  const double p = model_->evaluate<double>(t, w_, SunBlockingModel::ThrustNorm::kExact).p_net_W;
  constexpr double kSmooth_W = 1e-3;
  // Charging fades as the energy nears the capacity, discharging as it nears
  // zero, each over clamp_width_J: 0 <= E <= capacity always (a sigmoid
  // centred at the capacity let a full battery in the Sun charge on, to
  // 100.5 % within a minute).
  const double width = battery_.clamp_width_J;
  const double room =
      y(0) < battery_.capacity_J ? 1.0 - std::exp(-(battery_.capacity_J - y(0)) / width) : 0.0;
  const double available = y(0) > 0.0 ? 1.0 - std::exp(-y(0) / width) : 0.0;
  ydot(0) = smooth_positive(p, kSmooth_W) * room - smooth_positive(-p, kSmooth_W) * available;
}

void BatteryEnergy::event_functions(const VecRef& y, VecOut g) const {
  g(0) = battery_.safe_mode_soc - y(0) / battery_.capacity_J;
}

void BatteryEnergy::on_event(int, double t) const {
  if (!safe_mode_->t_s) safe_mode_->t_s = t;
}

SpaceGameModels make_space_game_models(const ScenarioSpec& spec, const BuiltScenario& built,
                                       const JointLayout& layout) {
  SpaceGameModels m;
  if (!spec.game) return m;
  if (spec.game->jamming)
    m.jamming = std::make_shared<JammingModel>(layout, *built.chief, spec.game->jamming->station,
                                               spec.game->jamming->params);
  if (spec.game->sun_blocking)
    m.sun_blocking =
        std::make_shared<SunBlockingModel>(layout, *built.chief, spec.game->sun_blocking->params);
  return m;
}

void add_space_game_terms(const ScenarioSpec& spec, const SpaceGameModels& models, Game& game) {
  if (models.jamming) {
    const JammingSpec& j = *spec.game->jamming;
    // The target maximises SINR, the jammer minimises it.
    game.players[j.params.target].costs.push_back(
        std::make_shared<AutoDiffStageCost<SinrStage>>(SinrStage{models.jamming}, -j.sinr_weight));
    game.players[j.params.jammer].costs.push_back(
        std::make_shared<AutoDiffStageCost<SinrStage>>(SinrStage{models.jamming}, j.sinr_weight));
    Constraint detection;
    detection.name = kDetectionBudget;
    detection.function =
        std::make_shared<AutoDiffConstraint<DetectionRate>>(DetectionRate{models.jamming});
    detection.owner = j.params.jammer;
    detection.timing = Constraint::Timing::kIntegral;
    detection.integral_bound = models.jamming->intensity_bound();
    game.constraints.push_back(std::move(detection));
  }
  if (models.sun_blocking) {
    const SunBlockingSpec& sb = *spec.game->sun_blocking;
    // The target maximises its net power, the blocker minimises it.
    game.players[sb.params.target].costs.push_back(
        std::make_shared<AutoDiffStageCost<NetPowerStage>>(NetPowerStage{models.sun_blocking},
                                                           -sb.power_weight));
    game.players[sb.params.blocker].costs.push_back(
        std::make_shared<AutoDiffStageCost<NetPowerStage>>(NetPowerStage{models.sun_blocking},
                                                           sb.power_weight));
  }
}

GameTruthStates::GameTruthStates(const ScenarioSpec& spec, const SpaceGameModels& models,
                                 const JointLayout& layout) {
  if (models.jamming) {
    detection_state_ = states_.size();
    states_.push_back(std::make_unique<DetectionIntensity>(models.jamming, layout));
  }
  if (models.sun_blocking) {
    states_.push_back(std::make_unique<BatteryEnergy>(
        models.sun_blocking, layout, spec.game->sun_blocking->battery, safe_mode_));
    safe_mode_agent_ = spec.game->sun_blocking->params.target;
  }
}

std::optional<double> GameTruthStates::spent(
    const std::string& constraint_name, const std::vector<Eigen::VectorXd>& coupled_values) const {
  if (constraint_name != kDetectionBudget || !detection_state_) return std::nullopt;
  return coupled_values.at(*detection_state_)(0);
}

std::optional<Eigen::VectorXd> GameTruthStates::spent_history(const std::string& constraint_name,
                                                              const TruthResult& truth) const {
  if (constraint_name != kDetectionBudget || !detection_state_) return std::nullopt;
  Eigen::Index column = 0;
  for (std::size_t s = 0; s < *detection_state_; ++s) column += states_[s]->layout().size();
  return truth.coupled.col(column);
}

std::vector<const CoupledState*> GameTruthStates::states() const {
  std::vector<const CoupledState*> p;
  for (const auto& s : states_) p.push_back(s.get());
  return p;
}

void SafeModeGate::control(double t, const VecRef& x, VecOut u) const {
  if (safe_mode_->t_s && t >= *safe_mode_->t_s) {
    u.setZero();
    return;
  }
  inner_.control(t, x, u);
}

std::string write_game_metrics(Hdf5Writer& h5, const ScenarioSpec& spec,
                               const SpaceGameModels& models, const JointLayout& layout,
                               const TruthResult& truth, const GameTruthStates& states) {
  const Eigen::Index K = truth.t_s.size();
  std::string summary;
  if (models.jamming) {
    const Eigen::VectorXd lambda = *states.spent_history(kDetectionBudget, truth);
    Eigen::VectorXd sinr(K), sinr_db(K), c_Tg(K), c_JT(K), c_TJ(K), departure(K), range(K),
        p_det(K);
    for (Eigen::Index k = 0; k < K; ++k) {
      const auto q = models.jamming->evaluate<double>(truth.t_s(k), truth_stage(layout, truth, k));
      sinr(k) = q.sinr;
      sinr_db(k) = 10.0 * std::log10(q.sinr);
      c_Tg(k) = q.c_Tg;
      c_JT(k) = q.c_JT;
      c_TJ(k) = q.c_TJ;
      departure(k) = std::acos(std::clamp(q.c_Tg, -1.0, 1.0)) * 180.0 / M_PI;
      range(k) = q.range_m;
      p_det(k) = 1.0 - std::exp(-lambda(k));
    }
    const std::string g = "/metrics/jamming/";
    h5.write_vector(g + "t_s", truth.t_s);
    h5.write_vector(g + "sinr", sinr);
    h5.write_vector(g + "sinr_dB", sinr_db);
    h5.write_vector(g + "lambda_detection", lambda);
    h5.write_vector(g + "p_det", p_det);
    h5.write_vector(g + "c_Tg", c_Tg);
    h5.write_vector(g + "c_JT", c_JT);
    h5.write_vector(g + "c_TJ", c_TJ);
    h5.write_vector(g + "ground_pointing_departure_deg", departure);
    h5.write_vector(g + "range_m", range);
    h5.set_attribute("/metrics/jamming", "p_bar", spec.game->jamming->params.detection_bound);
    summary += format("jamming: SINR min %.2f dB, mean %.2f dB; final P_det %.4f (bound %.4f)\n",
                      sinr_db.minCoeff(), sinr_db.mean(), p_det(K - 1),
                      spec.game->jamming->params.detection_bound);
    summary += format("  ground-pointing departure mean %.2f deg, range %.1f .. %.1f m\n",
                      departure.mean(), range.minCoeff(), range.maxCoeff());
  }
  if (models.sun_blocking) {
    const BatterySpec& b = spec.game->sun_blocking->battery;
    Eigen::VectorXd kp(K), km(K), gain(K), p_gen(K), p_net(K), soc(K);
    for (Eigen::Index k = 0; k < K; ++k) {
      const auto q = models.sun_blocking->evaluate<double>(
          truth.t_s(k), truth_stage(layout, truth, k), SunBlockingModel::ThrustNorm::kExact);
      kp(k) = q.kappa_plus;
      km(k) = q.kappa_minus;
      gain(k) = q.panel_gain;
      p_gen(k) = q.p_gen_W;
      p_net(k) = q.p_net_W;
      soc(k) = truth.coupled(k, 0) / b.capacity_J;
    }
    const std::string g = "/metrics/sun_blocking/";
    h5.write_vector(g + "t_s", truth.t_s);
    h5.write_vector(g + "kappa_plus", kp);
    h5.write_vector(g + "kappa_minus", km);
    h5.write_vector(g + "panel_gain", gain);
    h5.write_vector(g + "p_gen_W", p_gen);
    h5.write_vector(g + "p_net_W", p_net);
    h5.write_vector(g + "battery_energy_J", truth.coupled.col(0));
    h5.write_vector(g + "state_of_charge", soc);
    const double safe = states.safe_mode()->t_s.value_or(NAN);
    h5.set_attribute("/metrics/sun_blocking", "safe_mode_time_s", safe);
    h5.set_attribute("/metrics/sun_blocking", "safe_mode_soc", b.safe_mode_soc);
    summary += format("sun-blocking: mean kappa+ %.3f, kappa- %.3f, mean panel gain %.3f\n",
                      kp.mean(), km.mean(), gain.mean());
    summary += states.safe_mode()->t_s
                   ? format("  state of charge %.3f -> %.3f, safe mode at %.1f s\n", soc(0),
                            soc(K - 1), safe)
                   : format("  state of charge %.3f -> %.3f, no safe mode\n", soc(0), soc(K - 1));
  }
  return summary;
}

}  // namespace wolf
