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
    p.name = "p" + std::to_string(i);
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

// Open-loop Nash equilibrium controls: U (nu_joint x K).
inline Eigen::MatrixXd lq_nash_controls(const std::vector<LqPlayer>& players, int K, double dt) {
  const int N = static_cast<int>(players.size());
  std::vector<int> xo(N), uo(N);
  int nx = 0, nu = 0;
  for (int i = 0; i < N; ++i) {
    xo[i] = nx;
    uo[i] = nu;
    nx += players[i].A.rows();
    nu += players[i].B.cols();
  }
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nx, nx), Nm = Eigen::MatrixXd::Zero(nx, nu);
  Eigen::VectorXd x0(nx);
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
    Nm.block(xo[i], uo[i], n, players[i].B.cols()) = dt * S * players[i].B;
    x0.segment(xo[i], n) = players[i].x0;
  }
  // x_k = E_k x0 + F_k U with U = [u_0; ...; u_{K-1}].
  std::vector<Eigen::MatrixXd> E(K + 1), F(K + 1);
  E[0] = Eigen::MatrixXd::Identity(nx, nx);
  F[0] = Eigen::MatrixXd::Zero(nx, nu * K);
  for (int k = 0; k < K; ++k) {
    E[k + 1] = M * E[k];
    F[k + 1] = M * F[k];
    F[k + 1].middleCols(k * nu, nu) += Nm;
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nu * K, nu * K);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nu * K);
  for (int i = 0; i < N; ++i) {
    const LqPlayer& p = players[i];
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nu * K, nu * K);
    Eigen::VectorXd h = Eigen::VectorXd::Zero(nu * K);
    for (int k = 0; k < K; ++k) {
      H += dt * F[k].transpose() * p.Q * F[k];
      h += dt * F[k].transpose() * p.Q * (E[k] * x0 - p.x_ref);
      H.block(k * nu + uo[i], k * nu + uo[i], p.R.rows(), p.R.cols()) += dt * p.R;
    }
    H += F[K].transpose() * p.Qf * F[K];
    h += F[K].transpose() * p.Qf * (E[K] * x0 - p.x_ref);
    for (int k = 0; k < K; ++k) {  // player i's rows: its own controls at each knot
      const int r = k * nu + uo[i], m = p.B.cols();
      G.middleRows(r, m) = H.middleRows(r, m);
      rhs.segment(r, m) = -h.segment(r, m);
    }
  }
  const Eigen::VectorXd U = G.fullPivLu().solve(rhs);
  return Eigen::Map<const Eigen::MatrixXd>(U.data(), nu, K);
}

}  // namespace wolf::test
