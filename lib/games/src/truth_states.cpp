#include "wolf/games/truth_states.hpp"

namespace wolf {

GameTruthStates::GameTruthStates(const std::vector<std::shared_ptr<const GameInstance>>& games) {
  for (const auto& g : games) {
    for (GameTruthState& s : g->truth_states()) states_.push_back(std::move(s));
    if (auto off = g->shutdown()) shutdowns_.push_back(std::move(*off));
  }
}

std::vector<const CoupledState*> GameTruthStates::states() const {
  std::vector<const CoupledState*> p;
  for (const auto& s : states_) p.push_back(s.state.get());
  return p;
}

Eigen::Index GameTruthStates::first_column(std::size_t index) const {
  Eigen::Index column = 0;
  for (std::size_t s = 0; s < index; ++s) column += states_[s].state->layout().size();
  return column;
}

Eigen::MatrixXd GameTruthStates::history(const CoupledState& state,
                                         const TruthResult& truth) const {
  for (std::size_t s = 0; s < states_.size(); ++s)
    if (states_[s].state.get() == &state)
      return truth.coupled.middleCols(first_column(s), state.layout().size());
  throw std::logic_error("a coupled state that is not one of the run's truth states");
}

std::optional<std::size_t> GameTruthStates::integrating(const Constraint& c) const {
  if (!c.truth_integral) return std::nullopt;
  for (std::size_t s = 0; s < states_.size(); ++s)
    if (states_[s].integrates == c.truth_integral) return s;
  return std::nullopt;
}

std::optional<double> GameTruthStates::spent(
    const Constraint& c, const std::vector<Eigen::VectorXd>& coupled_values) const {
  const auto s = integrating(c);
  if (!s) return std::nullopt;
  return coupled_values.at(*s)(0);
}

std::optional<Eigen::VectorXd> GameTruthStates::spent_history(const Constraint& c,
                                                              const TruthResult& truth) const {
  const auto s = integrating(c);
  if (!s) return std::nullopt;
  return truth.coupled.col(first_column(*s));
}

std::optional<double> GameTruthStates::shutdown_time(int agent) const {
  for (const AgentShutdown& off : shutdowns_)
    if (off.agent == agent && *off.t_s) return *off.t_s;
  return std::nullopt;
}

void ShutdownGate::control(double t, const VecRef& x, VecOut u) const {
  if (*shutdown_.t_s && t >= **shutdown_.t_s) {
    u.setZero();
    return;
  }
  inner_.control(t, x, u);
}

void joint_stage_vector(const JointLayout& L, const std::vector<Eigen::VectorXd>& x,
                        const std::vector<Eigen::VectorXd>& u, Eigen::VectorXd& w) {
  w.resize(L.nw());
  for (int i = 0; i < L.players(); ++i) {
    w.segment(L.x_offset(i), L.n(i)) = x[i].head(L.n(i));
    w.segment(L.w_u_offset(i), L.m(i)) = u[i];
  }
}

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

}  // namespace wolf
