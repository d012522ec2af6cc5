#include "wolf/falcon/game_evaluator.hpp"

#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>

#include "wolf/core/finite_difference.hpp"
#include "wolf/core/scratch_view.hpp"
#include "wolf/falcon/scvx.hpp"

namespace wolf {

std::vector<InequalityBlock> inequality_blocks(const Game& game) {
  std::vector<InequalityBlock> blocks;
  int row = 0;
  auto add = [&](int constraint, int knot, InequalityBlock::Kind kind) {
    const int dim = game.constraints[constraint].function->dim();
    blocks.push_back({constraint, knot, kind, row, dim});
    row += dim;
  };
  for (int c = 0; c < static_cast<int>(game.constraints.size()); ++c) {
    const Constraint& con = game.constraints[c];
    if (con.timing == Constraint::Timing::kTerminal) {
      add(c, game.intervals, InequalityBlock::Kind::kNode);
      continue;
    }
    if (con.timing == Constraint::Timing::kIntegral) {
      add(c, -1, InequalityBlock::Kind::kIntegral);
      continue;
    }
    if (con.timing == Constraint::Timing::kControl) {
      for (int k = 0; k < game.intervals; ++k) add(c, k, InequalityBlock::Kind::kNode);
      continue;
    }
    for (int k = 1; k <= game.intervals; ++k) add(c, k, InequalityBlock::Kind::kNode);
    if (con.continuous_time)
      for (int k = 0; k < game.intervals; ++k) add(c, k, InequalityBlock::Kind::kAccumulator);
  }
  return blocks;
}

GameEvaluator::GameEvaluator(const Game& game) : game_(game), blocks_(inequality_blocks(game)) {
  for (const auto& b : blocks_) rows_ += b.dim;
  const JointLayout& L = game.layout;
  for (int i = 0; i < L.players(); ++i) {
    const Player& p = game.players[static_cast<std::size_t>(i)];
    rk4_.emplace_back(*p.model);
    const int n = p.model->state_dim(), m = p.model->control_dim();
    stage_x_.emplace_back(n);
    stage_dx_.emplace_back(n, n);
    stage_du_.emplace_back(n, m);
    A_.emplace_back(n, n);
    B_.emplace_back(n, m);
    knot_x_.emplace_back(n);
    held_stages_.emplace_back(static_cast<std::size_t>(4 * game.continuous_time_substeps),
                              Eigen::VectorXd(n));
    knot_u_.emplace_back(m);
    sub_x_.emplace_back(n);
    sub_next_.emplace_back(n);
    sub_dx_.emplace_back(n, n);
    sub_du_.emplace_back(n, m);
    dynamics_hessian_.emplace_back(n + m, n + m);
    sub_products_.push_back({Eigen::RowVectorXd(m), Eigen::RowVectorXd(m), Eigen::RowVectorXd(m),
                             Eigen::MatrixXd(n, m), Eigen::MatrixXd(n, n)});
    std::vector<int>& own = own_stage_.emplace_back();
    for (int j = 0; j < n; ++j) own.push_back(L.x_offset(i) + j);
    for (int j = 0; j < m; ++j) own.push_back(L.w_u_offset(i) + j);
  }
  moving_.assign(static_cast<std::size_t>(L.players()), 1);
  for (int k = 0; k <= game.intervals; ++k) single_knots_.push_back({k});
  every_knot_.resize(static_cast<std::size_t>(game.intervals));
  std::iota(every_knot_.begin(), every_knot_.end(), 0);
  w_.resize(L.nw());
  g_.resize(L.nw());
  row_.resize(L.nw());
  H_.resize(L.nw(), L.nw());
  int max_dim = 1;
  for (const auto& c : game.constraints) max_dim = std::max(max_dim, c.function->dim());
  c_.resize(max_dim);
  Jc_.resize(max_dim, L.nw());
}

double GameEvaluator::player_cost(int i, const GameTrajectory& z) {
  const Player& p = game_.players[i];
  double J = 0.0;
  for (int k = 0; k < game_.intervals; ++k) {
    z.stage_vector(game_.layout, k, w_);
    for (const auto& term : p.costs) J += game_.dt_s * term->stage_value(game_.time(k), w_);
  }
  z.stage_vector(game_.layout, game_.intervals, w_);
  for (const auto& term : p.costs) J += term->terminal_value(w_.head(game_.layout.nx()));
  return J;
}

double GameEvaluator::unilateral_cost(int i, const GameTrajectory& own,
                                      const GameTrajectory& others) {
  mixed_ = others;
  mixed_.X[i] = own.X[i];
  mixed_.U[i] = own.U[i];
  return player_cost(i, mixed_);
}

void GameEvaluator::player_cost_derivatives(int i, const GameTrajectory& z, int k, VecOut g,
                                            MatOut H) {
  const JointLayout& L = game_.layout;
  const Player& p = game_.players[i];
  const int n = L.n(i), m = L.m(i), xo = L.x_offset(i), uo = L.w_u_offset(i);
  z.stage_vector(L, k, w_);
  g.setZero();
  H.setZero();
  if (k == game_.intervals) {
    const int nx = L.nx();
    for (const auto& term : p.costs) {
      term->terminal_gradient(w_.head(nx), g_.head(nx));
      term->terminal_hessian(w_.head(nx), H_.topLeftCorner(nx, nx));
      g.head(n) += g_.segment(xo, n);
      H.topLeftCorner(n, n) += H_.block(xo, xo, n, n);
    }
    return;
  }
  const double t = game_.time(k), dt = game_.dt_s;
  auto H_own = H_.topLeftCorner(n + m, n + m);
  for (const auto& term : p.costs) {
    term->stage_gradient(t, w_, g_);
    term->stage_hessian(t, w_, own_stage_indices(i), H_own);
    g.head(n) += dt * g_.segment(xo, n);
    g.tail(m) += dt * g_.segment(uo, m);
    H += dt * H_own;
  }
}

void GameEvaluator::defect(int i, const GameTrajectory& z, int k, VecOut g) {
  rk4_[i].step(game_.time(k), game_.dt_s, z.X[i].col(k), z.U[i].col(k), g);
  g = z.X[i].col(k + 1) - g;
}

void GameEvaluator::defect_with_jacobians(int i, const GameTrajectory& z, int k, VecOut g, MatOut A,
                                          MatOut B) {
  rk4_[i].step_with_jacobians(game_.time(k), game_.dt_s, z.X[i].col(k), z.U[i].col(k), g, A, B);
  g = z.X[i].col(k + 1) - g;
}

void GameEvaluator::weighted_dynamics_hessian(int i, const GameTrajectory& z, int k,
                                              const VecRef& nu, MatOut H) {
  Eigen::MatrixXd& F = dynamics_hessian_[static_cast<std::size_t>(i)];
  rk4_[i].weighted_hessian(game_.time(k), game_.dt_s, z.X[i].col(k), z.U[i].col(k), nu, F);
  H = 0.5 * (F + F.transpose());
}

const std::vector<int>& GameEvaluator::block_knots(const InequalityBlock& b) const {
  return b.kind == InequalityBlock::Kind::kIntegral
             ? every_knot_
             : single_knots_[static_cast<std::size_t>(b.knot)];
}

// sum over the intervals of the integral of c, minus the bound: the same
// RK4-stage quadrature as the truth's continuous integral sees, not a
// rectangle rule at the knots.
void GameEvaluator::integral(const InequalityBlock& b, const GameTrajectory& z, VecOut out,
                             MatOut* J) {
  const Constraint& con = game_.constraints[b.constraint];
  const int nw = game_.layout.nw();
  out.setConstant(-con.integral_bound);
  if (J) J->setZero();
  for (int k = 0; k < game_.intervals; ++k) {
    if (!J) {
      load_knot(z, k);
      interval_integral(con, b.dim, k, /*cubic_penalty=*/false, out, nullptr);
      continue;
    }
    MatOut Jk = J->middleCols(k * nw, nw);
    load_knot(z, k);
    interval_integral(con, b.dim, k, /*cubic_penalty=*/false, out, &Jk);
  }
}

void GameEvaluator::block_value(const InequalityBlock& b, const GameTrajectory& z, VecOut c) {
  if (b.kind == InequalityBlock::Kind::kAccumulator) {
    accumulator(b, z, c, nullptr);
    return;
  }
  if (b.kind == InequalityBlock::Kind::kIntegral) {
    integral(b, z, c, nullptr);
  } else {
    z.stage_vector(game_.layout, b.knot, w_);
    game_.constraints[b.constraint].function->value(game_.time(b.knot), w_, c);
  }
  c.array() += game_.constraint_backoff;
}

void GameEvaluator::block_jacobian(const InequalityBlock& b, const GameTrajectory& z, VecOut c,
                                   MatOut J) {
  if (b.kind == InequalityBlock::Kind::kAccumulator) {
    accumulator(b, z, c, &J);
    return;
  }
  if (b.kind == InequalityBlock::Kind::kIntegral) {
    integral(b, z, c, &J);
  } else {
    z.stage_vector(game_.layout, b.knot, w_);
    game_.constraints[b.constraint].function->value_and_jacobian(game_.time(b.knot), w_, c, J);
  }
  c.array() += game_.constraint_backoff;
}

// Increment of y' = max(0, c)^3 over [t_k, t_k+1], minus eps (so the row
// reads "<= 0").
void GameEvaluator::accumulator(const InequalityBlock& b, const GameTrajectory& z, VecOut out,
                                MatOut* J) {
  out.setConstant(-game_.continuous_time_eps);
  const Constraint& con = game_.constraints[b.constraint];
  load_knot(z, b.knot);
  if (!J) {
    interval_integral(con, b.dim, b.knot, /*cubic_penalty=*/true, out, nullptr);
    return;
  }
  J->setZero();
  // A row met at every stage of the interval has a zero increment and a zero
  // Jacobian: the values alone (no sensitivities) tell whether any is not.
  if (!interval_integral(con, b.dim, b.knot, /*cubic_penalty=*/true, out, nullptr)) return;
  out.setConstant(-game_.continuous_time_eps);
  interval_integral(con, b.dim, b.knot, /*cubic_penalty=*/true, out, J);
}

void GameEvaluator::load_knot(const GameTrajectory& z, int k) {
  for (int p = 0; p < game_.layout.players(); ++p) {
    knot_x_[p] = z.X[p].col(k);
    knot_u_[p] = z.U[p].col(k);
  }
}

// Walks the RK4 stages of game.continuous_time_substeps sub-steps over
// [t_k, t_k+1] from knot_x_ under the held controls knot_u_ (load_knot's):
// at each stage w_ holds the stage vector (a player not moving_ at its
// held_stages_) and visit(s, t_s, weight) is called, weight the stage's
// quadrature weight times the sub-step. With sensitivities, sub_dx_ and
// sub_du_ hold the sub-step start's sensitivities to (x_k, u_k) and
// rk4_[p].stage(s, ...) gives the stage's own to the sub-step start.
template <class Visit>
void GameEvaluator::walk_interval_stages(int k, bool sensitivities, Visit&& visit) {
  const JointLayout& L = game_.layout;
  const int np = L.players(), S = game_.continuous_time_substeps;
  const double h = game_.dt_s / S;
  for (int p = 0; p < np; ++p) {
    sub_x_[p] = knot_x_[p];
    sub_dx_[p].setIdentity();
    sub_du_[p].setZero();
    w_.segment(L.w_u_offset(p), L.m(p)) = knot_u_[p];  // held over the interval
  }
  for (int j = 0; j < S; ++j) {
    const double t_sub = game_.time(k) + j * h;
    for (int p = 0; p < np; ++p) {
      if (!moving_[p]) continue;
      if (sensitivities)
        rk4_[p].step_with_jacobians(t_sub, h, sub_x_[p], knot_u_[p], sub_next_[p], A_[p], B_[p]);
      else
        rk4_[p].step(t_sub, h, sub_x_[p], knot_u_[p], sub_next_[p]);
    }
    for (int s = 0; s < 4; ++s) {
      for (int p = 0; p < np; ++p) {
        if (moving_[p]) {
          rk4_[p].stage_state(s, stage_x_[p]);
          w_.segment(L.x_offset(p), L.n(p)) = stage_x_[p];
        } else {
          w_.segment(L.x_offset(p), L.n(p)) = held_stages_[p][4 * j + s];
        }
      }
      visit(s, t_sub + Rk4Discretization::kStageTime[s] * h,
            h * Rk4Discretization::kStageWeight[s]);
    }
    for (int p = 0; p < np; ++p) {
      if (!moving_[p]) continue;
      sub_x_[p] = sub_next_[p];
      if (!sensitivities) continue;
      SubStepProducts& q = sub_products_[static_cast<std::size_t>(p)];
      q.A_du.noalias() = A_[p] * sub_du_[p];
      sub_du_[p] = q.A_du + B_[p];
      q.A_dx.noalias() = A_[p] * sub_dx_[p];
      sub_dx_[p] = q.A_dx;
    }
  }
}

void GameEvaluator::hold_stages(int k) {
  const JointLayout& L = game_.layout;
  std::size_t stage = 0;
  walk_interval_stages(k, false, [&](int, double, double) {
    for (int p = 0; p < L.players(); ++p)
      held_stages_[p][stage] = w_.segment(L.x_offset(p), L.n(p));
    ++stage;
  });
}

bool GameEvaluator::interval_integral(const Constraint& con, int d, int k, bool cubic_penalty,
                                      VecOut out, MatOut* J) {
  bool violated = false;
  const JointLayout& L = game_.layout;
  const auto& f = *con.function;
  const int np = L.players();
  walk_interval_stages(k, J != nullptr, [&](int s, double ts, double weight) {
    // Under the cubic penalty a stage where every row is met adds nothing:
    // its Jacobian is taken only where the value shows a violated row.
    if (J && !cubic_penalty)
      f.value_and_jacobian(ts, w_, c_.head(d), Jc_.topRows(d));
    else
      f.value(ts, w_, c_.head(d));
    const bool active = (c_.head(d).array() > 0.0).any();
    violated = violated || active;
    if (J && (active || !cubic_penalty)) {
      if (cubic_penalty) f.jacobian(ts, w_, Jc_.topRows(d));
      for (int p = 0; p < np; ++p)
        if (moving_[p]) rk4_[p].stage(s, stage_x_[p], stage_dx_[p], stage_du_[p]);
    }
    for (int r = 0; r < d; ++r) {
      const double pos = std::max(0.0, c_(r));
      out(r) += weight * (cubic_penalty ? pos * pos * pos : c_(r));
      const double dq = weight * (cubic_penalty ? 3.0 * pos * pos : 1.0);
      if (!J || dq == 0.0) continue;
      for (int p = 0; p < np; ++p) {
        if (!moving_[p]) continue;  // held: no sensitivity to this interval's variables
        // Chained to the interval's start through the sub-step's
        // sensitivities, row first: (g' dX/dx_j) d x_j / d(x_k, u_k).
        const int xo = L.x_offset(p), uo = L.w_u_offset(p), n = L.n(p), m = L.m(p);
        const auto Jx = Jc_.row(r).segment(xo, n);
        row_.head(n).noalias() = Jx * stage_dx_[p];
        J->row(r).segment(xo, n).noalias() += dq * row_.head(n) * sub_dx_[p];
        SubStepProducts& q = sub_products_[static_cast<std::size_t>(p)];
        q.row_du.noalias() = row_.head(n) * sub_du_[p];
        q.stage_du.noalias() = Jx * stage_du_[p];
        q.u_row = q.row_du + q.stage_du + Jc_.row(r).segment(uo, m);
        J->row(r).segment(uo, m).noalias() += dq * q.u_row;
      }
    }
  });
  return violated;
}

void GameEvaluator::stage_row_hessian(const ConstraintFunction& f, double t, const VecRef& nu,
                                      const std::vector<int>& columns, MatOut H) {
  auto J = view(scratch_.row_jacobian, f.dim(), game_.layout.nw());
  const auto D = central_difference_columns(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
        f.jacobian(t, x, J);
        g.noalias() = J.transpose() * nu;
      },
      w_, columns, scratch_.differences);
  const auto size = static_cast<Eigen::Index>(columns.size());
  // D's rows `columns` (an IndexedView would copy them)
  auto P = view(scratch_.principal, size, size);
  for (Eigen::Index c = 0; c < size; ++c)
    for (Eigen::Index r = 0; r < size; ++r) P(r, c) = D(columns[static_cast<std::size_t>(r)], c);
  H = 0.5 * (P + P.transpose());
}

void GameEvaluator::weighted_block_hessian(const InequalityBlock& b, const GameTrajectory& z, int k,
                                           const VecRef& nu, const std::vector<int>& players,
                                           MatOut H) {
  const JointLayout& L = game_.layout;
  const ConstraintFunction& f = *game_.constraints[b.constraint].function;
  std::vector<int>& columns = scratch_.columns;
  columns.clear();
  for (int i : players) {
    const std::vector<int>& own = own_stage_indices(i);
    const int size = k < game_.intervals ? L.n(i) + L.m(i) : L.n(i);
    columns.insert(columns.end(), own.begin(), own.begin() + size);
  }
  const auto size = static_cast<Eigen::Index>(columns.size());
  if (b.kind != InequalityBlock::Kind::kIntegral) {
    z.stage_vector(L, k, w_);
    stage_row_hessian(f, game_.time(k), nu, columns, H);
    return;
  }
  // Differences of nu' d(quadrature)/d(x_k, u_k) in the own columns: central
  // in the controls, where smoothed norms (a thrust's |u|_eps) are curved on
  // the scale eps and a forward difference's error would be h / eps of their
  // curvature, forward in the states, which reach the rows through the flow.
  // The other players' stages do not move with these columns and are held.
  const Constraint& con = game_.constraints[b.constraint];
  auto J = view(scratch_.interval_jacobian, b.dim, L.nw());
  auto value = view(scratch_.interval_value, b.dim);
  load_knot(z, k);
  hold_stages(k);
  struct EveryPlayerMovesAgain {
    std::vector<char>& moving;
    ~EveryPlayerMovesAgain() { std::fill(moving.begin(), moving.end(), 1); }
  } restore{moving_};
  std::fill(moving_.begin(), moving_.end(), 0);
  for (int i : players) moving_[i] = 1;
  auto gradient = [&](VecOut g) {
    value.setZero();
    J.setZero();
    MatOut Jk = J;
    interval_integral(con, b.dim, k, /*cubic_penalty=*/false, value, &Jk);
    for (Eigen::Index r = 0; r < size; ++r)
      g(r) = J.col(columns[static_cast<std::size_t>(r)]).dot(nu);
  };
  auto base = view(scratch_.base_gradient, size), lower = view(scratch_.lower_gradient, size);
  auto P = view(scratch_.principal, size, size);
  gradient(base);
  Eigen::Index c = 0;
  for (int i : players) {
    const int n = L.n(i), m = L.m(i);
    for (int j = 0; j < n + m; ++j, ++c) {
      const bool control = j >= n;
      double& v = control ? knot_u_[i](j - n) : knot_x_[i](j);
      const double v0 = v, h = 1e-6 * std::max(1.0, std::abs(v0));
      v = v0 + h;
      gradient(P.col(c));
      if (control) {
        v = v0 - h;
        gradient(lower);
        P.col(c) = (P.col(c) - lower) / (2.0 * h);
      } else {
        P.col(c) = (P.col(c) - base) / h;
      }
      v = v0;
    }
  }
  H = 0.5 * (P + P.transpose());
}

void GameEvaluator::residuals(const GameTrajectory& z, std::vector<Eigen::MatrixXd>& defects,
                              Eigen::VectorXd& h) {
  defects.resize(game_.players.size());
  for (int i = 0; i < game_.layout.players(); ++i) {
    defects[i].resize(game_.layout.n(i), game_.intervals);
    for (int k = 0; k < game_.intervals; ++k) defect(i, z, k, defects[i].col(k));
  }
  h.resize(rows_);
  for (const auto& b : blocks_) block_value(b, z, h.segment(b.first_row, b.dim));
}

void GameEvaluator::unilateral_private_rows(const GameTrajectory& candidate,
                                            const GameTrajectory& reference, Eigen::VectorXd& h) {
  bool mixed = false;
  for (const auto& b : blocks_) {
    const std::optional<int>& owner = game_.constraints[b.constraint].owner;
    if (!owner) continue;
    if (!mixed) mixed_ = reference;
    mixed = true;
    const auto i = static_cast<std::size_t>(*owner);
    mixed_.X[i] = candidate.X[i];
    mixed_.U[i] = candidate.U[i];
    block_value(b, mixed_, h.segment(b.first_row, b.dim));
    mixed_.X[i] = reference.X[i];
    mixed_.U[i] = reference.U[i];
  }
}

std::string GameEvaluator::largest_residual(const GameTrajectory& z) {
  std::vector<Eigen::MatrixXd> defects;
  Eigen::VectorXd h;
  residuals(z, defects, h);
  double worst = 0.0;
  std::string where;
  for (std::size_t i = 0; i < defects.size(); ++i)
    for (Eigen::Index k = 0; k < defects[i].cols(); ++k)
      if (const double v = defects[i].col(k).norm(); v > worst) {
        Eigen::Index j = 0;
        defects[i].col(k).cwiseAbs().maxCoeff(&j);
        worst = v;
        where = "dynamics of " + game_.players[i].name + " at knot " + std::to_string(k + 1) +
                ", mostly " +
                game_.players[i].model->state_layout().column_names()[static_cast<std::size_t>(j)];
      }
  for (const auto& b : blocks_) {
    const double v = h.segment(b.first_row, b.dim).cwiseMax(0.0).norm();
    if (v <= worst) continue;
    worst = v;
    where = game_.constraints[b.constraint].name;
    switch (b.kind) {
      case InequalityBlock::Kind::kNode:
        where += " at knot " + std::to_string(b.knot);
        break;
      case InequalityBlock::Kind::kAccumulator:
        where += " between knots " + std::to_string(b.knot) + " and " + std::to_string(b.knot + 1);
        break;
      case InequalityBlock::Kind::kIntegral:
        where += " over the horizon";
        break;
    }
  }
  if (where.empty()) return where;
  char value[32];
  std::snprintf(value, sizeof value, " (%.3g)", worst);
  return where + value;
}

double GameEvaluator::infeasibility(const GameTrajectory& z) {
  std::vector<Eigen::MatrixXd> defects;
  Eigen::VectorXd h;
  residuals(z, defects, h);
  return residual_norm(defects, h);
}

}  // namespace wolf
