#pragma once
// Canonical LQ games for the solver tests and their independent open-loop
// Nash equilibrium: the RK4 map of xdot = A x + B u is the Taylor polynomial
// M = sum_{j<=4} (hA)^j / j!, N = h sum_{j<=3} (hA)^j / (j+1)! B; states are
// condensed (x_k = E_k x0 + F_k U) and every player's stationarity condition
// grad_{U_i} J_i = 0 is stacked into one linear system solved with Eigen.
#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "wolf/dynamics/linear_model.hpp"
#include "wolf/game/game.hpp"
#include "wolf/game/quadratic_cost.hpp"

namespace wolf::test {

struct LqPlayer {
  Eigen::MatrixXd A, B, Q, R, Qf;  // Q, Qf on the joint state
  Eigen::VectorXd x0, x_ref;       // x_ref joint
};

inline Game make_lq_game(const std::vector<LqPlayer>& players, int K, double dt) {
  Game game;
  game.intervals = K;
  game.dt_s = dt;
  for (std::size_t i = 0; i < players.size(); ++i) {
    Player p;
    p.name = "p";  // appended, not "p" + ...: GCC 12 warns falsely (-Wrestrict) on that
    p.name += std::to_string(i);
    p.model = std::make_shared<LinearModel>(players[i].A, players[i].B);
    p.x0 = players[i].x0;
    game.players.push_back(p);
  }
  const JointLayout layout(game.players);
  for (std::size_t i = 0; i < players.size(); ++i)
    game.players[i].costs.push_back(std::make_shared<QuadraticCost>(
        layout, static_cast<int>(i), players[i].Q, players[i].R, players[i].Qf, players[i].x_ref));
  game.finalize();
  return game;
}

// The condensed LQ game: x_k = E_k x0 + F_k U with U = [u_0; ...; u_{K-1}]
// (joint controls), and every player's stationarity rows stacked:
// G U = rhs (player i's rows are its own controls at each knot).
struct LqCondensed {
  std::vector<Eigen::MatrixXd> E, F;
  Eigen::VectorXd x0;
  Eigen::MatrixXd G;
  Eigen::VectorXd rhs;
  std::vector<int> uo;  // each player's control offset in the joint control
  int nu = 0;
};

inline LqCondensed lq_condensed(const std::vector<LqPlayer>& players, int K, double dt) {
  const int N = static_cast<int>(players.size());
  LqCondensed c;
  std::vector<int> xo(N);
  c.uo.resize(N);
  int nx = 0, nu = 0;
  for (int i = 0; i < N; ++i) {
    xo[i] = nx;
    c.uo[i] = nu;
    nx += players[i].A.rows();
    nu += players[i].B.cols();
  }
  c.nu = nu;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nx, nx), Nm = Eigen::MatrixXd::Zero(nx, nu);
  c.x0.resize(nx);
  for (int i = 0; i < N; ++i) {
    const Eigen::MatrixXd hA = dt * players[i].A;
    const int n = hA.rows();
    Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n), term = Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd S = Eigen::MatrixXd::Identity(n, n);
    for (int j = 1; j <= 4; ++j) {
      term = term * hA / j;
      P += term;
      if (j <= 3) S += term / (j + 1);
    }
    M.block(xo[i], xo[i], n, n) = P;
    Nm.block(xo[i], c.uo[i], n, players[i].B.cols()) = dt * S * players[i].B;
    c.x0.segment(xo[i], n) = players[i].x0;
  }
  c.E.resize(K + 1);
  c.F.resize(K + 1);
  c.E[0] = Eigen::MatrixXd::Identity(nx, nx);
  c.F[0] = Eigen::MatrixXd::Zero(nx, nu * K);
  for (int k = 0; k < K; ++k) {
    c.E[k + 1] = M * c.E[k];
    c.F[k + 1] = M * c.F[k];
    c.F[k + 1].middleCols(k * nu, nu) += Nm;
  }
  c.G = Eigen::MatrixXd::Zero(nu * K, nu * K);
  c.rhs = Eigen::VectorXd::Zero(nu * K);
  for (int i = 0; i < N; ++i) {
    const LqPlayer& p = players[i];
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nu * K, nu * K);
    Eigen::VectorXd h = Eigen::VectorXd::Zero(nu * K);
    for (int k = 0; k < K; ++k) {
      H += dt * c.F[k].transpose() * p.Q * c.F[k];
      h += dt * c.F[k].transpose() * p.Q * (c.E[k] * c.x0 - p.x_ref);
      H.block(k * nu + c.uo[i], k * nu + c.uo[i], p.R.rows(), p.R.cols()) += dt * p.R;
    }
    H += c.F[K].transpose() * p.Qf * c.F[K];
    h += c.F[K].transpose() * p.Qf * (c.E[K] * c.x0 - p.x_ref);
    for (int k = 0; k < K; ++k) {  // player i's rows: its own controls at each knot
      const int r = k * nu + c.uo[i], m = p.B.cols();
      c.G.middleRows(r, m) = H.middleRows(r, m);
      c.rhs.segment(r, m) = -h.segment(r, m);
    }
  }
  return c;
}

// Open-loop Nash equilibrium controls: U (nu_joint x K).
inline Eigen::MatrixXd lq_nash_controls(const std::vector<LqPlayer>& players, int K, double dt) {
  const LqCondensed c = lq_condensed(players, K, dt);
  const Eigen::VectorXd U = c.G.fullPivLu().solve(c.rhs);
  return Eigen::Map<const Eigen::MatrixXd>(U.data(), c.nu, K);
}

// The generalized Nash equilibrium with one active linear terminal
// constraint a' x_K <= b on the joint state: private to `owner` (its
// multiplier in the owner's stationarity rows only) or, with owner < 0,
// shared (one multiplier in every player's rows: the variational
// equilibrium). Stacked KKT: G U + [rows] F_K' a mu = rhs, a' x_K = b.
struct LqConstrainedEquilibrium {
  Eigen::MatrixXd U;  // nu x K
  double multiplier = 0.0;
};

inline LqConstrainedEquilibrium lq_terminal_constrained_equilibrium(
    const std::vector<LqPlayer>& players, int K, double dt, const Eigen::VectorXd& a, double b,
    int owner) {
  const LqCondensed c = lq_condensed(players, K, dt);
  const int n = c.nu * K;
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + 1, n + 1);
  Eigen::VectorXd rhs(n + 1);
  kkt.topLeftCorner(n, n) = c.G;
  rhs.head(n) = c.rhs;
  const Eigen::VectorXd grad = c.F[K].transpose() * a;  // d (a' x_K) / dU
  for (int i = 0; i < static_cast<int>(players.size()); ++i) {
    if (owner >= 0 && i != owner) continue;
    for (int k = 0; k < K; ++k) {
      const int r = k * c.nu + c.uo[i], m = players[i].B.cols();
      kkt.block(r, n, m, 1) = grad.segment(r, m);
    }
  }
  kkt.block(n, 0, 1, n) = grad.transpose();
  rhs(n) = b - a.dot(c.E[K] * c.x0);
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(rhs);
  return {Eigen::Map<const Eigen::MatrixXd>(sol.data(), c.nu, K), sol(n)};
}

// c(w) = a' x - b <= 0 on the joint state part of the stage vector.
class LinearStateConstraint final : public ConstraintFunction {
 public:
  LinearStateConstraint(Eigen::VectorXd a, double b) : a_(std::move(a)), b_(b) {}
  int dim() const override { return 1; }
  void value(double, const VecRef& w, VecOut c) const override {
    c(0) = a_.dot(w.head(a_.size())) - b_;
  }
  void jacobian(double, const VecRef&, MatOut J) const override {
    J.setZero();
    J.row(0).head(a_.size()) = a_.transpose();
  }

 private:
  Eigen::VectorXd a_;
  double b_;
};

}  // namespace wolf::test
