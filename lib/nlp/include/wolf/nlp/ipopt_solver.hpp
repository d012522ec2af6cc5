#pragma once
// Thin Ipopt adapter: copies numbers between a SparseNlp and Ipopt's TNLP.
//
// Every option set is checked (an unknown option or invalid value throws
// std::invalid_argument); every Ipopt return status maps to NlpStatus;
// exceptions thrown by the problem inside a callback are caught there and
// reported as kEvaluationError, never propagated through Ipopt.
//
// Multiplier convention (Ipopt's): the Lagrangian is f + lambda' g, so the
// multiplier of an active upper bound g_j <= g_u is >= 0 and that of an active
// lower bound is <= 0.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wolf/nlp/sparse_nlp.hpp"

namespace wolf {

enum class NlpStatus {
  kSolved,
  kSolvedToAcceptableLevel,
  kInfeasible,
  kMaxIterations,
  kMaxCpuTime,
  kDiverging,
  kRestorationFailed,
  kStepComputationError,
  kEvaluationError,
  kInvalidProblem,
  kInternalError,
};
const char* to_string(NlpStatus status);
inline bool succeeded(NlpStatus s) {
  return s == NlpStatus::kSolved || s == NlpStatus::kSolvedToAcceptableLevel;
}

struct NlpResult {
  NlpStatus status = NlpStatus::kInternalError;
  std::string message;  // details of a failure (e.g. an exception's text)
  Eigen::VectorXd x;
  Eigen::VectorXd lambda;            // constraint multipliers (convention above)
  Eigen::VectorXd z_lower, z_upper;  // bound multipliers (>= 0)
  double objective = 0.0;
  int iterations = 0;
};

// Factorisation of Ipopt's KKT systems: MUMPS (pivoting; any NLP) or the
// fixed-pattern sparse LDL' of sparse_ldl.hpp, which Ipopt calls through its
// MA27 interface: without pivoting, so for convex problems (W + Sigma
// positive semidefinite), where it is as exact and about three times
// faster. On a nonconvex NLP an indefinite W shows up as a wrong inertia
// and Ipopt's regularisation takes over (a Nash certificate's best response
// stalled that way where MUMPS solved it).
enum class LinearSolver { kMumps, kLdl };

struct IpoptOptions {
  double tol = 1e-8;
  LinearSolver linear_solver = LinearSolver::kMumps;
  int max_iter = 500;
  // Ipopt's max_cpu_time, on the solve's wall time (see ipopt_solver.cpp:
  // WOLF's Ipopt::CpuTime reads the monotonic clock); reaching it gives
  // NlpStatus::kMaxCpuTime.
  double max_wall_time_s = 1e6;
  bool mehrotra = false;  // Mehrotra predictor-corrector (for convex problems)
  bool linear_constraints_constant = false;
  int print_level = 0;
  // Barrier parameter a cold solve begins with (Ipopt's mu_init; its
  // default 0.1), and the one a warm-started solve begins with: the previous
  // solution lies on the central path of a nearby problem near its end, so
  // about a tenth of `tol` takes the fewest iterations (docs/results.md).
  double mu_init = 0.1;
  double warm_start_mu_init = 1e-9;
  // Further options as (name, value) pairs, given in Ipopt's own syntax.
  std::vector<std::pair<std::string, std::string>> string_options;
  std::vector<std::pair<std::string, double>> numeric_options;
  std::vector<std::pair<std::string, int>> integer_options;
};

class IpoptSolver {
 public:
  // Throws std::invalid_argument when Ipopt rejects an option.
  explicit IpoptSolver(const IpoptOptions& options);
  ~IpoptSolver();
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  // Solves from nlp.initial_point(), or, given `warm` (a solution of a
  // problem of the same dimensions), from its primal-dual point with Ipopt's
  // warm-start options. Never throws for numerical failures.
  NlpResult solve(SparseNlp& nlp, const NlpResult* warm = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wolf
