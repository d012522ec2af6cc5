#include "wolf/tube/robust_game.hpp"

#include <limits>

#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/game/quadratic_cost.hpp"
#include "wolf/tube/tightening.hpp"

namespace wolf {
namespace {

// Sliding pairs and Phi names of an agent, or an error message.
struct AgentPairs {
  SlidingPairs pairs;
  VectorLayout phi_layout, bound_layout;  // Phi per pair; P per kinematic pair, Gamma
  Eigen::VectorXd eta, phi_initial;
};

AgentPairs agent_pairs(const TrackedAgent& a, const WolfConfig& w) {
  AgentPairs out;
  if (a.kind == TrackedAgent::Kind::kSpacecraft) {
    out.pairs = spacecraft_pairs(w.lambda_translation_1_s, w.lambda_rotation_1_s);
    out.phi_layout =
        VectorLayout({{"phi_translation_m_s", 3, "m/s"}, {"phi_rotation_rad_s", 3, "rad/s"}});
    out.bound_layout =
        VectorLayout({{"position_bound_translation_m", 3, "m"}, {"attitude_bound_mrp", 1, "1"}});
    out.eta.resize(6);
    out.eta << Eigen::Vector3d::Constant(w.eta_translation_m_s2),
        Eigen::Vector3d::Constant(w.eta_rotation_rad_s2);
    out.phi_initial.resize(6);
    out.phi_initial << Eigen::Vector3d::Constant(w.phi_initial_translation_m_s),
        Eigen::Vector3d::Constant(w.phi_initial_rotation_rad_s);
  } else {  // double integrator: positions then velocities
    for (int j = 0; j < a.dim; ++j) {
      out.pairs.position.push_back(j);
      out.pairs.velocity.push_back(a.dim + j);
    }
    out.pairs.lambda = Eigen::VectorXd::Constant(a.dim, w.lambda_translation_1_s);
    out.phi_layout = VectorLayout({{"phi_m_s", a.dim, "m/s"}});
    out.bound_layout = VectorLayout({{"position_bound_m", a.dim, "m"}});
    out.eta = Eigen::VectorXd::Constant(a.dim, w.eta_translation_m_s2);
    out.phi_initial = Eigen::VectorXd::Constant(a.dim, w.phi_initial_translation_m_s);
  }
  return out;
}

void append(Eigen::VectorXd& v, int core_size, double fill, const Eigen::VectorXd& tail) {
  if (v.size() == 0) v = Eigen::VectorXd::Constant(core_size, fill);
  Eigen::VectorXd out(v.size() + tail.size());
  out << v, tail;
  v = std::move(out);
}

// The diagonal Hessian bound over the joint stage vector from its spec.
Eigen::VectorXd hessian_diagonal(const Game& game, const HessianBoundSpec& spec,
                                 const SourceMap& sources, std::vector<Diagnostic>& errors) {
  const JointLayout& L = game.layout;
  Eigen::VectorXd h = Eigen::VectorXd::Constant(L.nw(), spec.other);
  for (const auto& [key, value] : spec.blocks) {
    const std::string player = key.substr(0, key.find('.')), block = key.substr(key.find('.') + 1);
    bool found = false;
    for (int i = 0; i < L.players() && !found; ++i) {
      if (game.players[static_cast<std::size_t>(i)].name != player) continue;
      const DynamicsModel& model = *game.players[static_cast<std::size_t>(i)].model;
      for (const auto& [layout, offset] : {std::pair{&model.state_layout(), L.x_offset(i)},
                                           std::pair{&model.control_layout(), L.w_u_offset(i)}}) {
        const int at = layout->offset_of(block);
        if (at < 0) continue;
        for (const VectorBlock& b : layout->blocks())
          if (b.name == block) h.segment(offset + at, b.size).setConstant(value);
        found = true;
      }
    }
    if (!found)
      errors.push_back(
          sources.at(spec.path + "." + key,
                     "no player '" + player + "' with a state or control block '" + block + "'"));
  }
  return h;
}

}  // namespace

Eigen::VectorXd TubeGame::initial_state(int player, double alpha) const {
  const auto i = static_cast<std::size_t>(player);
  const Eigen::VectorXd& phi = phi_initial[i];
  Eigen::VectorXd z = Eigen::VectorXd::Zero(models[i]->bounds().tube_dim());
  z.head(phi.size()) = phi;
  z(z.size() - 1) = alpha;
  return z;
}

PlayerAugmentation tube_augmentation(const TubeInputs& inputs, const WolfConfig& wolf,
                                     TubeGame& tubes) {
  const WolfConfig& w = wolf;
  const double fraction = inputs.uncertainty_fraction;
  tubes.disturbance_fraction = inputs.disturbance_fraction;
  return [&inputs, &tubes, &w, fraction](std::vector<Player>& players) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    tubes.models.clear();
    tubes.phi_initial.clear();
    for (std::size_t i = 0; i < players.size(); ++i) {
      Player& p = players[i];
      const TrackedAgent& agent = inputs.agents[i];
      const AgentPairs ap = agent_pairs(agent, w);
      const int n = p.model->state_dim(), m = p.model->control_dim(), q = ap.pairs.size();
      auto bounds = std::make_shared<const TubeBounds>(
          *agent.plant, ap.pairs,
          agent.kind == TrackedAgent::Kind::kSpacecraft
              ? spacecraft_reference_states(p.x0, w.rate_bound_rad_s, spacecraft::kPlannedMrpBound)
              : std::vector<Eigen::VectorXd>{p.x0},
          w.coupling_margin, p.control_norm_bounds, fraction);
      TubeParameters params;
      params.model_error_bound = Eigen::VectorXd::Zero(q);
      params.eta = ap.eta;
      params.alpha_min = w.alpha_min_1_s;
      params.alpha_max = w.alpha_max_1_s;
      params.v_max = w.v_max_1_s2;
      auto model = std::make_shared<const TubeModel>(p.model, bounds, params, ap.phi_layout,
                                                     ap.bound_layout);
      tubes.models.push_back(model);
      tubes.phi_initial.push_back(ap.phi_initial);
      const int nz = bounds->tube_dim();
      Eigen::VectorXd x0(n + nz);
      x0 << p.x0, tubes.initial_state(static_cast<int>(i), w.alpha_initial_1_s);
      p.x0 = x0;
      // Phi never falls below eta / alpha_max along its dynamics, nor P below
      // zero; the box keeps a non-converged iterate from a zero-width layer.
      Eigen::VectorXd lo = Eigen::VectorXd::Zero(nz), hi = Eigen::VectorXd::Constant(nz, inf);
      lo.head(q) = ap.eta / w.alpha_max_1_s;
      lo(nz - 1) = w.alpha_min_1_s;
      hi(nz - 1) = w.alpha_max_1_s;
      // Trust region: Phi in units of its largest steady value D / alpha_min
      // (at full control) or its initial value, P in those over lambda,
      // alpha of its range.
      Eigen::VectorXd u_full = Eigen::VectorXd::Zero(m), D(q), z_rest = Eigen::VectorXd::Zero(nz);
      for (const NormBound& b : p.control_norm_bounds) u_full(b.offset) = b.max;
      z_rest(nz - 1) = w.alpha_max_1_s;
      bounds->disturbance(z_rest, u_full, D);
      Eigen::VectorXd scale(nz);
      scale.head(q) = x0.segment(n, q).cwiseMax((D + ap.eta) / w.alpha_min_1_s);
      const std::vector<int>& kinematic = bounds->kinematic_pairs();
      for (std::size_t k = 0; k < kinematic.size(); ++k)
        scale(q + static_cast<int>(k)) = scale(kinematic[k]) / ap.pairs.lambda(kinematic[k]);
      // Gamma in units of its steady value at sigma* = 0, |Phi_attitude| / lambda.
      if (const int g = bounds->attitude_bound_index(); g >= 0) {
        const std::vector<int>& att = bounds->attitude_pairs();
        scale(g) = scale(att).norm() / ap.pairs.lambda(att[0]);
      }
      scale(nz - 1) = w.alpha_max_1_s - w.alpha_min_1_s;
      append(p.x_lower, n, -inf, lo);
      append(p.x_upper, n, inf, hi);
      append(p.state_scale, n, 1.0, scale);
      append(p.u_lower, m, -inf, Eigen::VectorXd::Constant(1, -w.v_max_1_s2));
      append(p.u_upper, m, inf, Eigen::VectorXd::Constant(1, w.v_max_1_s2));
      p.model = model;
    }
  };
}

void make_robust(Game& game, const WolfConfig& wolf, const SourceMap& config_sources,
                 TubeGame& tubes) {
  const JointLayout& L = game.layout;
  tubes.views.clear();
  for (int i = 0; i < L.players(); ++i) {
    const TubeModel& model = *tubes.models[static_cast<std::size_t>(i)];
    tubes.views.push_back({L.x_offset(i), L.w_u_offset(i), L.x_offset(i) + model.tube_offset(),
                           std::shared_ptr<const TubeBounds>(tubes.models[i], &model.bounds())});
  }
  std::vector<Diagnostic> errors;
  for (Constraint& c : game.constraints) {
    Eigen::VectorXd h;
    double smoothing = 0.0, margin = 0.0;
    const auto configured = wolf.hessian_bounds.find(c.name);
    if (configured != wolf.hessian_bounds.end()) {
      h = hessian_diagonal(game, configured->second, config_sources, errors);
      smoothing = configured->second.gradient_smoothing;
    } else if (c.curvature.hessian_bound) {
      h = Eigen::VectorXd::Constant(L.nw(), *c.curvature.hessian_bound);
    } else {
      errors.push_back(config_sources.at("wolf.hessian_bounds." + c.name,
                                         "constraint '" + c.name +
                                             "' needs a bound on its Hessian for the tightening "
                                             "(no computed bound for it)"));
      continue;
    }
    if (const auto& players = c.curvature.relative_position_of) {
      // Between knots a row c 1-Lipschitz in the relative position d (a
      // distance r - |d|) has c'' <= |d''| <= a_a + a_b (the nominal
      // accelerations the bounded controls give), so knots held at
      // -(a_a + a_b) dt^2 / 8 keep the nominal inside in continuous time. The
      // differential drift of two spacecraft at close range (3 n^2 |d| +
      // 2 n |d'| ~ 1e-4 m/s^2 in LEO) is left out, two orders below thrust.
      const auto accel = [&](int i) {
        return tubes.models[static_cast<std::size_t>(i)]->bounds().control_acceleration();
      };
      margin = (accel(players->first) + accel(players->second)) * game.dt_s * game.dt_s / 8.0;
    }
    c.function =
        std::make_shared<TightenedConstraint>(c.function, tubes.views, h, smoothing, margin);
  }
  if (!errors.empty()) throw InputError(errors);
  for (int i = 0; i < L.players(); ++i) {
    Player& p = game.players[static_cast<std::size_t>(i)];
    Constraint authority;
    authority.name = "ancillary_authority_" + p.name;
    authority.function = std::make_shared<AncillaryAuthority>(tubes.views[i], p.control_norm_bounds,
                                                              tubes.disturbance_fraction);
    authority.owner = i;
    authority.timing = Constraint::Timing::kControl;
    game.constraints.push_back(std::move(authority));
    // 0.5 v_weight v^2 per second keeps the cutoff frequency from drifting.
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(L.m(i), L.m(i));
    R(tubes.models[i]->v_offset(), tubes.models[i]->v_offset()) = wolf.v_weight;
    p.costs.push_back(std::make_shared<QuadraticCost>(L, i, Eigen::MatrixXd::Zero(L.nx(), L.nx()),
                                                      R, Eigen::MatrixXd::Zero(L.nx(), L.nx()),
                                                      Eigen::VectorXd::Zero(L.nx())));
  }
  game.finalize();
}

}  // namespace wolf
