#include "wolf/games/jamming/plugin.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <tuple>
#include <vector>

#include "wolf/games/truth_states.hpp"

namespace wolf {
namespace {

constexpr const char* kGroup = "/metrics/jamming";
// The paper's threshold of a jammed link.
constexpr double kJammedBelow_dB = 5.0;

class JammingInstance final : public GameInstance {
 public:
  JammingInstance(const JammingSection& section, const GameContext& context)
      : section_(section),
        models_(layout_models<JammingModel>(context, section.station, section.params)),
        truth_layout_(context.truth_layout),
        intensity_(std::make_shared<DetectionIntensity>(models_.truth, truth_layout_)) {}

  void add_terms(Game& game) const override {
    const JammingParameters& p = section_.params;
    // The target maximises SINR, the jammer minimises it.
    game.players[p.target].costs.push_back(std::make_shared<AutoDiffStageCost<SinrStage>>(
        SinrStage{models_.planning}, -section_.sinr_weight));
    game.players[p.jammer].costs.push_back(std::make_shared<AutoDiffStageCost<SinrStage>>(
        SinrStage{models_.planning}, section_.sinr_weight));
    Constraint detection;
    detection.name = "detection_budget";
    detection.function =
        std::make_shared<AutoDiffConstraint<DetectionRate>>(DetectionRate{models_.planning});
    detection.owner = p.jammer;
    detection.timing = Constraint::Timing::kIntegral;
    detection.integral_bound = models_.planning->intensity_bound();
    detection.truth_integral = section_.detection;
    detection.convex_terms = {models_.planning->thruster_rate_term()};
    game.constraints.push_back(std::move(detection));
  }

  std::vector<GameTruthState> truth_states() const override {
    return {{intensity_, section_.detection}};
  }

  std::string write_metrics(Hdf5Writer& h5, const TruthResult& truth,
                            const GameTruthStates& states) const override {
    const Eigen::Index K = truth.t_s.size();
    const Eigen::VectorXd lambda = states.history(*intensity_, truth).col(0);
    Eigen::VectorXd sinr(K), sinr_db(K), c_Tg(K), c_JT(K), c_TJ(K), departure(K), range(K),
        p_det(K);
    for (Eigen::Index k = 0; k < K; ++k) {
      const auto q =
          models_.truth->evaluate<double>(truth.t_s(k), truth_stage(truth_layout_, truth, k));
      sinr(k) = q.sinr;
      sinr_db(k) = 10.0 * std::log10(q.sinr);
      c_Tg(k) = q.c_Tg;
      c_JT(k) = q.c_JT;
      c_TJ(k) = q.c_TJ;
      departure(k) = std::acos(std::clamp(q.c_Tg, -1.0, 1.0)) * 180.0 / std::numbers::pi;
      range(k) = q.range_m;
      p_det(k) = 1.0 - std::exp(-lambda(k));
    }
    const std::string g = std::string(kGroup) + "/";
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
    const double p_bar = section_.params.detection_bound;
    h5.set_attribute(kGroup, "p_bar", p_bar);
    char line[256];
    std::snprintf(line, sizeof line,
                  "jamming: SINR min %.2f dB, mean %.2f dB; final P_det %.4f (bound %.4f)\n",
                  sinr_db.minCoeff(), sinr_db.mean(), p_det(K - 1), p_bar);
    std::string summary = line;
    std::snprintf(line, sizeof line,
                  "  ground-pointing departure mean %.2f deg, range %.1f .. %.1f m\n",
                  departure.mean(), range.minCoeff(), range.maxCoeff());
    summary += line;
    // The paper's story: the target re-points once the SINR first drops
    // below 5 dB; its departure from the station before and after.
    std::vector<bool> jammed(static_cast<std::size_t>(K));
    for (Eigen::Index k = 0; k < K; ++k)
      jammed[static_cast<std::size_t>(k)] = sinr_db(k) < kJammedBelow_dB;
    const auto first = std::find(jammed.begin(), jammed.end(), true);
    const double first_s = first == jammed.end() ? NAN : truth.t_s(first - jammed.begin());
    std::vector<bool> after(jammed.size(), false);
    std::fill(after.begin() + (first - jammed.begin()), after.end(), true);
    std::vector<bool> before = after;
    before.flip();
    const double below_s = time_where(truth.t_s, jammed);
    const double mean_before = mean_where(truth.t_s, departure, before);
    const double mean_after = mean_where(truth.t_s, departure, after);
    h5.set_attribute(kGroup, "time_below_5dB_s", below_s);
    h5.set_attribute(kGroup, "first_below_5dB_s", first_s);
    h5.set_attribute(kGroup, "departure_mean_before_deg", mean_before);
    h5.set_attribute(kGroup, "departure_mean_after_deg", mean_after);
    if (std::isnan(first_s))
      std::snprintf(line, sizeof line, "  story: the SINR never drops below 5 dB\n");
    else
      std::snprintf(line, sizeof line,
                    "  story: SINR below 5 dB for %.0f s, first at %.0f s; ground-pointing "
                    "departure mean %.2f deg before, %.2f deg from then on\n",
                    below_s, first_s, mean_before, mean_after);
    return summary + line;
  }

 private:
  JammingSection section_;  // a copy: the instance may outlive the scenario
  LayoutModels<JammingModel> models_;
  JointLayout truth_layout_;
  std::shared_ptr<const DetectionIntensity> intensity_;
};

class JammingPlugin final : public GamePlugin {
 public:
  std::string key() const override { return "jamming"; }

  std::shared_ptr<const GameSection> read(MapReader r,
                                          const SectionContext& context) const override {
    const std::vector<AgentInfo>& agents = context.agents;
    constexpr double deg = std::numbers::pi / 180.0;
    auto j = std::make_shared<JammingSection>();
    JammingParameters& p = j->params;
    std::tie(p.target, p.jammer) = distinct_spacecraft(r, "target", "jammer", agents);
    {
      MapReader g = r.map("ground_station");
      j->station.latitude_rad = g.number("latitude_deg", in_range(-90.0, 90.0)) * deg;
      j->station.longitude_rad = g.number("longitude_deg", in_range(-180.0, 360.0)) * deg;
      j->station.altitude_m = g.number("altitude_m", 0.0, in_range(-500.0, 10000.0));
      j->station.gmst_at_epoch_rad = g.number("gmst_at_epoch_deg", 0.0) * deg;
      g.finish();
    }
    const std::size_t reported = r.diagnostics().list().size();
    p.g_min = r.number("g_min", 0.01, in_half_open(0.0, 0.5));
    const double target_bw = r.number("target_beamwidth_deg", in_range(1e-3, 359.0)) * deg;
    const double jammer_bw = r.number("jammer_beamwidth_deg", in_range(1e-3, 359.0)) * deg;
    // All three valid (an invalid mapping reads as zeros without a new error).
    if (r.diagnostics().list().size() == reported && target_bw > 0.0 && jammer_bw > 0.0) {
      p.target_beta = gain_beta(target_bw, p.g_min);
      p.jammer_beta = gain_beta(jammer_bw, p.g_min);
    }
    p.target_boresight_B = unit_vector(r, "target_boresight_B", Eigen::Vector3d::UnitX());
    p.jammer_boresight_B = unit_vector(r, "jammer_boresight_B", Eigen::Vector3d::UnitX());
    p.sigma_r = std::pow(10.0, r.number("sigma_r_dB", in_range(-30.0, 80.0)) / 10.0);
    p.d_eq_m = r.number("d_eq_m", positive());
    p.d_eps_m = r.number("d_eps_m", 1.0, positive());
    j->sinr_weight = r.number("sinr_weight", positive());
    MapReader d = r.map("detection");
    p.rf_rate_at_ref_per_s = d.number("rf_rate_at_ref_per_s", non_negative());
    p.rf_ref_range_m = d.number("ref_range_m", positive());
    p.thruster_rate_per_m_s2_s = d.number("thruster_rate_per_m_s2_s", non_negative());
    p.eps_accel_m_s2 = d.number("eps_accel_m_s2", 1e-4, positive());
    p.detection_bound = d.number("p_bar", in_range(1e-9, 1.0 - 1e-9));
    d.finish();
    if (p.jammer >= 0) p.jammer_mass_kg = agents[p.jammer].mass_kg;
    r.finish();
    return j;
  }

  std::vector<OutputDataset> outputs() const override {
    const std::string g = std::string(kGroup) + "/";
    return {{g + "t_s", "K", "s",
             "sample times; group attributes `p_bar` (the detection bound) and the story: "
             "`time_below_5dB_s`, `first_below_5dB_s` (NaN when never), "
             "`departure_mean_before_deg` and `departure_mean_after_deg` (before and from "
             "that time on)"},
            {g + "sinr", "K", "1", "SINR at the target (linear)"},
            {g + "sinr_dB", "K", "dB", "the same in decibels"},
            {g + "lambda_detection", "K", "1",
             "the jammer's detection intensity, integrated by the truth (CVODE); the detection "
             "budget's accounting reads it"},
            {g + "p_det", "K", "1", "detection probability 1 - exp(-lambda_detection)"},
            {g + "c_Tg", "K", "1", "cosine between the target's boresight and the station"},
            {g + "c_JT", "K", "1", "cosine between the jammer's boresight and the target"},
            {g + "c_TJ", "K", "1", "cosine between the target's boresight and the jammer"},
            {g + "ground_pointing_departure_deg", "K", "deg", "arccos(c_Tg)"},
            {g + "range_m", "K", "m", "target-jammer distance"}};
  }

  std::vector<SummaryField> summary_fields() const override {
    return {{"sinr_min_dB"}, {"sinr_mean_dB"}, {"final_p_det"}};
  }

  RunFields summarize_run(const Hdf5Reader& h5) const override {
    const std::string g = std::string(kGroup) + "/";
    const Eigen::VectorXd sinr = read_series(h5, g + "sinr_dB");
    const Eigen::VectorXd p = read_series(h5, g + "p_det");
    return {{"sinr_min_dB", sinr.minCoeff()},
            {"sinr_mean_dB", sinr.mean()},
            {"final_p_det", p(p.size() - 1)}};
  }

  std::string summary_text(const CampaignFields& f) const override {
    return "  jamming: SINR min " + median_text(f, "sinr_min_dB") + " dB, mean " +
           median_text(f, "sinr_mean_dB") + " dB, final P_det " + median_text(f, "final_p_det") +
           " (medians over runs)\n";
  }
};

}  // namespace

std::unique_ptr<GameInstance> JammingSection::build(const GameContext& context) const {
  return std::make_unique<JammingInstance>(*this, context);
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

void register_jamming(PluginRegistry& registry) {
  registry.add(std::make_unique<const JammingPlugin>());
}

}  // namespace wolf
