#include "wolf/game/game.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "wolf/dynamics/rk4.hpp"

namespace wolf {

JointLayout::JointLayout(const std::vector<Player>& players) {
  for (const auto& p : players) {
    x_offset_.push_back(nx_);
    u_offset_.push_back(nu_);
    n_.push_back(p.model->state_dim());
    m_.push_back(p.model->control_dim());
    nx_ += p.model->state_dim();
    nu_ += p.model->control_dim();
  }
}

void Game::finalize() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (players.empty()) throw std::invalid_argument("a game needs at least one player");
  if (intervals < 1 || !(dt_s > 0.0)) throw std::invalid_argument("horizon must be positive");
  if (!(constraint_backoff >= 0.0)) throw std::invalid_argument("constraint back-off must be >= 0");
  for (auto& p : players) {
    const int n = p.model->state_dim(), m = p.model->control_dim();
    if (p.x0.size() != n) throw std::invalid_argument(p.name + ": x0 has wrong size");
    auto fill = [](Eigen::VectorXd& v, int size, double value) {
      if (v.size() == 0) v = Eigen::VectorXd::Constant(size, value);
      if (v.size() != size) throw std::invalid_argument("bound vector has wrong size");
    };
    fill(p.x_lower, n, -inf);
    fill(p.x_upper, n, inf);
    fill(p.u_lower, m, -inf);
    fill(p.u_upper, m, inf);
    fill(p.state_scale, n, 1.0);
    if (p.control_scale.size() == 0) {
      p.control_scale = Eigen::VectorXd::Ones(m);
      for (const auto& b : p.control_norm_bounds)
        if (b.offset >= 0 && b.offset + b.size <= m)
          p.control_scale.segment(b.offset, b.size).setConstant(b.max);
    }
    fill(p.control_scale, m, 1.0);
    if (!(p.control_scale.array() > 0.0).all())
      throw std::invalid_argument(p.name + ": control scales must be positive");
    if (!(p.state_scale.array() > 0.0).all())
      throw std::invalid_argument(p.name + ": state scales must be positive");
    for (const auto& b : p.control_norm_bounds)
      if (b.offset < 0 || b.offset + b.size > m || !(b.max > 0.0))
        throw std::invalid_argument(p.name + ": invalid control norm bound");
    for (const auto& b : p.state_norm_bounds)
      if (b.offset < 0 || b.offset + b.size > n || !(b.max > 0.0))
        throw std::invalid_argument(p.name + ": invalid state norm bound");
    if (p.costs.empty()) throw std::invalid_argument(p.name + ": a player needs a cost");
  }
  layout = JointLayout(players);
  for (const auto& c : constraints) {
    if (!c.function) throw std::invalid_argument(c.name + ": constraint without function");
    if (c.owner && (*c.owner < 0 || *c.owner >= layout.players()))
      throw std::invalid_argument(c.name + ": owner out of range");
    if (c.continuous_time && c.timing != Constraint::Timing::kPath)
      throw std::invalid_argument(c.name + ": only path constraints can be continuous-time");
    for (const Constraint::SmoothNormTerm& t : c.convex_terms) {
      const bool in_one_players_controls = [&] {
        for (int i = 0; i < layout.players(); ++i)
          if (t.offset >= layout.w_u_offset(i) &&
              t.offset + t.size <= layout.w_u_offset(i) + layout.m(i))
            return true;
        return false;
      }();
      if (c.timing != Constraint::Timing::kIntegral || t.row < 0 || t.row >= c.function->dim() ||
          t.size < 1 || !in_one_players_controls || !(t.eps > 0.0) || !(t.weight >= 0.0) ||
          !std::isfinite(t.scale) || !std::isfinite(t.weight))
        throw std::invalid_argument(c.name +
                                    ": a convex term needs an integral constraint, a row of it, "
                                    "one player's control block, eps > 0 and a weight >= 0");
    }
  }
  if (!(continuous_time_eps > 0.0)) throw std::invalid_argument("continuous-time eps must be > 0");
  if (continuous_time_substeps < 1)
    throw std::invalid_argument("continuous-time substeps must be >= 1");
}

void GameTrajectory::stage_vector(const JointLayout& layout, int k, VecOut w) const {
  for (int i = 0; i < layout.players(); ++i) {
    w.segment(layout.x_offset(i), layout.n(i)) = X[i].col(k);
    if (k < U[i].cols()) {
      w.segment(layout.w_u_offset(i), layout.m(i)) = U[i].col(k);
    } else {
      w.segment(layout.w_u_offset(i), layout.m(i)).setZero();
    }
  }
}

GameTrajectory zero_control_rollout(const Game& game) {
  GameTrajectory z;
  for (const auto& p : game.players) {
    const int n = p.model->state_dim(), m = p.model->control_dim();
    Eigen::MatrixXd X(n, game.intervals + 1);
    Eigen::MatrixXd U = Eigen::MatrixXd::Zero(m, game.intervals);
    X.col(0) = p.x0;
    Rk4Discretization rk4(*p.model);
    Eigen::VectorXd next(n);
    for (int k = 0; k < game.intervals; ++k) {
      rk4.step(game.time(k), game.dt_s, X.col(k), U.col(k), next);
      X.col(k + 1) = next;
    }
    z.X.push_back(std::move(X));
    z.U.push_back(std::move(U));
  }
  return z;
}

}  // namespace wolf
