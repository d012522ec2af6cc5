#include "wolf/sim/truth_simulator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>

namespace wolf {

const char* to_string(SimStatus status) {
  switch (status) {
    case SimStatus::kSuccess:
      return "success";
    case SimStatus::kTooMuchWork:
      return "too_much_work";
    case SimStatus::kTooMuchAccuracy:
      return "too_much_accuracy";
    case SimStatus::kErrorTestFailure:
      return "error_test_failure";
    case SimStatus::kConvergenceFailure:
      return "convergence_failure";
    case SimStatus::kRhsFailure:
      return "rhs_failure";
    case SimStatus::kEventFailure:
      return "event_failure";
    case SimStatus::kNonFiniteState:
      return "non_finite_state";
    case SimStatus::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

namespace {

// RAII owners of SUNDIALS objects.
struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
struct NonlinSolDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct LinSolDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;
using NonlinSolPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinSolDeleter>;
using LinSolPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinSolDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;

// Joint right-hand side shared by CVODE callbacks; holds all scratch memory.
class JointSystem {
 public:
  JointSystem(const std::vector<TruthAgent>& agents,
              const std::vector<const CoupledState*>& coupled, bool saturate)
      : agents_(agents), coupled_(coupled), saturate_(saturate) {
    int x_offset = 0, g_offset = 0;
    for (const auto& a : agents_) {
      offsets_.push_back({x_offset, g_offset});
      x_offset += a.model->state_dim();
      g_offset += a.model->event_count();
      u_.emplace_back(a.model->control_dim());
      d_.emplace_back(a.model->control_dim());
      plant_input_.emplace_back(a.model->control_dim());
      x_.emplace_back(a.model->state_dim());
    }
    agent_state_dim_ = x_offset;
    for (const auto* c : coupled_) {
      coupled_offsets_.push_back({x_offset, g_offset});
      x_offset += c->layout().size();
      g_offset += c->event_count();
    }
    state_dim_ = x_offset;
    event_count_ = g_offset;
  }

  int agent_state_dim() const { return agent_state_dim_; }
  std::size_t coupled_count() const { return coupled_.size(); }
  const CoupledState& coupled(std::size_t j) const { return *coupled_[j]; }
  int coupled_offset(std::size_t j) const { return coupled_offsets_[j].state; }

  int state_dim() const { return state_dim_; }
  int event_count() const { return event_count_; }
  std::size_t agent_count() const { return agents_.size(); }
  const TruthAgent& agent(std::size_t i) const { return agents_[i]; }
  int state_offset(std::size_t i) const { return offsets_[i].state; }

  // Inputs are looked up at a time clamped into the current interval [a, b):
  // at t == b the law still gives the segment that started at a.
  void set_interval(double a, double b) {
    interval_start_ = a;
    interval_last_ = std::nextafter(b, a);
  }

  // Evaluates u and d of agent i at (t, x_i) into the scratch vectors.
  void evaluate_inputs(std::size_t i, double t, const VecRef& x_i) {
    const double t_in = std::clamp(t, interval_start_, interval_last_);
    const TruthAgent& a = agents_[i];
    a.control->control(t_in, x_i, u_[i]);
    if (a.disturbance) {
      a.disturbance->disturbance(t_in, u_[i], d_[i]);
    } else {
      d_[i].setZero();
    }
  }
  const Eigen::VectorXd& u(std::size_t i) const { return u_[i]; }
  const Eigen::VectorXd& d(std::size_t i) const { return d_[i]; }

  // Returns 0 on success, 1 (recoverable) on a non-finite derivative.
  int rhs(double t, const double* y, double* ydot) {
    Eigen::Map<const Eigen::VectorXd> Y(y, state_dim_);
    Eigen::Map<Eigen::VectorXd> Ydot(ydot, state_dim_);
    for (std::size_t i = 0; i < agents_.size(); ++i) {
      const int n = agents_[i].model->state_dim();
      const auto x_i = Y.segment(offsets_[i].state, n);
      evaluate_inputs(i, t, x_i);
      plant_input_[i] = u_[i] + d_[i];
      if (saturate_)
        for (const InputLimit& l : agents_[i].limits) {
          auto block = plant_input_[i].segment(l.offset, l.size);
          const double norm = block.stableNorm();
          if (norm > l.max) block *= l.max / norm;
        }
      if (agents_[i].input_scale.size()) plant_input_[i].array() *= agents_[i].input_scale.array();
      agents_[i].model->dynamics(t, x_i, plant_input_[i], Ydot.segment(offsets_[i].state, n));
      x_[i] = x_i;
    }
    for (std::size_t j = 0; j < coupled_.size(); ++j) {
      const int k = coupled_[j]->layout().size(), o = coupled_offsets_[j].state;
      coupled_[j]->rate(t, x_, plant_input_, Y.segment(o, k), Ydot.segment(o, k));
    }
    return Ydot.allFinite() ? 0 : 1;
  }

  void events(const double* y, double* g) const {
    Eigen::Map<const Eigen::VectorXd> Y(y, state_dim_);
    Eigen::Map<Eigen::VectorXd> G(g, event_count_);
    for (std::size_t i = 0; i < agents_.size(); ++i) {
      const auto& m = *agents_[i].model;
      if (m.event_count() == 0) continue;
      m.event_functions(Y.segment(offsets_[i].state, m.state_dim()),
                        G.segment(offsets_[i].event, m.event_count()));
    }
    for (std::size_t j = 0; j < coupled_.size(); ++j) {
      const CoupledState& c = *coupled_[j];
      if (c.event_count() == 0) continue;
      c.event_functions(Y.segment(coupled_offsets_[j].state, c.layout().size()),
                        G.segment(coupled_offsets_[j].event, c.event_count()));
    }
  }

  // Applies every fired event (root_info[j] == 1: g_j crossed upward);
  // returns the number of agent events, appends coupled events to `log`.
  int apply_events(const int* root_info, double t, double* y, std::vector<StateEvent>& log) const {
    Eigen::Map<Eigen::VectorXd> Y(y, state_dim_);
    int fired = 0;
    for (std::size_t i = 0; i < agents_.size(); ++i) {
      const auto& m = *agents_[i].model;
      for (int k = 0; k < m.event_count(); ++k) {
        if (root_info[offsets_[i].event + k] != 1) continue;
        m.apply_event(k, Y.segment(offsets_[i].state, m.state_dim()));
        ++fired;
      }
    }
    for (std::size_t j = 0; j < coupled_.size(); ++j) {
      for (int k = 0; k < coupled_[j]->event_count(); ++k) {
        if (root_info[coupled_offsets_[j].event + k] != 1) continue;
        coupled_[j]->on_event(k, t);
        log.push_back({t, static_cast<int>(j), k});
      }
    }
    return fired;
  }

  std::exception_ptr error;

 private:
  struct Offsets {
    int state, event;
  };
  const std::vector<TruthAgent>& agents_;
  const std::vector<const CoupledState*>& coupled_;
  bool saturate_ = false;
  std::vector<Offsets> offsets_, coupled_offsets_;
  std::vector<Eigen::VectorXd> u_, d_, plant_input_, x_;
  int agent_state_dim_ = 0;
  int state_dim_ = 0;
  int event_count_ = 0;
  double interval_start_ = 0.0, interval_last_ = 0.0;
};

int cvode_rhs(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* sys = static_cast<JointSystem*>(user_data);
  try {
    return sys->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (...) {
    sys->error = std::current_exception();
    return -1;
  }
}

int cvode_roots(double, N_Vector y, double* g, void* user_data) {
  auto* sys = static_cast<JointSystem*>(user_data);
  try {
    sys->events(N_VGetArrayPointer(y), g);
    return 0;
  } catch (...) {
    sys->error = std::current_exception();
    return -1;
  }
}

void cvode_error_handler(int, const char*, const char* function, char* msg, void* user_data) {
  auto* message = static_cast<std::string*>(user_data);
  *message = std::string(function) + ": " + msg;
}

SimStatus status_from_flag(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return SimStatus::kTooMuchWork;
    case CV_TOO_MUCH_ACC:
      return SimStatus::kTooMuchAccuracy;
    case CV_ERR_FAILURE:
      return SimStatus::kErrorTestFailure;
    case CV_CONV_FAILURE:
      return SimStatus::kConvergenceFailure;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
      return SimStatus::kRhsFailure;
    case CV_RTFUNC_FAIL:
      return SimStatus::kEventFailure;
    default:
      return SimStatus::kSolverFailure;
  }
}

// Sorted, de-duplicated times strictly inside (t0, tf), then tf. Breakpoints
// within `snap` of an output time are moved onto it, so no sliver interval
// is created by rounding.
std::vector<double> interval_ends(const std::vector<TruthAgent>& agents, double t0, double tf,
                                  const std::vector<double>& outputs) {
  std::vector<double> ends;
  auto collect = [&](const std::vector<double>& times) {
    for (double t : times)
      if (t > t0 && t < tf) ends.push_back(t);
  };
  for (const auto& a : agents) {
    collect(a.control->breakpoints());
    if (a.disturbance) collect(a.disturbance->breakpoints());
  }
  const double snap = 1e-9 * std::max(1.0, std::abs(tf));
  for (double& t : ends) {
    auto it = std::lower_bound(outputs.begin(), outputs.end(), t - snap);
    if (it != outputs.end() && std::abs(*it - t) <= snap) t = *it;
  }
  ends.push_back(tf);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end(),
                         [snap](double a, double b) { return std::abs(a - b) <= snap; }),
             ends.end());
  return ends;
}

void record(JointSystem& sys, TruthResult& result, std::size_t k, double t, const double* y) {
  Eigen::Map<const Eigen::VectorXd> Y(y, sys.state_dim());
  result.t_s(k) = t;
  for (std::size_t i = 0; i < sys.agent_count(); ++i) {
    const int n = sys.agent(i).model->state_dim();
    const auto x_i = Y.segment(sys.state_offset(i), n);
    sys.evaluate_inputs(i, t, x_i);
    result.agents[i].x.row(k) = x_i.transpose();
    result.agents[i].u.row(k) = sys.u(i).transpose();
    result.agents[i].d.row(k) = sys.d(i).transpose();
  }
  for (std::size_t j = 0; j < sys.coupled_count(); ++j) {
    int column = 0;
    for (std::size_t q = 0; q < j; ++q) column += sys.coupled(q).layout().size();
    const int n = sys.coupled(j).layout().size();
    result.coupled.block(k, column, 1, n) = Y.segment(sys.coupled_offset(j), n).transpose();
  }
}

void validate(const std::vector<TruthAgent>& agents, double t0, double tf, double dt,
              const IntegratorSettings& s) {
  if (agents.empty()) throw std::invalid_argument("no agents to simulate");
  if (!(tf > t0)) throw std::invalid_argument("final time must exceed initial time");
  if (!(dt > 0.0)) throw std::invalid_argument("output interval must be positive");
  if (!(s.rtol > 0.0) || !(s.atol > 0.0) || s.max_steps <= 0)
    throw std::invalid_argument("integrator tolerances and step limit must be positive");
  for (const auto& a : agents) {
    if (!a.model || !a.control) throw std::invalid_argument("agent without model or control law");
    if (a.x0.size() != a.model->state_dim())
      throw std::invalid_argument("initial state has wrong size");
    if (a.control->control_dim() != a.model->control_dim())
      throw std::invalid_argument("control law size differs from the model's");
  }
}

}  // namespace

TruthResult simulate_truth(const std::vector<TruthAgent>& agents, double t0, double tf,
                           double dt_out, const IntegratorSettings& settings) {
  return simulate_truth(agents, {}, t0, tf, dt_out, settings);
}

TruthResult simulate_truth(const std::vector<TruthAgent>& agents,
                           const std::vector<const CoupledState*>& coupled, double t0, double tf,
                           double dt_out, const IntegratorSettings& settings,
                           const std::vector<Eigen::VectorXd>& coupled_initial) {
  if (!coupled_initial.empty() && coupled_initial.size() != coupled.size())
    throw std::invalid_argument("one initial value per coupled state");
  validate(agents, t0, tf, dt_out, settings);
  JointSystem sys(agents, coupled, settings.saturate_inputs);

  std::vector<double> outputs;
  for (long j = 0;; ++j) {
    const double t = t0 + static_cast<double>(j) * dt_out;
    if (t >= tf - 1e-9 * std::max(1.0, std::abs(tf))) break;
    outputs.push_back(t);
  }
  outputs.push_back(tf);
  const std::vector<double> ends = interval_ends(agents, t0, tf, outputs);

  TruthResult result;
  result.t_s.resize(static_cast<Eigen::Index>(outputs.size()));
  for (const auto& a : agents) {
    const auto K = static_cast<Eigen::Index>(outputs.size());
    result.agents.push_back({Eigen::MatrixXd(K, a.model->state_dim()),
                             Eigen::MatrixXd(K, a.model->control_dim()),
                             Eigen::MatrixXd(K, a.model->control_dim())});
  }
  result.coupled.resize(static_cast<Eigen::Index>(outputs.size()),
                        sys.state_dim() - sys.agent_state_dim());

  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0) throw std::runtime_error("SUNContext_Create");
  ContextPtr ctx(raw_ctx);
  VectorPtr y(N_VNew_Serial(sys.state_dim(), ctx.get()));
  {
    Eigen::Map<Eigen::VectorXd> Y(N_VGetArrayPointer(y.get()), sys.state_dim());
    for (std::size_t i = 0; i < agents.size(); ++i)
      Y.segment(sys.state_offset(i), agents[i].x0.size()) = agents[i].x0;
    for (std::size_t j = 0; j < coupled.size(); ++j)
      Y.segment(sys.coupled_offset(j), coupled[j]->layout().size()) =
          coupled_initial.empty() ? coupled[j]->initial_value() : coupled_initial[j];
  }
  const bool adams = settings.method == IntegratorSettings::Method::kAdams;
  CvodePtr mem(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx.get()));
  NonlinSolPtr fixed_point;
  MatrixPtr matrix;
  LinSolPtr linear_solver;
  std::string cvode_message;
  std::size_t next_out = 0;
  long steps_before_reinit = 0;
  auto count_steps = [&] {
    long steps = 0;
    CVodeGetNumSteps(mem.get(), &steps);
    result.steps = steps_before_reinit + steps;
  };
  auto reinit = [&](double t_start) {
    count_steps();
    steps_before_reinit = result.steps;
    return CVodeReInit(mem.get(), t_start, y.get()) == CV_SUCCESS;
  };
  auto fail = [&](SimStatus status, const std::string& what, double t) {
    count_steps();
    // Keep only the outputs actually reached.
    const auto K = static_cast<Eigen::Index>(next_out);
    result.t_s.conservativeResize(K);
    result.coupled.conservativeResize(K, Eigen::NoChange);
    for (auto& a : result.agents) {
      a.x.conservativeResize(K, Eigen::NoChange);
      a.u.conservativeResize(K, Eigen::NoChange);
      a.d.conservativeResize(K, Eigen::NoChange);
    }
    result.status = status;
    result.message = what.empty() ? std::string(to_string(status)) : what;
    result.t_reached_s = t;
    return result;
  };
  int flag = CVodeInit(mem.get(), cvode_rhs, t0, y.get());
  flag |= CVodeSetUserData(mem.get(), &sys);
  flag |= CVodeSetErrHandlerFn(mem.get(), cvode_error_handler, &cvode_message);
  flag |= CVodeSStolerances(mem.get(), settings.rtol, settings.atol);
  flag |= CVodeSetMaxNumSteps(mem.get(), settings.max_steps);
  if (adams) {
    // Orbital dynamics are non-stiff: Adams with fixed-point iteration needs no Jacobian.
    fixed_point.reset(SUNNonlinSol_FixedPoint(y.get(), 0, ctx.get()));
    flag |= CVodeSetNonlinearSolver(mem.get(), fixed_point.get());
  } else {
    matrix.reset(SUNDenseMatrix(sys.state_dim(), sys.state_dim(), ctx.get()));
    linear_solver.reset(SUNLinSol_Dense(y.get(), matrix.get(), ctx.get()));
    flag |= CVodeSetLinearSolver(mem.get(), linear_solver.get(), matrix.get());
  }
  if (sys.event_count() > 0) {
    flag |= CVodeRootInit(mem.get(), sys.event_count(), cvode_roots);
    // Only upward crossings switch; after a switch the function decreases.
    std::vector<int> direction(static_cast<std::size_t>(sys.event_count()), 1);
    flag |= CVodeSetRootDirection(mem.get(), direction.data());
  }
  if (flag != CV_SUCCESS)
    return fail(SimStatus::kSolverFailure, "CVODE setup failed: " + cvode_message, t0);

  std::vector<int> root_info(static_cast<std::size_t>(sys.event_count()));
  double t = t0;
  double interval_start = t0;
  for (double b : ends) {
    sys.set_interval(interval_start, b);
    if (interval_start > t0 && !reinit(interval_start))
      return fail(SimStatus::kSolverFailure, "CVodeReInit: " + cvode_message, t);
    CVodeSetStopTime(mem.get(), b);
    if (next_out < outputs.size() && outputs[next_out] == t) {
      record(sys, result, next_out, t, N_VGetArrayPointer(y.get()));
      ++next_out;
    }
    while (t < b) {
      const double target = next_out < outputs.size() ? std::min(outputs[next_out], b) : b;
      flag = CVode(mem.get(), target, y.get(), &t, CV_NORMAL);
      if (sys.error) std::rethrow_exception(sys.error);
      if (flag < 0) return fail(status_from_flag(flag), cvode_message, t);
      if (!Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y.get()), sys.state_dim())
               .allFinite())
        return fail(SimStatus::kNonFiniteState, "state became non-finite", t);
      if (flag == CV_ROOT_RETURN) {
        CVodeGetRootInfo(mem.get(), root_info.data());
        result.events += sys.apply_events(root_info.data(), t, N_VGetArrayPointer(y.get()),
                                          result.coupled_events);
        if (!reinit(t))
          return fail(SimStatus::kSolverFailure, "CVodeReInit after event: " + cvode_message, t);
        CVodeSetStopTime(mem.get(), b);
        continue;
      }
      if (t == target && next_out < outputs.size() && target == outputs[next_out] && t < b) {
        record(sys, result, next_out, t, N_VGetArrayPointer(y.get()));
        ++next_out;
      }
    }
    t = b;
    interval_start = b;
  }
  // Outputs at interior interval ends are recorded at the start of the next
  // interval (inputs right-continuous); tf itself is recorded here.
  if (next_out < outputs.size()) {
    record(sys, result, next_out, tf, N_VGetArrayPointer(y.get()));
    ++next_out;
  }
  count_steps();
  result.t_reached_s = tf;
  return result;
}

}  // namespace wolf
