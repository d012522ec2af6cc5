#pragma once
// Solver-independent statement of a sparse nonlinear program
//
//   min f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u,
//
// with exact first and second derivatives in fixed sparsity patterns. The
// patterns are structural: they never depend on values (an entry that is
// numerically zero stays in the pattern), so a solver can analyse them once.
// Outputs are assigned, never accumulated.
#include <Eigen/Core>
#include <vector>

namespace wolf {

struct SparsityPattern {
  std::vector<int> rows;
  std::vector<int> cols;
  int size() const { return static_cast<int>(rows.size()); }
  void add(int row, int col) {
    rows.push_back(row);
    cols.push_back(col);
  }
};

class SparseNlp {
 public:
  using Vec = Eigen::Ref<const Eigen::VectorXd>;
  using VecOut = Eigen::Ref<Eigen::VectorXd>;

  virtual ~SparseNlp() = default;
  virtual int variable_count() const = 0;
  virtual int constraint_count() const = 0;
  // Infinite bounds are +-inf (std::numeric_limits<double>::infinity()).
  virtual void bounds(VecOut x_lower, VecOut x_upper, VecOut g_lower, VecOut g_upper) const = 0;
  virtual void initial_point(VecOut x) const = 0;

  virtual double objective(const Vec& x) = 0;
  virtual void gradient(const Vec& x, VecOut grad) = 0;
  virtual void constraints(const Vec& x, VecOut g) = 0;
  virtual const SparsityPattern& jacobian_pattern() const = 0;
  virtual void jacobian_values(const Vec& x, double* values) = 0;

  // Lower triangle of the Hessian of obj_factor f + sum_j lambda_j g_j.
  // Problems without one are solved with a quasi-Newton approximation.
  virtual bool has_hessian() const { return true; }
  virtual const SparsityPattern& hessian_pattern() const = 0;
  virtual void hessian_values(const Vec& x, double obj_factor, const Vec& lambda,
                              double* values) = 0;

  // True when every constraint is linear (lets the solver skip re-evaluating
  // the Jacobian).
  virtual bool constraints_linear() const { return false; }
};

}  // namespace wolf
