#include "wolf/games/sun_blocking/plugin.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <tuple>
#include <vector>

#include "wolf/games/truth_states.hpp"

namespace wolf {
namespace {

constexpr const char* kGroup = "/metrics/sun_blocking";
// The target counts as shadowed above this mean occultation of its wings.
constexpr double kShadowedAbove = 0.5;

class SunBlockingInstance final : public GameInstance {
 public:
  SunBlockingInstance(const SunBlockingSection& section, const GameContext& context)
      : section_(section),
        models_(layout_models<SunBlockingModel>(context, section.params)),
        truth_layout_(context.truth_layout),
        shutdown_{section.params.target},
        battery_(std::make_shared<BatteryEnergy>(models_.truth, truth_layout_, section.battery,
                                                 shutdown_.t_s)) {}

  void add_terms(Game& game) const override {
    const SunBlockingParameters& p = section_.params;
    // The target maximises its net power, the blocker minimises it.
    game.players[p.target].costs.push_back(std::make_shared<AutoDiffStageCost<NetPowerStage>>(
        NetPowerStage{models_.planning}, -section_.power_weight));
    game.players[p.blocker].costs.push_back(std::make_shared<AutoDiffStageCost<NetPowerStage>>(
        NetPowerStage{models_.planning}, section_.power_weight));
  }

  std::vector<GameTruthState> truth_states() const override { return {{battery_, nullptr}}; }
  std::optional<AgentShutdown> shutdown() const override { return shutdown_; }

  std::string write_metrics(Hdf5Writer& h5, const TruthResult& truth,
                            const GameTruthStates& states) const override {
    const BatterySpec& b = section_.battery;
    const Eigen::Index K = truth.t_s.size();
    const Eigen::VectorXd energy = states.history(*battery_, truth).col(0);
    Eigen::VectorXd kp(K), km(K), gain(K), p_gen(K), p_net(K);
    for (Eigen::Index k = 0; k < K; ++k) {
      const auto q = models_.truth->evaluate<double>(
          truth.t_s(k), truth_stage(truth_layout_, truth, k), SunBlockingModel::ThrustNorm::kExact);
      kp(k) = q.kappa_plus;
      km(k) = q.kappa_minus;
      gain(k) = q.panel_gain;
      p_gen(k) = q.p_gen_W;
      p_net(k) = q.p_net_W;
    }
    const Eigen::VectorXd soc = energy / b.capacity_J;
    const std::string g = std::string(kGroup) + "/";
    h5.write_vector(g + "t_s", truth.t_s);
    h5.write_vector(g + "kappa_plus", kp);
    h5.write_vector(g + "kappa_minus", km);
    h5.write_vector(g + "panel_gain", gain);
    h5.write_vector(g + "p_gen_W", p_gen);
    h5.write_vector(g + "p_net_W", p_net);
    h5.write_vector(g + "battery_energy_J", energy);
    h5.write_vector(g + "state_of_charge", soc);
    const std::optional<double>& safe = *shutdown_.t_s;
    h5.set_attribute(kGroup, "safe_mode_time_s", safe.value_or(NAN));
    h5.set_attribute(kGroup, "safe_mode_soc", b.safe_mode_soc);
    char line[256];
    std::snprintf(line, sizeof line,
                  "sun-blocking: mean kappa+ %.3f, kappa- %.3f, mean panel gain %.3f\n", kp.mean(),
                  km.mean(), gain.mean());
    std::string summary = line;
    if (safe)
      std::snprintf(line, sizeof line, "  state of charge %.3f -> %.3f, safe mode at %.1f s\n",
                    soc(0), soc(K - 1), *safe);
    else
      std::snprintf(line, sizeof line, "  state of charge %.3f -> %.3f, no safe mode\n", soc(0),
                    soc(K - 1));
    summary += line;
    // The paper's story: the target shadowed (its wings more than half
    // occulted on average), escaping and blocked again, until safe mode.
    std::vector<bool> shadowed(static_cast<std::size_t>(K));
    Eigen::VectorXd shadowed_flag(K);
    for (Eigen::Index k = 0; k < K; ++k) {
      shadowed[static_cast<std::size_t>(k)] = 0.5 * (kp(k) + km(k)) > kShadowedAbove;
      shadowed_flag(k) = shadowed[static_cast<std::size_t>(k)] ? 1.0 : 0.0;
    }
    h5.write_vector(g + "shadowed", shadowed_flag);
    const double duration = truth.t_s(K - 1) - truth.t_s(0);
    const double fraction = duration > 0.0 ? time_where(truth.t_s, shadowed) / duration : NAN;
    const std::vector<double> escapes = switch_times(truth.t_s, shadowed, false);
    const std::vector<double> blocks = switch_times(truth.t_s, shadowed, true);
    h5.set_attribute(kGroup, "shadowed_fraction", fraction);
    h5.set_attribute(kGroup, "escapes", static_cast<std::int64_t>(escapes.size()));
    h5.set_attribute(kGroup, "first_escape_s", escapes.empty() ? NAN : escapes.front());
    std::snprintf(line, sizeof line,
                  "  story: shadowed %.1f %% of the time (mean wing occultation > %.1f); ",
                  100.0 * fraction, kShadowedAbove);
    return summary + line + "escapes at " + times_text(escapes) + "; blocked again at " +
           times_text(blocks) + "\n";
  }

 private:
  SunBlockingSection section_;  // a copy: the instance may outlive the scenario
  LayoutModels<SunBlockingModel> models_;
  JointLayout truth_layout_;
  AgentShutdown shutdown_;  // the target's safe mode
  std::shared_ptr<const BatteryEnergy> battery_;
};

class SunBlockingPlugin final : public GamePlugin {
 public:
  std::string key() const override { return "sun_blocking"; }

  std::shared_ptr<const GameSection> read(MapReader r,
                                          const SectionContext& context) const override {
    const std::vector<AgentInfo>& agents = context.agents;
    constexpr double deg = std::numbers::pi / 180.0;
    auto sb = std::make_shared<SunBlockingSection>();
    SunBlockingParameters& p = sb->params;
    std::tie(p.blocker, p.target) = distinct_spacecraft(r, "blocker", "target", agents);
    {
      MapReader s = r.map("sun");
      p.sun_N = unit_from_ra_dec(s.number("right_ascension_deg", in_range(-360.0, 360.0)) * deg,
                                 s.number("declination_deg", in_range(-90.0, 90.0)) * deg);
      p.sun_angular_radius_rad = s.number("angular_radius_deg", 0.2666, in_open(0.0, 90.0)) * deg;
      p.irradiance_W_m2 = s.number("irradiance_W_m2", 1361.0, positive());
      p.sun_rings = static_cast<int>(s.integer("quadrature_rings", 2, 0, 10));
      s.finish();
    }
    p.disk_radius_m = r.number("disk_radius_m", positive());
    p.disk_normal_B = unit_vector(r, "disk_normal_B", Eigen::Vector3d::UnitX());
    p.eps_ray = r.number("eps_ray", 1e-3, positive());
    p.delta_lambda_m = r.number("delta_lambda_m", positive());
    p.delta_R_m = r.number("delta_R_m", positive());
    p.wing_inner_m = r.number("wing_inner_m", non_negative());
    p.wing_length_m = r.number("wing_length_m", positive());
    p.wing_width_m = r.number("wing_width_m", positive());
    p.wing_points_y = static_cast<int>(r.integer("wing_points_y", 3, 1, 20));
    p.wing_points_z = static_cast<int>(r.integer("wing_points_z", 2, 1, 20));
    p.efficiency = r.number("efficiency", in_range(1e-6, 1.0));
    p.eps_cos = r.number("eps_cos", 0.05, positive());
    p.bus_power_W = r.number("bus_power_W", non_negative());
    p.thrust_power_max_W = r.number("thrust_power_max_W", non_negative());
    p.eps_thrust_N = r.number("eps_thrust_N", 1e-3, positive());
    if (p.target >= 0) p.target_thrust_max_N = agents[p.target].thrust_max_N;
    sb->power_weight = r.number("power_weight", positive());
    MapReader b = r.map("battery");
    sb->battery.capacity_J = b.number("capacity_J", positive());
    sb->battery.initial_soc = b.number("initial_soc", in_range(0.0, 1.0));
    sb->battery.safe_mode_soc = b.number("safe_mode_soc", in_range(0.0, 1.0));
    sb->battery.clamp_width_J = b.number("clamp_width_J", 100.0, positive());
    b.finish();
    r.finish();
    return sb;
  }

  std::vector<OutputDataset> outputs() const override {
    const std::string g = std::string(kGroup) + "/";
    return {{g + "t_s", "K", "s",
             "sample times; group attributes `safe_mode_time_s` (NaN when none) and "
             "`safe_mode_soc`"},
            {g + "kappa_plus", "K", "1", "occultation of the plus wing (area average)"},
            {g + "kappa_minus", "K", "1", "occultation of the minus wing"},
            {g + "panel_gain", "K", "1", "smooth positive part of the array's Sun cosine"},
            {g + "p_gen_W", "K", "W", "generated power"},
            {g + "p_net_W", "K", "W", "net power: generated minus bus and thrust power (|F|)"},
            {g + "battery_energy_J", "K", "J", "the target's battery, integrated by the truth"},
            {g + "state_of_charge", "K", "1", "battery energy over capacity"},
            {g + "shadowed", "K", "0/1",
             "the wings' mean occultation (kappa_plus + kappa_minus) / 2 above 0.5; group "
             "attributes `shadowed_fraction` (of the game's time), `escapes` (switches to "
             "unshadowed) and `first_escape_s` (NaN when none)"}};
  }

  std::vector<SummaryField> summary_fields() const override {
    return {{"safe_mode_runs", SummaryField::Kind::kCount},
            {"safe_mode_time_s"},
            {"final_state_of_charge"},
            {"panel_gain"}};
  }

  RunFields summarize_run(const Hdf5Reader& h5) const override {
    const std::string g = std::string(kGroup) + "/";
    const Eigen::VectorXd soc = read_series(h5, g + "state_of_charge");
    RunFields f{{"final_state_of_charge", soc(soc.size() - 1)},
                {"panel_gain", read_series(h5, g + "panel_gain").mean()}};
    const double t = h5.double_attribute(kGroup, "safe_mode_time_s");
    if (std::isfinite(t)) {
      f["safe_mode_runs"] = 1.0;
      f["safe_mode_time_s"] = t;
    }
    return f;
  }

  std::string summary_text(const CampaignFields& f) const override {
    const auto safe = f.find("safe_mode_runs");
    const std::size_t safe_runs = safe == f.end() ? 0 : safe->second.size();
    return "  sun-blocking: safe mode in " + std::to_string(safe_runs) + " runs (median " +
           median_text(f, "safe_mode_time_s") + " s), final state of charge " +
           median_text(f, "final_state_of_charge") + ", panel gain " +
           median_text(f, "panel_gain") + " (medians over runs)\n";
  }
};

}  // namespace

std::unique_ptr<GameInstance> SunBlockingSection::build(const GameContext& context) const {
  return std::make_unique<SunBlockingInstance>(*this, context);
}

BatteryEnergy::BatteryEnergy(std::shared_ptr<const SunBlockingModel> model,
                             const JointLayout& layout, BatterySpec battery,
                             std::shared_ptr<std::optional<double>> safe_mode_t_s)
    : model_(std::move(model)),
      layout_(layout),
      battery_(battery),
      safe_mode_t_s_(std::move(safe_mode_t_s)),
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
  if (!*safe_mode_t_s_) *safe_mode_t_s_ = t;
}

void register_sun_blocking(PluginRegistry& registry) {
  registry.add(std::make_unique<const SunBlockingPlugin>());
}

}  // namespace wolf
