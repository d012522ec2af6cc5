#pragma once
// Truth propagation of all agents with SUNDIALS CVODE.
//
// The agents' states are integrated together (feedback laws and coupled
// augmented states may read any part of the joint state later). Each agent's
// plant sees u + d, where u comes from its control law and d from its
// disturbance, both evaluated inside the right-hand side. The integration
// restarts (CVodeReInit) at every breakpoint of a law, so each interval sees
// one zero-order-hold segment, and at every event (MRP shadow-set switch).
//
// Numerical outcomes are returned as a typed status; exceptions thrown inside
// callbacks are captured, never propagated through CVODE's C frames, and
// rethrown after CVODE returns.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "wolf/dynamics/model.hpp"
#include "wolf/sim/control_law.hpp"

namespace wolf {

struct IntegratorSettings {
  enum class Method { kAdams, kBdf };
  Method method = Method::kAdams;
  double rtol = 1e-9;
  double atol = 1e-9;
  long max_steps = 100000;  // per output interval
  // Clip each agent's plant input u + d to its actuator limits (the recorded
  // u and d stay the unclipped law output and disturbance).
  bool saturate_inputs = false;
};

// |input[offset .. offset+size)|_2 <= max: an actuator's limit (thrust,
// torque, acceleration).
struct InputLimit {
  std::string name;
  int offset = 0;
  int size = 0;
  double max = 0.0;
};

enum class SimStatus {
  kSuccess,
  kTooMuchWork,
  kTooMuchAccuracy,
  kErrorTestFailure,
  kConvergenceFailure,
  kRhsFailure,
  kEventFailure,
  kNonFiniteState,
  kSolverFailure,
};
const char* to_string(SimStatus status);

struct TruthAgent {
  const DynamicsModel* model = nullptr;
  const ControlLaw* control = nullptr;       // required
  const Disturbance* disturbance = nullptr;  // optional: none means d = 0
  Eigen::VectorXd x0;
  // Per control component, the factor s of the plant input s (u + d): the
  // truth's control effectiveness (model_error.hpp); empty means 1.
  Eigen::VectorXd input_scale{};
  // Applied with IntegratorSettings::saturate_inputs.
  std::vector<InputLimit> limits{};
};

// States that read several agents (detection intensity, battery energy),
// integrated together with them; their events may act on the run (a safe
// mode that disables an agent), after which the integrator restarts.
class CoupledState {
 public:
  virtual ~CoupledState() = default;
  virtual const VectorLayout& layout() const = 0;
  virtual Eigen::VectorXd initial_value() const = 0;
  // x[i]: agent i's state; u[i]: the input its plant receives (u + d).
  virtual void rate(double t, const std::vector<Eigen::VectorXd>& x,
                    const std::vector<Eigen::VectorXd>& u, const VecRef& y, VecOut ydot) const = 0;
  virtual int event_count() const { return 0; }
  // Events fire when a function crosses zero upward.
  virtual void event_functions(const VecRef& /*y*/, VecOut /*g*/) const {}
  virtual void on_event(int /*index*/, double /*t*/) const {}
};

struct StateEvent {
  double t_s = 0.0;
  int coupled_state = 0;  // index into the coupled states
  int index = 0;          // event index within it
};

struct AgentTrajectory {
  Eigen::MatrixXd x;  // K x n, one row per output time
  Eigen::MatrixXd u;  // K x m, control applied (law output)
  Eigen::MatrixXd d;  // K x m, disturbance applied
};

struct TruthResult {
  SimStatus status = SimStatus::kSuccess;
  std::string message;  // empty on success
  double t_reached_s = 0.0;
  Eigen::VectorXd t_s;  // K output times (only those reached)
  std::vector<AgentTrajectory> agents;
  Eigen::MatrixXd coupled;  // K x (sum of coupled dims)
  long steps = 0;
  int events = 0;  // shadow-set switches and other agent state events
  std::vector<StateEvent> coupled_events;
};

// Propagates from t0 to tf, recording at t0 + j dt_out and at tf.
// Throws std::invalid_argument on inconsistent agents or times.
TruthResult simulate_truth(const std::vector<TruthAgent>& agents, double t0_s, double tf_s,
                           double dt_out_s, const IntegratorSettings& settings);
// `coupled_initial` (one vector per coupled state) continues a run that was
// split into segments; empty: each state's initial_value().
TruthResult simulate_truth(const std::vector<TruthAgent>& agents,
                           const std::vector<const CoupledState*>& coupled, double t0_s,
                           double tf_s, double dt_out_s, const IntegratorSettings& settings,
                           const std::vector<Eigen::VectorXd>& coupled_initial = {});

}  // namespace wolf
