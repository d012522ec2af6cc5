#include "wolf/falcon/nash_certificate.hpp"

#include <cmath>
#include <limits>

namespace wolf {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool involves(const Constraint& c, int player) {
  return !c.owner || *c.owner == player;
}
}  // namespace

PlayerProblem::PlayerProblem(GameEvaluator& evaluator, int player, const GameTrajectory& fixed)
    : evaluator_(evaluator),
      game_(evaluator.game()),
      player_(player),
      n_(evaluator.game().layout.n(player)),
      m_(evaluator.game().layout.m(player)),
      K_(evaluator.game().intervals),
      mixed_(fixed) {
  const Player& p = game_.players[player];
  variables_ = K_ * (n_ + m_) + n_;
  for (const auto& b : evaluator.blocks()) {
    if (!involves(game_.constraints[b.constraint], player)) continue;
    InequalityBlock local = b;
    local.first_row = ineq_rows_;
    blocks_.push_back(local);
    ineq_rows_ += b.dim;
  }
  for (int k = 0; k <= K_; ++k) {
    if (k < K_)
      for (const auto& b : p.control_norm_bounds)
        norm_rows_.push_back({k, n_ + b.offset, b.size, b.max});
    if (k > 0)
      for (const auto& b : p.state_norm_bounds) norm_rows_.push_back({k, b.offset, b.size, b.max});
  }
  constraints_ = K_ * n_ + ineq_rows_ + static_cast<int>(norm_rows_.size());
  walk_jacobian(nullptr, [&](int r, int c, double) { jacobian_pattern_.add(r, c); });
  for (int k = 0; k <= K_; ++k)
    for (int a = 0; a < block_size(k); ++a)
      for (int b = 0; b <= a; ++b) hessian_pattern_.add(x_var(k) + a, x_var(k) + b);
}

void PlayerProblem::lagrangian_gradient(const Vec& z, double obj_factor, const Vec& lambda,
                                        VecOut out) {
  gradient(z, out);
  out *= obj_factor;
  walk_jacobian(&z, [&](int r, int c, double v) { out(c) += lambda(r) * v; });
}

void PlayerProblem::hessian_values(const Vec& z, double obj_factor, const Vec& lambda,
                                   double* values) {
  const int n_var = variables_;
  Eigen::VectorXd zp(n_var), zm(n_var), gp(n_var), gm(n_var), step = Eigen::VectorXd::Zero(n_var);
  std::vector<Eigen::MatrixXd> H;
  for (int k = 0; k <= K_; ++k) H.emplace_back(block_size(k), block_size(k));
  for (int j = 0; j < n_ + m_; ++j) {
    zp = z;
    zm = z;
    for (int k = 0; k <= K_; ++k) {
      if (j >= block_size(k)) continue;
      const int v = x_var(k) + j;
      step(v) = 1e-6 * std::max(1.0, std::abs(z(v)));
      zp(v) += step(v);
      zm(v) -= step(v);
    }
    lagrangian_gradient(zp, obj_factor, lambda, gp);
    lagrangian_gradient(zm, obj_factor, lambda, gm);
    for (int k = 0; k <= K_; ++k) {
      if (j >= block_size(k)) continue;
      H[k].col(j) = (gp - gm).segment(x_var(k), block_size(k)) / (2.0 * step(x_var(k) + j));
    }
  }
  int e = 0;
  for (int k = 0; k <= K_; ++k)
    for (int a = 0; a < block_size(k); ++a)
      for (int b = 0; b <= a; ++b) values[e++] = 0.5 * (H[k](a, b) + H[k](b, a));
}

const GameTrajectory& PlayerProblem::at(const Vec& z) {
  for (int k = 0; k <= K_; ++k) mixed_.X[player_].col(k) = z.segment(x_var(k), n_);
  for (int k = 0; k < K_; ++k) mixed_.U[player_].col(k) = z.segment(u_var(k), m_);
  return mixed_;
}

GameTrajectory PlayerProblem::trajectory(const Eigen::VectorXd& z) const {
  GameTrajectory t = mixed_;
  for (int k = 0; k <= K_; ++k) t.X[player_].col(k) = z.segment(x_var(k), n_);
  for (int k = 0; k < K_; ++k) t.U[player_].col(k) = z.segment(u_var(k), m_);
  return t;
}

void PlayerProblem::bounds(VecOut xl, VecOut xu, VecOut gl, VecOut gu) const {
  const Player& p = game_.players[player_];
  xl.segment(0, n_) = p.x0;
  xu.segment(0, n_) = p.x0;
  for (int k = 1; k <= K_; ++k) {
    xl.segment(x_var(k), n_) = p.x_lower;
    xu.segment(x_var(k), n_) = p.x_upper;
  }
  for (int k = 0; k < K_; ++k) {
    xl.segment(u_var(k), m_) = p.u_lower;
    xu.segment(u_var(k), m_) = p.u_upper;
  }
  gl.head(K_ * n_).setZero();
  gu.head(K_ * n_).setZero();
  gl.segment(K_ * n_, ineq_rows_).setConstant(-kInf);
  gu.segment(K_ * n_, ineq_rows_).setZero();
  const int base = K_ * n_ + ineq_rows_;
  for (std::size_t r = 0; r < norm_rows_.size(); ++r) {
    gl(base + static_cast<int>(r)) = -kInf;
    gu(base + static_cast<int>(r)) = norm_rows_[r].max * norm_rows_[r].max;
  }
}

void PlayerProblem::initial_point(VecOut z) const {
  for (int k = 0; k <= K_; ++k) z.segment(x_var(k), n_) = mixed_.X[player_].col(k);
  for (int k = 0; k < K_; ++k) z.segment(u_var(k), m_) = mixed_.U[player_].col(k);
}

double PlayerProblem::objective(const Vec& z) {
  return evaluator_.player_cost(player_, at(z));
}

void PlayerProblem::gradient(const Vec& z, VecOut grad) {
  const GameTrajectory& t = at(z);
  Eigen::VectorXd g(n_ + m_);
  Eigen::MatrixXd H(n_ + m_, n_ + m_);
  for (int k = 0; k < K_; ++k) {
    evaluator_.player_cost_derivatives(player_, t, k, g, H);
    grad.segment(x_var(k), n_ + m_) = g;
  }
  evaluator_.player_cost_derivatives(player_, t, K_, g.head(n_), H.topLeftCorner(n_, n_));
  grad.segment(x_var(K_), n_) = g.head(n_);
}

void PlayerProblem::constraints(const Vec& z, VecOut g) {
  const GameTrajectory& t = at(z);
  Eigen::VectorXd d(n_);
  for (int k = 0; k < K_; ++k) {
    evaluator_.defect(player_, t, k, d);
    g.segment(k * n_, n_) = d;
  }
  for (const auto& b : blocks_)
    evaluator_.block_value(b, t, g.segment(K_ * n_ + b.first_row, b.dim));
  const int base = K_ * n_ + ineq_rows_;
  for (std::size_t r = 0; r < norm_rows_.size(); ++r) {
    const NormRow& nr = norm_rows_[r];
    g(base + static_cast<int>(r)) = z.segment(x_var(nr.knot) + nr.offset, nr.size).squaredNorm();
  }
}

template <class Emit>
void PlayerProblem::walk_jacobian(const Vec* z, Emit&& emit) {
  const bool values = z != nullptr;
  const JointLayout& L = game_.layout;
  const GameTrajectory* t = values ? &at(*z) : nullptr;
  Eigen::VectorXd d(n_);
  Eigen::MatrixXd A(n_, n_), B(n_, m_);
  for (int k = 0; k < K_; ++k) {
    if (values) evaluator_.defect_with_jacobians(player_, *t, k, d, A, B);
    for (int r = 0; r < n_; ++r) {
      const int row = k * n_ + r;
      emit(row, x_var(k + 1) + r, 1.0);
      for (int c = 0; c < n_; ++c) emit(row, x_var(k) + c, values ? -A(r, c) : 0.0);
      for (int c = 0; c < m_; ++c) emit(row, u_var(k) + c, values ? -B(r, c) : 0.0);
    }
  }
  Eigen::VectorXd cv;
  Eigen::MatrixXd J;
  for (const auto& b : blocks_) {
    const std::vector<int>& knots = evaluator_.block_knots(b);
    if (values) {
      cv.resize(b.dim);
      J.resize(b.dim, L.nw() * static_cast<int>(knots.size()));
      evaluator_.block_jacobian(b, *t, cv, J);
    }
    for (int j = 0; j < b.dim; ++j) {
      const int row = K_ * n_ + b.first_row + j;
      for (std::size_t q = 0; q < knots.size(); ++q) {
        const int k = knots[q], off = static_cast<int>(q) * L.nw();
        for (int c = 0; c < n_; ++c)
          emit(row, x_var(k) + c, values ? J(j, off + L.x_offset(player_) + c) : 0.0);
        if (k < K_)
          for (int c = 0; c < m_; ++c)
            emit(row, u_var(k) + c, values ? J(j, off + L.w_u_offset(player_) + c) : 0.0);
      }
    }
  }
  const int base = K_ * n_ + ineq_rows_;
  for (std::size_t r = 0; r < norm_rows_.size(); ++r) {
    const NormRow& nr = norm_rows_[r];
    const int first = x_var(nr.knot) + nr.offset;
    for (int c = 0; c < nr.size; ++c)
      emit(base + static_cast<int>(r), first + c, values ? 2.0 * (*z)(first + c) : 0.0);
  }
}

void PlayerProblem::jacobian_values(const Vec& z, double* values) {
  int e = 0;
  walk_jacobian(&z, [&](int, int, double v) { values[e++] = v; });
}

std::vector<NashGap> nash_certificate(GameEvaluator& evaluator, const GameTrajectory& equilibrium,
                                      const IpoptOptions& options) {
  IpoptSolver solver(options);
  std::vector<NashGap> gaps;
  const Game& game = evaluator.game();
  for (int i = 0; i < game.layout.players(); ++i) {
    NashGap gap;
    gap.player = game.players[i].name;
    gap.equilibrium_cost = evaluator.player_cost(i, equilibrium);
    PlayerProblem problem(evaluator, i, equilibrium);
    const NlpResult r = solver.solve(problem);
    gap.status = r.status;
    gap.message = r.message;
    gap.iterations = r.iterations;
    if (r.x.size() == problem.variable_count()) {
      gap.best_response = problem.trajectory(r.x);
      gap.best_response_cost = evaluator.player_cost(i, gap.best_response);
      gap.best_response_infeasibility = evaluator.infeasibility(gap.best_response);
    } else {
      gap.best_response_cost = NAN;
      gap.best_response_infeasibility = NAN;
    }
    gap.gap = gap.equilibrium_cost - gap.best_response_cost;
    gap.relative_gap = gap.gap / std::max(std::abs(gap.equilibrium_cost), 1e-12);
    gaps.push_back(gap);
  }
  return gaps;
}

}  // namespace wolf
