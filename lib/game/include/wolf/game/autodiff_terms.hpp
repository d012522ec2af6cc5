#pragma once
// Cost and constraint terms written once as templates on the scalar type:
// values in double, gradients and Jacobians exactly by forward-mode automatic
// differentiation (Eigen's AutoDiffScalar), cost Hessians by central
// differences of that exact gradient.
//
// A stage function F provides
//   template <class T> T operator()(double t, const Eigen::Matrix<T, -1, 1>& w) const;
// (a cost) or, for a vector constraint of dimension F::kDim,
//   template <class T> void operator()(double t, const Eigen::Matrix<T, -1, 1>& w,
//                                      Eigen::Matrix<T, -1, 1>& c) const;
// and the stage indices it reads,
//   std::vector<int> inputs() const;
// Derivatives are seeded on those only (the rest of w enters as constants),
// and the cost Hessian differences only them: a space-game term reads ~15 of
// the ~60 stage variables of two tube spacecraft.
#include <Eigen/Core>
// AutoDiff needs Eigen/Core first.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/AutoDiff>
#include <utility>
#include <vector>

#include "wolf/core/finite_difference.hpp"
#include "wolf/game/game.hpp"

namespace wolf {

// Derivative vectors live on the stack (no allocation per operation): up to
// kMaxAdDim inputs per term.
inline constexpr int kMaxAdDim = 32;
using AdDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxAdDim, 1>;
using AdScalar = Eigen::AutoDiffScalar<AdDerivatives>;
using AdVector = Eigen::Matrix<AdScalar, Eigen::Dynamic, 1>;

// w with derivatives seeded on `seeds` (derivative j for w(seeds[j])), a
// subset of `inputs`, written into `a`; the other inputs carry zero
// derivative vectors of the same size, not empty ones: Eigen's
// AutoDiffScalar cannot add an empty derivative expression to a sized one
// (e.g. (x * 2) + y: an assertion in debug builds, wrong derivatives in
// optimised ones).
inline void seed_ad(const VecRef& w, const std::vector<int>& inputs, const std::vector<int>& seeds,
                    AdVector& a) {
  const auto k = static_cast<Eigen::Index>(seeds.size());
  a.resize(w.size());
  for (Eigen::Index i = 0; i < w.size(); ++i) a(i) = AdScalar(w(i));
  for (int i : inputs) a(i) = AdScalar(w(i), AdDerivatives::Zero(k));
  for (Eigen::Index j = 0; j < k; ++j) a(seeds[j]) = AdScalar(w(seeds[j]), k, j);
}

// The inputs of F, checked against kMaxAdDim.
template <class F>
std::vector<int> checked_inputs(const F& f) {
  std::vector<int> inputs = f.inputs();
  if (static_cast<int>(inputs.size()) > kMaxAdDim)
    throw std::invalid_argument("automatic differentiation supports at most 32 inputs per term");
  return inputs;
}

// Derivative j of a value: zero when it stores none (a value that does not
// depend on the seeded inputs).
inline double input_derivative(const AdScalar& v, Eigen::Index j) {
  return v.derivatives().size() == 0 ? 0.0 : v.derivatives()(j);
}

// The terms' vectors, sized at their first evaluation and kept: the terms are
// evaluated at every knot of every SCP iteration and allocate nothing after
// that. A game (and so a term) is evaluated by one thread at a time.
struct AutoDiffWorkspace {
  Eigen::VectorXd w, value, gradient;
  AdVector ad_w, ad_value;
  std::vector<int> column_of, columns;
  CentralDifferenceWorkspace differences;
};

// Stage cost weight * F(t, w); no terminal part.
template <class F>
class AutoDiffStageCost final : public CostTerm {
 public:
  AutoDiffStageCost(F f, double weight)
      : f_(std::move(f)), weight_(weight), inputs_(checked_inputs(f_)) {}

  double stage_value(double t, const VecRef& w) const override {
    ws_.w = w;
    return weight_ * f_(t, ws_.w);
  }
  void stage_gradient(double t, const VecRef& w, VecOut g) const override {
    seeded_gradient(t, w, inputs_, ws_.gradient);
    g.setZero();
    for (std::size_t j = 0; j < inputs_.size(); ++j)
      g(inputs_[j]) = ws_.gradient(static_cast<Eigen::Index>(j));
  }
  // Central differences of the exact gradient in the requested inputs (the
  // block's columns); zero where an index is not an input. The gradient is
  // seeded on those columns alone: forward mode computes each derivative
  // component on its own, so each is the one a fully seeded gradient gives
  // (to rounding), at a fraction of the cost.
  void stage_hessian(double t, const VecRef& w, const std::vector<int>& indices,
                     MatOut H) const override {
    // Each requested index's position among the differenced columns (-1:
    // not an input).
    std::vector<int>&column_of = ws_.column_of, &columns = ws_.columns;
    column_of.assign(indices.size(), -1);
    columns.clear();
    for (std::size_t a = 0; a < indices.size(); ++a) {
      if (std::find(inputs_.begin(), inputs_.end(), indices[a]) == inputs_.end()) continue;
      column_of[a] = static_cast<int>(columns.size());
      columns.push_back(indices[a]);
    }
    H.setZero();
    if (columns.empty()) return;
    ws_.w = w;
    const auto D = central_difference_columns(
        [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) { seeded_gradient(t, x, columns, g); },
        ws_.w, columns, ws_.differences);
    for (std::size_t a = 0; a < indices.size(); ++a)
      for (std::size_t b = 0; b < indices.size(); ++b)
        if (column_of[a] >= 0 && column_of[b] >= 0)
          H(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
              0.5 * (D(column_of[a], column_of[b]) + D(column_of[b], column_of[a]));
  }
  double terminal_value(const VecRef&) const override { return 0.0; }
  void terminal_gradient(const VecRef&, VecOut g) const override { g.setZero(); }
  void terminal_hessian(const VecRef&, MatOut H) const override { H.setZero(); }

  const F& function() const { return f_; }

 private:
  // weight * dF / dw(seeds) into g, seeds a subset of the inputs.
  void seeded_gradient(double t, const VecRef& w, const std::vector<int>& seeds,
                       Eigen::VectorXd& g) const {
    seed_ad(w, inputs_, seeds, ws_.ad_w);
    const AdScalar v = f_(t, ws_.ad_w);
    g.resize(static_cast<Eigen::Index>(seeds.size()));
    for (Eigen::Index j = 0; j < g.size(); ++j) g(j) = weight_ * input_derivative(v, j);
  }

  F f_;
  double weight_;
  std::vector<int> inputs_;
  mutable AutoDiffWorkspace ws_;
};

template <class F>
class AutoDiffConstraint final : public ConstraintFunction {
 public:
  explicit AutoDiffConstraint(F f) : f_(std::move(f)), inputs_(checked_inputs(f_)) {}
  int dim() const override { return F::kDim; }
  void value(double t, const VecRef& w, VecOut c) const override {
    ws_.w = w;
    ws_.value.resize(F::kDim);
    f_(t, ws_.w, ws_.value);
    c = ws_.value;
  }
  void jacobian(double t, const VecRef& w, MatOut J) const override {
    seed_ad(w, inputs_, inputs_, ws_.ad_w);
    ws_.ad_value.resize(F::kDim);
    f_(t, ws_.ad_w, ws_.ad_value);
    J.setZero();
    for (int r = 0; r < F::kDim; ++r)
      for (std::size_t j = 0; j < inputs_.size(); ++j)
        J(r, inputs_[j]) = input_derivative(ws_.ad_value(r), static_cast<Eigen::Index>(j));
  }

 private:
  F f_;
  std::vector<int> inputs_;
  mutable AutoDiffWorkspace ws_;
};

}  // namespace wolf
