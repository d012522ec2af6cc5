#include "wolf/falcon/convex_subproblem.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>

#include "wolf/core/scratch_view.hpp"
#include "wolf/falcon/scvx.hpp"
#include "wolf/game/smooth.hpp"

namespace wolf {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

// Adds max(-lambda_min, 0) I so the block is positive semidefinite. Eigen's
// symmetric eigensolver allocates its workspaces unless its matrix type has a
// fixed maximum size: blocks of up to Scratch::kSmallBlock rows (every
// player's own block of the shipped games) are decomposed with such a solver
// kept between calls, larger ones with a dynamic one (so in add_psd_part).
void ConvexSubproblem::make_psd(Eigen::MatrixXd& H) const {
  H = 0.5 * (H + H.transpose());
  double lambda_min = 0.0;
  if (H.rows() <= Scratch::kSmallBlock) {
    scratch_.small = H;
    lambda_min = scratch_.eigen.compute(scratch_.small, Eigen::EigenvaluesOnly).eigenvalues()(0);
  } else {
    lambda_min =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H, Eigen::EigenvaluesOnly).eigenvalues()(0);
  }
  if (lambda_min < 0.0) H.diagonal().array() -= lambda_min;
}

// Adds to `sum` the positive semidefinite part of the symmetric part of H
// (negative eigenvalues clipped to zero): V max(Lambda, 0) V'. The product is
// taken on dynamic matrices (views of buffers that only grow) for small
// blocks too, as Eigen's kernels for fixed-maximum matrices round it
// differently.
void ConvexSubproblem::add_psd_part(const Eigen::Ref<const Eigen::MatrixXd>& H, MatOut sum) const {
  const Eigen::Index n = H.rows();
  if (n > Scratch::kSmallBlock) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (H + H.transpose()));
    const Eigen::MatrixXd part = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
                                 eig.eigenvectors().transpose();
    sum += part;
    return;
  }
  scratch_.small = 0.5 * (H + H.transpose());
  scratch_.eigen.compute(scratch_.small);
  auto V = view(scratch_.eigenvectors, n, n), VD = view(scratch_.scaled, n, n),
       part = view(scratch_.part, n, n);
  V = scratch_.eigen.eigenvectors();
  VD = V * scratch_.eigen.eigenvalues().cwiseMax(0.0).asDiagonal();
  part.noalias() = VD * V.transpose();
  sum += part;
}

namespace {

// The exact terms' phi(a) = sqrt(|a|^2 + eps^2) - eps at a = s u, its
// gradient a / S in a and Hessian (s^2 / S) (I - a a' / S^2) in u, S =
// sqrt(|a|^2 + eps^2). A row holds the remainder phi(a) - phi(abar) -
// grad phi(abar)' (a - abar) over the linearisation at the reference abar.
void exact_gradient(const Eigen::VectorXd& a, double eps, Eigen::VectorXd& gradient) {
  gradient = a / smooth_magnitude(a, eps);
}

// Into H, with `unit` a's direction a / S (both kept by the caller).
void exact_hessian(const Eigen::VectorXd& a, double s, double eps, Eigen::VectorXd& unit,
                   Eigen::MatrixXd& H) {
  const double S = smooth_magnitude(a, eps);
  unit = a / S;
  H.noalias() = -unit * unit.transpose();
  H.diagonal().array() += 1.0;
  H *= s * s / S;
}

}  // namespace

ConvexSubproblem::ConvexSubproblem(GameEvaluator& evaluator)
    : evaluator_(evaluator),
      game_(evaluator.game()),
      layout_(evaluator.game().layout),
      K_(evaluator.game().intervals) {
  const int N = layout_.players();
  int var = 0, row = 0;
  for (int i = 0; i < N; ++i) {
    player_offset_.push_back(var);
    stride_.push_back(2 * layout_.n(i) + layout_.m(i));
    var += K_ * stride_[i] + layout_.n(i);
  }
  zeta_offset_ = var;
  variables_ = var + evaluator.inequality_rows();
  for (int i = 0; i < N; ++i) {
    dyn_row_offset_.push_back(row);
    row += K_ * layout_.n(i);
  }
  ineq_row_offset_ = row;
  row += evaluator.inequality_rows();
  convex_row_offset_ = row;
  convex_rows_at_.assign(N, std::vector<std::vector<int>>(K_ + 1));
  for (int i = 0; i < N; ++i) {
    const Player& p = game_.players[i];
    for (int k = 0; k <= K_; ++k) {
      auto add = [&](int offset, const NormBound& b) {
        convex_rows_at_[i][k].push_back(static_cast<int>(convex_rows_.size()));
        convex_rows_.push_back({i, k, offset + b.offset, b.size, b.max});
      };
      if (k < K_)
        for (const auto& b : p.control_norm_bounds) add(layout_.n(i), b);
      if (k > 0)
        for (const auto& b : p.state_norm_bounds) add(0, b);
    }
  }
  constraints_ = row + static_cast<int>(convex_rows_.size());
  for (const auto& b : evaluator.blocks()) {
    const std::optional<int>& owner = game_.constraints[b.constraint].owner;
    std::vector<bool> in(N, !owner);
    if (owner) in[*owner] = true;
    block_players_.push_back(std::move(in));
  }
  build_exact_terms();

  walk_jacobian(nullptr, [&](int r, int c, double) { jacobian_pattern_.add(r, c); });
  walk_hessian(nullptr, 0.0, nullptr, [&](int r, int c, double) { hessian_pattern_.add(r, c); });

  A_.resize(N);
  B_.resize(N);
  H_.resize(N);
  rhs_.resize(N);
  grad_.resize(N);
  defects_.resize(N);
  for (int i = 0; i < N; ++i) {
    const int n = layout_.n(i), m = layout_.m(i);
    A_[i].assign(K_, Eigen::MatrixXd(n, n));
    B_[i].assign(K_, Eigen::MatrixXd(n, m));
    rhs_[i].assign(K_, Eigen::VectorXd(n));
    for (int k = 0; k <= K_; ++k) {
      H_[i].emplace_back(block_size(i, k), block_size(i, k));
      grad_[i].emplace_back(block_size(i, k));
    }
    defects_[i].resize(n, K_);
  }
  for (const auto& b : evaluator.blocks())
    Jc_.emplace_back(b.dim, layout_.nw() * static_cast<int>(evaluator.block_knots(b).size()));
  cbar_.resize(evaluator.inequality_rows());
  row_upper_.resize(evaluator.inequality_rows());
}

// Every integral row's declared convex terms at every knot, in the players
// the row is linearised in (a term of a player held at the reference is a
// constant there and stays in the linearisation).
void ConvexSubproblem::build_exact_terms() {
  const auto& blocks = evaluator_.blocks();
  exact_terms_of_row_.resize(static_cast<std::size_t>(evaluator_.inequality_rows()));
  exact_terms_at_.assign(layout_.players(), std::vector<std::vector<int>>(K_ + 1));
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].kind != InequalityBlock::Kind::kIntegral) continue;
    const Constraint& con = game_.constraints[blocks[b].constraint];
    for (int k = 0; k < K_; ++k)
      for (int p = 0; p < layout_.players(); ++p)
        for (const Constraint::SmoothNormTerm& t : con.convex_terms) {
          const int first = layout_.w_u_offset(p);
          if (!linearised_in(b, p) || t.offset < first || t.offset >= first + layout_.m(p))
            continue;
          const int row = blocks[b].first_row + t.row;
          exact_terms_of_row_[static_cast<std::size_t>(row)].push_back(
              static_cast<int>(exact_terms_.size()));
          exact_terms_at_[p][k].push_back(static_cast<int>(exact_terms_.size()));
          exact_terms_.push_back(
              {row, p, k, t.offset - first, t.size, t.scale, t.eps, t.weight * game_.dt_s});
        }
  }
}

const Eigen::VectorXd& ConvexSubproblem::scaled_controls(const Vec& z, const ExactTerm& t) const {
  scratch_.a = t.scale * z.segment(u_var(t.player, t.knot) + t.offset, t.size);
  return scratch_.a;
}

bool ConvexSubproblem::linearize(const GameTrajectory& reference) {
  reference_ = reference;
  cost_sum_ = 0.0;
  bool finite = true;
  exact_reference_.resize(exact_terms_.size());
  for (std::size_t e = 0; e < exact_terms_.size(); ++e) {
    const ExactTerm& t = exact_terms_[e];
    ExactReference& r = exact_reference_[e];
    r.a = t.scale * reference.U[t.player].col(t.knot).segment(t.offset, t.size);
    r.value = smooth_norm(r.a, t.eps);
    exact_gradient(r.a, t.eps, r.gradient);
  }
  for (int i = 0; i < layout_.players(); ++i) {
    cost_sum_ += evaluator_.player_cost(i, reference);
    for (int k = 0; k < K_; ++k) {
      const auto g = defects_[i].col(k);
      evaluator_.defect_with_jacobians(i, reference, k, g, A_[i][k], B_[i][k]);
      // F(xbar, ubar) = xbar_{k+1} - g
      auto Ax = view(scratch_.Ax, layout_.n(i)), Bu = view(scratch_.Bu, layout_.n(i));
      Ax.noalias() = A_[i][k] * reference.X[i].col(k);
      Bu.noalias() = B_[i][k] * reference.U[i].col(k);
      rhs_[i][k] = reference.X[i].col(k + 1) - g - Ax - Bu;
      finite = finite && A_[i][k].allFinite() && B_[i][k].allFinite() && rhs_[i][k].allFinite();
    }
    for (int k = 0; k <= K_; ++k) {
      evaluator_.player_cost_derivatives(i, reference, k, grad_[i][k], H_[i][k]);
      finite = finite && grad_[i][k].allFinite() && H_[i][k].allFinite();
      if (!finite) continue;
      make_psd(H_[i][k]);
      if (k < K_ && dynamics_curvature_ && penalty_) add_dynamics_curvature(i, k);
      // Proximal term (rho_p / 2) |dz|^2 in trust-region-scaled states and
      // raw controls: damps the best-response iteration of strongly coupled
      // games and leaves the fixed point (the equilibrium) unchanged.
      const int n = layout_.n(i);
      H_[i][k].diagonal().head(n).array() +=
          proximal_weight_ / game_.players[i].state_scale.array().square();
      if (k < K_) H_[i][k].diagonal().tail(layout_.m(i)).array() += proximal_weight_;
    }
  }
  const auto& blocks = evaluator_.blocks();
  Eigen::VectorXd& wbar = scratch_.w_stage;
  wbar.resize(layout_.nw());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto c = cbar_.segment(blocks[b].first_row, blocks[b].dim);
    evaluator_.block_jacobian(blocks[b], reference, c, Jc_[b]);
    // A private row is linearised in its owner's variables only: the other
    // players' columns are dropped (their variables stay at the reference).
    const std::vector<int>& knots = evaluator_.block_knots(blocks[b]);
    for (std::size_t q = 0; q < knots.size(); ++q) {
      const auto off = static_cast<Eigen::Index>(q) * layout_.nw();
      for (int p = 0; p < layout_.players(); ++p) {
        if (linearised_in(b, p)) continue;
        Jc_[b].middleCols(off + layout_.x_offset(p), layout_.n(p)).setZero();
        Jc_[b].middleCols(off + layout_.w_u_offset(p), layout_.m(p)).setZero();
      }
    }
    finite = finite && Jc_[b].allFinite();
    // The linearised rows read J w - zeta <= J wbar - cbar.
    auto upper = row_upper_.segment(blocks[b].first_row, blocks[b].dim);
    upper = -c;
    for (std::size_t q = 0; q < knots.size(); ++q) {
      reference_.stage_vector(layout_, knots[q], wbar);
      auto Jw = view(scratch_.Jw, blocks[b].dim);
      Jw.noalias() =
          Jc_[b].middleCols(static_cast<Eigen::Index>(q) * layout_.nw(), layout_.nw()) * wbar;
      upper += Jw;
    }
  }
  finite = finite && cbar_.allFinite() && std::isfinite(cost_sum_);
  if (finite && row_curvature_ && penalty_) add_row_curvature();
  return finite;
}

// SQP's Lagrangian Hessian for the penalised rows: the linearised rows carry
// no curvature, so near the minimum of a convex term of a row (e.g. a
// smoothed thrust norm in a rate at small thrust) the model
// over-predicts every step's reduction and the trust region stalls. Each row
// r gets the weight nu_r = mu_r + w max(0, c_r), the derivative of the
// penalty mu zeta + (w/2) zeta^2 at the reference; nu' Hess c at each knot the
// block reads enters the own block of each player the row is linearised in
// (every player for a shared row, the owner for a private one) by its PSD
// part only, so concave rows (a minimum distance) keep the inner
// linearisation of the convex-concave procedure. An integral row's is each
// interval's quadrature in its knot's variables, the flow between the knots
// included: a rate read through an attitude that slews between the knots is
// curved in the knot's rates and torques, which the rate's Hessian at the
// knot does not see (a budget on such a rate, active, then costs ~10 SCP
// iterations per receding-horizon step in accepted steps of ratio ~0.4
// alternating with rejected ones: docs/results.md).
// The added terms vanish at a fixed point: the equilibrium does not move.
void ConvexSubproblem::add_row_curvature() {
  const auto& blocks = evaluator_.blocks();
  std::vector<int>& players = scratch_.players;
  auto& own_blocks = scratch_.own_blocks;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    const InequalityBlock& b = blocks[bi];
    if (b.kind == InequalityBlock::Kind::kAccumulator) continue;
    auto nu = view(scratch_.nu, b.dim);
    nu = penalty_->mu.segment(b.first_row, b.dim) +
         penalty_->weight * cbar_.segment(b.first_row, b.dim).cwiseMax(0.0);
    if (!(nu.array() > 0.0).any()) continue;
    for (int k : evaluator_.block_knots(b)) {
      // Only the own blocks of the players the row is linearised in enter
      // the model: the Hessian is taken in their variables alone.
      // Each player's block: its states and controls, its states alone at knot K.
      players.clear();
      own_blocks.clear();
      Eigen::Index all = 0;
      for (int i = 0; i < layout_.players(); ++i) {
        if (!linearised_in(bi, i)) continue;
        const int size = k < K_ ? layout_.n(i) + layout_.m(i) : layout_.n(i);
        players.push_back(i);
        own_blocks.emplace_back(i, all, size);
        all += size;
      }
      auto H = view(scratch_.row_hessian, all, all);
      evaluator_.weighted_block_hessian(b, reference_, k, nu, players, H);
      for (const auto& [i, first, size] : own_blocks) {
        auto own_block = view(scratch_.own_block, size, size);
        own_block = H.block(first, first, size, size);
        // The exact terms' curvature comes with their own rows' multipliers.
        for (int t : exact_terms_at_[i][k]) {
          const ExactTerm& e = exact_terms_[t];
          const int j = e.row - b.first_row;
          if (j < 0 || j >= b.dim) continue;
          const auto u = static_cast<Eigen::Index>(layout_.n(i) + e.offset);
          exact_hessian(exact_reference_[t].a, e.scale, e.eps, scratch_.unit, scratch_.exact);
          own_block.block(u, u, e.size, e.size) -= nu(j) * e.weight * scratch_.exact;
        }
        if (own_block.cwiseAbs().maxCoeff() > 0.0) add_psd_part(own_block, H_[i][k]);
      }
    }
  }
}

// The same for the dynamics: the penalty lambda' xi + (w/2) |xi|^2 of the
// defect xi = x_{k+1} - F(x_k, u_k) changes to second order by
// -(1/2) d' Hess(nu' F) d with nu = lambda + w xi at the reference, which
// the linearised defect does not see (the tube layer's Phi' = -alpha Phi +
// D(|u|) is bilinear and holds a smoothed norm). Its PSD part enters the
// player's own block at knot k.
void ConvexSubproblem::add_dynamics_curvature(int i, int k) {
  auto nu = view(scratch_.nu, layout_.n(i));
  nu = penalty_->lambda[i].col(k) + penalty_->weight * defects_[i].col(k);
  if (!(nu.array() != 0.0).any()) return;
  const Eigen::Index size = layout_.n(i) + layout_.m(i);
  auto H = view(scratch_.own_block, size, size);
  evaluator_.weighted_dynamics_hessian(i, reference_, k, nu, H);
  H = -H;
  add_psd_part(H, H_[i][k]);
}

template <class Emit>
void ConvexSubproblem::walk_jacobian(const Vec* x, Emit&& emit) const {
  const bool values = x != nullptr;
  for (int i = 0; i < layout_.players(); ++i) {
    const int n = layout_.n(i), m = layout_.m(i);
    for (int k = 0; k < K_; ++k) {
      for (int r = 0; r < n; ++r) {
        const int row = dyn_row_offset_[i] + k * n + r;
        emit(row, x_var(i, k + 1) + r, 1.0);
        for (int c = 0; c < n; ++c) emit(row, x_var(i, k) + c, values ? -A_[i][k](r, c) : 0.0);
        for (int c = 0; c < m; ++c) emit(row, u_var(i, k) + c, values ? -B_[i][k](r, c) : 0.0);
        emit(row, xi_var(i, k) + r, -1.0);
      }
    }
  }
  const auto& blocks = evaluator_.blocks();
  Eigen::VectorXd& du = scratch_.du;  // a row's derivatives in one player's controls at one knot
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::vector<int>& knots = evaluator_.block_knots(blocks[b]);
    for (int j = 0; j < blocks[b].dim; ++j) {
      const int row = ineq_row_offset_ + blocks[b].first_row + j;
      // The row's exact terms, in the order of the knots and players below.
      const std::vector<int>& exact =
          exact_terms_of_row_[static_cast<std::size_t>(blocks[b].first_row + j)];
      std::size_t next = 0;
      for (std::size_t q = 0; q < knots.size(); ++q) {
        const int k = knots[q], off = static_cast<int>(q) * layout_.nw();
        for (int p = 0; p < layout_.players(); ++p) {
          if (!linearised_in(b, p)) continue;
          for (int c = 0; c < layout_.n(p); ++c)
            emit(row, x_var(p, k) + c, values ? Jc_[b](j, off + layout_.x_offset(p) + c) : 0.0);
          if (k == K_) continue;
          if (values) {
            du = Jc_[b].row(j).segment(off + layout_.w_u_offset(p), layout_.m(p)).transpose();
            for (; next < exact.size() && exact_terms_[exact[next]].knot == k &&
                   exact_terms_[exact[next]].player == p;
                 ++next) {
              const ExactTerm& t = exact_terms_[exact[next]];
              exact_gradient(scaled_controls(*x, t), t.eps, scratch_.unit);
              du.segment(t.offset, t.size) +=
                  t.weight * t.scale * (scratch_.unit - exact_reference_[exact[next]].gradient);
            }
          }
          for (int c = 0; c < layout_.m(p); ++c) emit(row, u_var(p, k) + c, values ? du(c) : 0.0);
        }
      }
      emit(row, zeta_var(blocks[b].first_row + j), -1.0);
    }
  }
  for (std::size_t r = 0; r < convex_rows_.size(); ++r) {
    const ConvexRow& cr = convex_rows_[r];
    const int first = x_var(cr.player, cr.knot) + cr.offset;
    for (int c = 0; c < cr.size; ++c)
      emit(convex_row_offset_ + static_cast<int>(r), first + c,
           values ? 2.0 * (*x)(first + c) : 0.0);
  }
}

template <class Emit>
void ConvexSubproblem::walk_hessian(const Vec* z, double obj_factor, const Vec* lambda,
                                    Emit&& emit) const {
  const bool values = lambda != nullptr;
  const double w = penalty_ ? penalty_->weight : 0.0;
  for (int i = 0; i < layout_.players(); ++i) {
    for (int k = 0; k <= K_; ++k) {
      const int size = block_size(i, k), first = x_var(i, k);
      auto M = view(scratch_.M, size, size);
      if (values) {
        M = obj_factor * H_[i][k];
        for (int r : convex_rows_at_[i][k]) {
          const ConvexRow& cr = convex_rows_[r];
          M.diagonal().segment(cr.offset, cr.size).array() +=
              2.0 * (*lambda)(convex_row_offset_ + r);
        }
        for (int t : exact_terms_at_[i][k]) {
          const ExactTerm& e = exact_terms_[t];
          const auto u = static_cast<Eigen::Index>(layout_.n(i) + e.offset);
          exact_hessian(scaled_controls(*z, e), e.scale, e.eps, scratch_.unit, scratch_.exact);
          M.block(u, u, e.size, e.size) +=
              (*lambda)(ineq_row_offset_ + e.row) * e.weight * scratch_.exact;
        }
      }
      for (int a = 0; a < size; ++a)
        for (int b = 0; b <= a; ++b) emit(first + a, first + b, values ? M(a, b) : 0.0);
      if (k < K_)
        for (int r = 0; r < layout_.n(i); ++r)
          emit(xi_var(i, k) + r, xi_var(i, k) + r, obj_factor * w);
    }
  }
  for (int r = 0; r < evaluator_.inequality_rows(); ++r)
    emit(zeta_var(r), zeta_var(r), obj_factor * w);
}

// Trust region |z - center|_j <= r scale_j intersected with the box; where the
// two do not meet, the variable is fixed at the center projected on the box.
void ConvexSubproblem::trust_box(const Vec& center, const Vec& scale, const Vec& lower,
                                 const Vec& upper, VecOut lo, VecOut hi) const {
  lo = lower.cwiseMax(center - radius_ * scale);
  hi = upper.cwiseMin(center + radius_ * scale);
  for (Eigen::Index j = 0; j < lo.size(); ++j)
    if (lo(j) > hi(j)) lo(j) = hi(j) = std::clamp(center(j), lower(j), upper(j));
}

double ConvexSubproblem::reference_infeasibility() const {
  return residual_norm(defects_, cbar_);
}

double ConvexSubproblem::trust_region_usage(const Eigen::VectorXd& z) const {
  double usage = 0.0;
  auto add = [&](const Vec& value, const Vec& center, const Vec& scale, const Vec& lower,
                 const Vec& upper) {
    for (Eigen::Index j = 0; j < value.size(); ++j) {
      const double reach = radius_ * scale(j);
      const double step = value(j) - center(j);
      // Only where the trust bound, not the box, limits the step.
      if ((step > 0.0 && center(j) + reach < upper(j)) ||
          (step < 0.0 && center(j) - reach > lower(j)))
        usage = std::max(usage, std::abs(step) / reach);
    }
  };
  for (int i = 0; i < layout_.players(); ++i) {
    const Player& p = game_.players[i];
    for (int k = 1; k <= K_; ++k)
      add(z.segment(x_var(i, k), layout_.n(i)), reference_.X[i].col(k), p.state_scale, p.x_lower,
          p.x_upper);
    for (int k = 0; k < K_; ++k)
      add(z.segment(u_var(i, k), layout_.m(i)), reference_.U[i].col(k), p.control_scale, p.u_lower,
          p.u_upper);
  }
  return usage;
}

void ConvexSubproblem::bounds(VecOut xl, VecOut xu, VecOut gl, VecOut gu) const {
  xl.setConstant(-kInf);
  xu.setConstant(kInf);
  for (int i = 0; i < layout_.players(); ++i) {
    const Player& p = game_.players[i];
    const int n = layout_.n(i), m = layout_.m(i);
    xl.segment(x_var(i, 0), n) = p.x0;
    xu.segment(x_var(i, 0), n) = p.x0;
    for (int k = 1; k <= K_; ++k)
      trust_box(reference_.X[i].col(k), p.state_scale, p.x_lower, p.x_upper,
                xl.segment(x_var(i, k), n), xu.segment(x_var(i, k), n));
    for (int k = 0; k < K_; ++k)
      trust_box(reference_.U[i].col(k), p.control_scale, p.u_lower, p.u_upper,
                xl.segment(u_var(i, k), m), xu.segment(u_var(i, k), m));
  }
  xl.tail(evaluator_.inequality_rows()).setZero();

  for (int i = 0; i < layout_.players(); ++i)
    for (int k = 0; k < K_; ++k) {
      gl.segment(dyn_row_offset_[i] + k * layout_.n(i), layout_.n(i)) = rhs_[i][k];
      gu.segment(dyn_row_offset_[i] + k * layout_.n(i), layout_.n(i)) = rhs_[i][k];
    }
  const int rows = evaluator_.inequality_rows();
  gl.segment(ineq_row_offset_, rows).setConstant(-kInf);
  gu.segment(ineq_row_offset_, rows) = row_upper_;
  for (std::size_t r = 0; r < convex_rows_.size(); ++r) {
    gl(convex_row_offset_ + static_cast<int>(r)) = -kInf;
    gu(convex_row_offset_ + static_cast<int>(r)) = convex_rows_[r].max * convex_rows_[r].max;
  }
}

void ConvexSubproblem::initial_point(VecOut z) const {
  z.setZero();
  for (int i = 0; i < layout_.players(); ++i) {
    for (int k = 0; k <= K_; ++k) z.segment(x_var(i, k), layout_.n(i)) = reference_.X[i].col(k);
    for (int k = 0; k < K_; ++k) {
      z.segment(u_var(i, k), layout_.m(i)) = reference_.U[i].col(k);
      z.segment(xi_var(i, k), layout_.n(i)) = defects_[i].col(k);
    }
  }
  z.tail(evaluator_.inequality_rows()) = cbar_.cwiseMax(0.0);
}

double ConvexSubproblem::model_value(const Eigen::VectorXd& z) const {
  // xi and zeta as the linearised defects and rows of z's states and
  // controls give them: the interior-point solution meets its equality rows
  // only to its tolerance, and with a large weight w that residual, times
  // lambda + w xi, would pass for a predicted reduction.
  Eigen::VectorXd consistent = z;
  Eigen::VectorXd g(constraints_);
  constraint_values(z, g);
  for (int i = 0; i < layout_.players(); ++i)
    for (int k = 0; k < K_; ++k) {
      const int n = layout_.n(i), row = dyn_row_offset_[i] + k * n;
      // g = x_{k+1} - A x_k - B u_k - xi must equal rhs: xi += g - rhs.
      consistent.segment(xi_var(i, k), n) += g.segment(row, n) - rhs_[i][k];
    }
  const int rows = evaluator_.inequality_rows();
  // g = J w - zeta <= row_upper_: the least slack is max(0, zeta + g - row_upper_).
  consistent.tail(rows) =
      (z.tail(rows) + g.segment(ineq_row_offset_, rows) - row_upper_).cwiseMax(0.0);
  return model_increment(consistent) + cost_sum_;
}

double ConvexSubproblem::objective(const Vec& z) {
  return model_increment(z);
}

Eigen::Map<Eigen::VectorXd> ConvexSubproblem::step(const Vec& z, int i, int k) const {
  auto d = view(scratch_.d, block_size(i, k));
  d.head(layout_.n(i)) = z.segment(x_var(i, k), layout_.n(i)) - reference_.X[i].col(k);
  if (k < K_) d.tail(layout_.m(i)) = z.segment(u_var(i, k), layout_.m(i)) - reference_.U[i].col(k);
  return d;
}

double ConvexSubproblem::model_increment(const Vec& z) const {
  const double w = penalty_->weight;
  double f = 0.0;
  for (int i = 0; i < layout_.players(); ++i) {
    for (int k = 0; k <= K_; ++k) {
      const auto d = step(z, i, k);
      auto Hd = view(scratch_.Hd, block_size(i, k));
      Hd.noalias() = H_[i][k] * d;
      f += grad_[i][k].dot(d) + 0.5 * d.dot(Hd);
      if (k < K_) {
        const auto xi = z.segment(xi_var(i, k), layout_.n(i));
        f += penalty_->lambda[i].col(k).dot(xi) + 0.5 * w * xi.squaredNorm();
      }
    }
  }
  const auto zeta = z.tail(evaluator_.inequality_rows());
  return f + penalty_->mu.dot(zeta) + 0.5 * w * zeta.squaredNorm();
}

void ConvexSubproblem::gradient(const Vec& z, VecOut grad) {
  grad.setZero();
  const double w = penalty_->weight;
  for (int i = 0; i < layout_.players(); ++i) {
    for (int k = 0; k <= K_; ++k) {
      const auto d = step(z, i, k);
      auto Hd = view(scratch_.Hd, block_size(i, k));
      Hd.noalias() = H_[i][k] * d;
      grad.segment(x_var(i, k), block_size(i, k)) = grad_[i][k] + Hd;
      if (k < K_)
        grad.segment(xi_var(i, k), layout_.n(i)) =
            penalty_->lambda[i].col(k) + w * z.segment(xi_var(i, k), layout_.n(i));
    }
  }
  grad.tail(evaluator_.inequality_rows()) = penalty_->mu + w * z.tail(evaluator_.inequality_rows());
}

void ConvexSubproblem::constraints(const Vec& z, VecOut g) {
  constraint_values(z, g);
}

void ConvexSubproblem::constraint_values(const Vec& z, VecOut g) const {
  for (int i = 0; i < layout_.players(); ++i) {
    const int n = layout_.n(i), m = layout_.m(i);
    for (int k = 0; k < K_; ++k) {
      auto Ax = view(scratch_.Ax, n), Bu = view(scratch_.Bu, n);
      Ax.noalias() = A_[i][k] * z.segment(x_var(i, k), n);
      Bu.noalias() = B_[i][k] * z.segment(u_var(i, k), m);
      g.segment(dyn_row_offset_[i] + k * n, n) =
          z.segment(x_var(i, k + 1), n) - Ax - Bu - z.segment(xi_var(i, k), n);
    }
  }
  const auto& blocks = evaluator_.blocks();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::vector<int>& knots = evaluator_.block_knots(blocks[b]);
    for (int j = 0; j < blocks[b].dim; ++j) {
      double v = -z(zeta_var(blocks[b].first_row + j));
      for (std::size_t q = 0; q < knots.size(); ++q) {
        const int k = knots[q], off = static_cast<int>(q) * layout_.nw();
        for (int p = 0; p < layout_.players(); ++p) {
          if (!linearised_in(b, p)) continue;
          v += Jc_[b]
                   .row(j)
                   .segment(off + layout_.x_offset(p), layout_.n(p))
                   .dot(z.segment(x_var(p, k), layout_.n(p)));
          if (k < K_)
            v += Jc_[b]
                     .row(j)
                     .segment(off + layout_.w_u_offset(p), layout_.m(p))
                     .dot(z.segment(u_var(p, k), layout_.m(p)));
        }
      }
      g(ineq_row_offset_ + blocks[b].first_row + j) = v;
    }
  }
  for (std::size_t e = 0; e < exact_terms_.size(); ++e) {
    const ExactTerm& t = exact_terms_[e];
    const ExactReference& r = exact_reference_[e];
    const Eigen::VectorXd& a = scaled_controls(z, t);
    g(ineq_row_offset_ + t.row) +=
        t.weight * (smooth_norm(a, t.eps) - r.value - r.gradient.dot(a - r.a));
  }
  for (std::size_t r = 0; r < convex_rows_.size(); ++r) {
    const ConvexRow& cr = convex_rows_[r];
    g(convex_row_offset_ + static_cast<int>(r)) =
        z.segment(x_var(cr.player, cr.knot) + cr.offset, cr.size).squaredNorm();
  }
}

void ConvexSubproblem::jacobian_values(const Vec& z, double* values) {
  int e = 0;
  walk_jacobian(&z, [&](int, int, double v) { values[e++] = v; });
}

void ConvexSubproblem::hessian_values(const Vec& z, double obj_factor, const Vec& lambda,
                                      double* values) {
  int e = 0;
  walk_hessian(&z, obj_factor, &lambda, [&](int, int, double v) { values[e++] = v; });
}

GameTrajectory ConvexSubproblem::trajectory(const Eigen::VectorXd& z) const {
  GameTrajectory t = reference_;
  for (int i = 0; i < layout_.players(); ++i) {
    for (int k = 0; k <= K_; ++k) t.X[i].col(k) = z.segment(x_var(i, k), layout_.n(i));
    for (int k = 0; k < K_; ++k) t.U[i].col(k) = z.segment(u_var(i, k), layout_.m(i));
  }
  return t;
}

Eigen::VectorXd ConvexSubproblem::slacks(const Eigen::VectorXd& z) const {
  return z.tail(evaluator_.inequality_rows());
}

void ConvexSubproblem::virtual_controls(const Eigen::VectorXd& z,
                                        std::vector<Eigen::MatrixXd>& xi) const {
  xi.resize(static_cast<std::size_t>(layout_.players()));
  for (int i = 0; i < layout_.players(); ++i) {
    xi[i].resize(layout_.n(i), K_);
    for (int k = 0; k < K_; ++k) xi[i].col(k) = z.segment(xi_var(i, k), layout_.n(i));
  }
}

Eigen::VectorBlock<const Eigen::VectorXd> ConvexSubproblem::inequality_multipliers(
    const Eigen::VectorXd& lambda) const {
  return lambda.segment(ineq_row_offset_, evaluator_.inequality_rows());
}

std::optional<NlpResult> ConvexSubproblem::carried_point(const NlpResult& previous, int shift,
                                                         const std::vector<int>& row_source) const {
  const int rows = evaluator_.inequality_rows();
  if (previous.x.size() != variables_ || previous.z_lower.size() != variables_ ||
      previous.z_upper.size() != variables_ || previous.lambda.size() != constraints_ ||
      static_cast<int>(row_source.size()) != rows || shift < 0)
    return std::nullopt;
  NlpResult p;
  p.status = previous.status;
  p.x.resize(variables_);
  initial_point(p.x);
  p.z_lower = Eigen::VectorXd::Zero(variables_);
  p.z_upper = Eigen::VectorXd::Zero(variables_);
  p.lambda = Eigen::VectorXd::Zero(constraints_);
  auto carry_variables = [&](int to, int from, int size) {
    p.z_lower.segment(to, size) = previous.z_lower.segment(from, size);
    p.z_upper.segment(to, size) = previous.z_upper.segment(from, size);
  };
  for (int i = 0; i < layout_.players(); ++i) {
    const int n = layout_.n(i);
    for (int k = 0; k + shift <= K_; ++k) {
      carry_variables(x_var(i, k), x_var(i, k + shift), n);
      if (k + shift == K_) continue;  // the last planned knot has no control
      carry_variables(u_var(i, k), u_var(i, k + shift), layout_.m(i) + n);  // [u, xi]
      p.lambda.segment(dyn_row_offset_[i] + k * n, n) =
          previous.lambda.segment(dyn_row_offset_[i] + (k + shift) * n, n);
    }
  }
  for (int r = 0; r < rows; ++r) {
    const int from = row_source[static_cast<std::size_t>(r)];
    if (from < 0 || from >= rows) continue;
    carry_variables(zeta_var(r), zeta_var(from), 1);
    p.lambda(ineq_row_offset_ + r) = previous.lambda(ineq_row_offset_ + from);
  }
  for (std::size_t r = 0; r < convex_rows_.size(); ++r) {
    const ConvexRow& row = convex_rows_[r];
    if (row.knot + shift > K_) continue;
    for (int q : convex_rows_at_[row.player][row.knot + shift]) {
      const ConvexRow& old = convex_rows_[static_cast<std::size_t>(q)];
      if (old.offset == row.offset && old.size == row.size) {
        p.lambda(convex_row_offset_ + static_cast<int>(r)) =
            previous.lambda(convex_row_offset_ + q);
        break;
      }
    }
  }
  return p;
}

}  // namespace wolf
