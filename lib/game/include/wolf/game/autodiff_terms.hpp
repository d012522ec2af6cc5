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
#include <Eigen/Core>
// AutoDiff needs Eigen/Core first.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/AutoDiff>
#include <utility>

#include "wolf/game/game.hpp"

namespace wolf {

// Derivative vectors live on the stack (no allocation per operation): up to
// kMaxAdDim stage variables, i.e. four spacecraft players.
inline constexpr int kMaxAdDim = 72;
using AdDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxAdDim, 1>;
using AdScalar = Eigen::AutoDiffScalar<AdDerivatives>;
using AdVector = Eigen::Matrix<AdScalar, Eigen::Dynamic, 1>;

inline AdVector make_ad(const VecRef& w) {
  if (w.size() > kMaxAdDim)
    throw std::invalid_argument("automatic differentiation supports at most 72 stage variables");
  AdVector a(w.size());
  for (Eigen::Index i = 0; i < w.size(); ++i)
    a(i) = AdScalar(w(i), static_cast<int>(w.size()), static_cast<int>(i));
  return a;
}

// Stage cost weight * F(t, w); no terminal part.
template <class F>
class AutoDiffStageCost final : public CostTerm {
 public:
  AutoDiffStageCost(F f, double weight) : f_(std::move(f)), weight_(weight) {}

  double stage_value(double t, const VecRef& w) const override {
    return weight_ * f_(t, Eigen::VectorXd(w));
  }
  void stage_gradient(double t, const VecRef& w, VecOut g) const override {
    const AdScalar v = f_(t, make_ad(w));
    if (v.derivatives().size() == 0) {
      g.setZero();  // the value does not depend on w
    } else {
      g = weight_ * v.derivatives();
    }
  }
  void stage_hessian(double t, const VecRef& w, MatOut H) const override {
    const Eigen::Index n = w.size();
    Eigen::VectorXd x = w, gp(n), gm(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(w(i)));
      x(i) = w(i) + h;
      stage_gradient(t, x, gp);
      x(i) = w(i) - h;
      stage_gradient(t, x, gm);
      x(i) = w(i);
      H.col(i) = (gp - gm) / (2.0 * h);
    }
    H = 0.5 * (H + H.transpose()).eval();
  }
  double terminal_value(const VecRef&) const override { return 0.0; }
  void terminal_gradient(const VecRef&, VecOut g) const override { g.setZero(); }
  void terminal_hessian(const VecRef&, MatOut H) const override { H.setZero(); }

  const F& function() const { return f_; }

 private:
  F f_;
  double weight_;
};

template <class F>
class AutoDiffConstraint final : public ConstraintFunction {
 public:
  explicit AutoDiffConstraint(F f) : f_(std::move(f)) {}
  int dim() const override { return F::kDim; }
  void value(double t, const VecRef& w, VecOut c) const override {
    Eigen::VectorXd out(F::kDim);
    f_(t, Eigen::VectorXd(w), out);
    c = out;
  }
  void jacobian(double t, const VecRef& w, MatOut J) const override {
    AdVector out(F::kDim);
    f_(t, make_ad(w), out);
    for (int r = 0; r < F::kDim; ++r) {
      if (out(r).derivatives().size() == 0) {
        J.row(r).setZero();
      } else {
        J.row(r) = out(r).derivatives().transpose();
      }
    }
  }

 private:
  F f_;
};

}  // namespace wolf
