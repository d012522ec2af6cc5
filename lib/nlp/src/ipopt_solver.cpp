#include "wolf/nlp/ipopt_solver.hpp"

#include <malloc.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpUtils.hpp>
#include <chrono>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "ma27_ldl.hpp"

// Ipopt times each of its tasks (two clock readings at every start and stop,
// about 110 per iteration) with Ipopt::CpuTime and Ipopt::SysTime, which
// call getrusage: a system call, which on a virtual machine costs more than
// the rest of the reading (7.7 % of a convex subproblem's time in perf), and
// Ipopt 3.11 has no option to stop it. These definitions take the place of
// libipopt's (it calls them through its procedure linkage table, so the
// executable's definition binds first): the process's monotonic clock, read
// without a system call, as the "CPU" time, and no system time. Only
// Ipopt's timing statistics and its max_cpu_time test read them, so that
// limit becomes one on the solve's wall time (which bounds its CPU time);
// the iterates do not depend on them.
namespace Ipopt {
Number CpuTime() {
  return std::chrono::duration<Number>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
Number SysTime() {
  return 0.0;
}
}  // namespace Ipopt

namespace wolf {

const char* to_string(NlpStatus status) {
  switch (status) {
    case NlpStatus::kSolved:
      return "solved";
    case NlpStatus::kSolvedToAcceptableLevel:
      return "solved_to_acceptable_level";
    case NlpStatus::kInfeasible:
      return "infeasible";
    case NlpStatus::kMaxIterations:
      return "max_iterations";
    case NlpStatus::kMaxCpuTime:
      return "max_cpu_time";
    case NlpStatus::kDiverging:
      return "diverging";
    case NlpStatus::kRestorationFailed:
      return "restoration_failed";
    case NlpStatus::kStepComputationError:
      return "step_computation_error";
    case NlpStatus::kEvaluationError:
      return "evaluation_error";
    case NlpStatus::kInvalidProblem:
      return "invalid_problem";
    case NlpStatus::kInternalError:
      return "internal_error";
  }
  return "unknown";
}

namespace {

using Ipopt::Index;
using Ipopt::Number;

NlpStatus map_status(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
      return NlpStatus::kSolved;
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return NlpStatus::kSolvedToAcceptableLevel;
    case Ipopt::LOCAL_INFEASIBILITY:
      return NlpStatus::kInfeasible;
    case Ipopt::MAXITER_EXCEEDED:
      return NlpStatus::kMaxIterations;
    case Ipopt::CPUTIME_EXCEEDED:
      return NlpStatus::kMaxCpuTime;
    case Ipopt::DIVERGING_ITERATES:
      return NlpStatus::kDiverging;
    case Ipopt::RESTORATION_FAILURE:
      return NlpStatus::kRestorationFailed;
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return NlpStatus::kStepComputationError;
    case Ipopt::INVALID_NUMBER_DETECTED:
      return NlpStatus::kEvaluationError;
    case Ipopt::INVALID_OPTION:
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return NlpStatus::kInvalidProblem;
    default:
      return NlpStatus::kInternalError;
  }
}

// Keeps MUMPS's workspace mapped between solves (toolchain notes: repeated
// solves ran ~1.8x slower otherwise).
void tune_allocator_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
    mallopt(M_TOP_PAD, 64 * 1024 * 1024);
  });
}

// Copies numbers between Ipopt and a SparseNlp; catches everything.
class Adapter final : public Ipopt::TNLP {
 public:
  Adapter(SparseNlp& nlp, NlpResult& result, const NlpResult* warm)
      : nlp_(nlp), result_(result), warm_(warm) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.variable_count();
    m = nlp_.constraint_count();
    nnz_jac = nlp_.jacobian_pattern().size();
    nnz_h = nlp_.has_hessian() ? nlp_.hessian_pattern().size() : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    return guarded([&] {
      Eigen::VectorXd xl(n), xu(n), gl(m), gu(m);
      nlp_.bounds(xl, xu, gl, gu);
      constexpr double kIpoptInf = 1e19;  // Ipopt's default nlp_upper_bound_inf
      auto copy = [](const Eigen::VectorXd& v, Number* out) {
        for (Eigen::Index i = 0; i < v.size(); ++i)
          out[i] = std::isinf(v(i)) ? (v(i) > 0 ? kIpoptInf : -kIpoptInf) : v(i);
      };
      copy(xl, x_l);
      copy(xu, x_u);
      copy(gl, g_l);
      copy(gu, g_u);
    });
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (warm_ != nullptr) {
      if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = warm_->x;
      if (init_z) {
        Eigen::Map<Eigen::VectorXd>(z_L, n) = warm_->z_lower;
        Eigen::Map<Eigen::VectorXd>(z_U, n) = warm_->z_upper;
      }
      if (init_lambda) Eigen::Map<Eigen::VectorXd>(lambda, m) = warm_->lambda;
      return true;
    }
    if (init_z || init_lambda) return false;  // a cold start is primal only
    if (!init_x) return true;
    return guarded([&] { nlp_.initial_point(Eigen::Map<Eigen::VectorXd>(x, n)); });
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    return guarded([&] { f = nlp_.objective(map(x, n)); }) && std::isfinite(f);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    return guarded([&] {
      Eigen::Map<Eigen::VectorXd> out(grad, n);
      nlp_.gradient(map(x, n), out);
      if (!out.allFinite()) throw std::runtime_error("non-finite objective gradient");
    });
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    return guarded([&] {
      Eigen::Map<Eigen::VectorXd> out(g, m);
      nlp_.constraints(map(x, n), out);
      if (!out.allFinite()) throw std::runtime_error("non-finite constraint value");
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    return guarded([&] {
      if (values == nullptr) {
        const SparsityPattern& p = nlp_.jacobian_pattern();
        std::copy(p.rows.begin(), p.rows.end(), rows);
        std::copy(p.cols.begin(), p.cols.end(), cols);
        return;
      }
      nlp_.jacobian_values(map(x, n), values);
      if (!Eigen::Map<Eigen::VectorXd>(values, nele).allFinite())
        throw std::runtime_error("non-finite constraint Jacobian");
    });
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index nele, Index* rows, Index* cols, Number* values) override {
    return guarded([&] {
      if (values == nullptr) {
        const SparsityPattern& p = nlp_.hessian_pattern();
        std::copy(p.rows.begin(), p.rows.end(), rows);
        std::copy(p.cols.begin(), p.cols.end(), cols);
        return;
      }
      nlp_.hessian_values(map(x, n), obj_factor, map(lambda, m), values);
      if (!Eigen::Map<Eigen::VectorXd>(values, nele).allFinite())
        throw std::runtime_error("non-finite Hessian");
    });
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.status = map_status(status);
    result_.x = map(x, n);
    result_.z_lower = map(z_L, n);
    result_.z_upper = map(z_U, n);
    result_.lambda = map(lambda, m);
    result_.objective = obj_value;
  }

  const std::string& error() const { return error_; }

 private:
  static Eigen::Map<const Eigen::VectorXd> map(const Number* p, Index n) {
    return Eigen::Map<const Eigen::VectorXd>(p, n);
  }

  template <class F>
  bool guarded(F&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      if (error_.empty()) error_ = e.what();
    } catch (...) {
      if (error_.empty()) error_ = "unknown exception in problem callback";
    }
    return false;
  }

  SparseNlp& nlp_;
  NlpResult& result_;
  const NlpResult* warm_;  // null: cold start from nlp_.initial_point()
  std::string error_;
};

}  // namespace

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  IpoptOptions options;
};

IpoptSolver::IpoptSolver(const IpoptOptions& options) : impl_(std::make_unique<Impl>()) {
  tune_allocator_once();
  impl_->options = options;
  impl_->app = IpoptApplicationFactory();
  auto& opts = *impl_->app->Options();
  auto require = [](bool ok, const std::string& name) {
    if (!ok) throw std::invalid_argument("Ipopt rejected option '" + name + "'");
  };
  require(opts.SetStringValue("sb", "yes"), "sb");
  require(opts.SetIntegerValue("print_level", options.print_level), "print_level");
  require(opts.SetNumericValue("tol", options.tol), "tol");
  require(opts.SetIntegerValue("max_iter", options.max_iter), "max_iter");
  require(opts.SetNumericValue("max_cpu_time", options.max_wall_time_s), "max_cpu_time");
  if (options.mehrotra)
    require(opts.SetStringValue("mehrotra_algorithm", "yes"), "mehrotra_algorithm");
  if (options.linear_solver == LinearSolver::kLdl) {
    detail::register_ldl_as_ma27();
    require(opts.SetStringValue("linear_solver", "ma27"), "linear_solver");
    require(opts.SetStringValue("linear_system_scaling", "none"), "linear_system_scaling");
    // The workspaces MA27AD asks for are exact: no over-allocation.
    require(opts.SetNumericValue("ma27_liw_init_factor", 1.0), "ma27_liw_init_factor");
    require(opts.SetNumericValue("ma27_la_init_factor", 1.0), "ma27_la_init_factor");
    // Refine a solve only when its residual asks for it (ratio above
    // Ipopt's residual_ratio_max), not once always: Ipopt checks every
    // solve's residual either way.
    require(opts.SetIntegerValue("min_refinement_steps", 0), "min_refinement_steps");
  }
  for (const auto& [name, value] : options.string_options)
    require(opts.SetStringValue(name, value), name);
  if (!(options.mu_init > 0.0) || !(options.warm_start_mu_init > 0.0))
    throw std::invalid_argument("Ipopt's initial barrier parameters must be > 0");
  for (const auto& [name, value] : options.numeric_options) {
    if (name == "mu_init")
      throw std::invalid_argument("Ipopt's mu_init is IpoptOptions::mu_init, not a further option");
    require(opts.SetNumericValue(name, value), name);
  }
  for (const auto& [name, value] : options.integer_options)
    require(opts.SetIntegerValue(name, value), name);
  // Initialize("") does not read ./ipopt.opt (Initialize() would).
  if (impl_->app->Initialize("") != Ipopt::Solve_Succeeded)
    throw std::invalid_argument("Ipopt initialisation failed");
}

IpoptSolver::~IpoptSolver() = default;

NlpResult IpoptSolver::solve(SparseNlp& nlp, const NlpResult* warm) {
  NlpResult result;
  auto& opts = *impl_->app->Options();
  const int n = nlp.variable_count(), m = nlp.constraint_count();
  if (warm != nullptr && (warm->x.size() != n || warm->z_lower.size() != n ||
                          warm->z_upper.size() != n || warm->lambda.size() != m))
    warm = nullptr;  // another problem's point: start cold
  // Ipopt reads its options at every OptimizeTNLP: a warm start begins on the
  // previous point with small bound pushes and barrier parameter, a cold one
  // at mu_init with Ipopt's default pushes.
  opts.SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  opts.SetNumericValue("mu_init",
                       warm ? impl_->options.warm_start_mu_init : impl_->options.mu_init);
  if (warm) {
    for (const char* push :
         {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
          "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      opts.SetNumericValue(push, 1e-6);
  }
  opts.SetStringValue("hessian_approximation", nlp.has_hessian() ? "exact" : "limited-memory");
  const bool constant = impl_->options.linear_constraints_constant && nlp.constraints_linear();
  opts.SetStringValue("jac_c_constant", constant ? "yes" : "no");
  opts.SetStringValue("jac_d_constant", constant ? "yes" : "no");
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(nlp, result, warm);
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  try {
    status = impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(adapter)));
  } catch (const std::exception& e) {
    result.status = NlpStatus::kInternalError;
    result.message = e.what();
    return result;
  }
  if (auto stats = impl_->app->Statistics(); IsValid(stats))
    result.iterations = stats->IterationCount();
  // A failed evaluation at a trial point is recoverable (Ipopt cuts the
  // step back); it is the outcome only when the solve did not succeed.
  if (!adapter->error().empty() && !succeeded(result.status)) {
    result.status = NlpStatus::kEvaluationError;
    result.message = adapter->error();
  } else if (result.x.size() == 0) {
    // Ipopt stopped before finalize_solution (e.g. invalid problem dimensions).
    const bool invalid = status == Ipopt::Not_Enough_Degrees_Of_Freedom ||
                         status == Ipopt::Invalid_Problem_Definition ||
                         status == Ipopt::Invalid_Option;
    result.status = invalid ? NlpStatus::kInvalidProblem : NlpStatus::kInternalError;
    result.message = "Ipopt returned status " + std::to_string(static_cast<int>(status));
  }
  return result;
}

}  // namespace wolf
