#pragma once
// Smooth functions of the games' costs, constraints and truth states, in
// forms that cannot overflow in value or derivative for any finite input,
// templated on the scalar type (double or an automatic-differentiation
// scalar: branches are taken on the value, every branch is the same
// function, so derivatives stay exact).
//
//   sigmoid(z)              = 1 / (1 + exp(-z))
//   smooth_positive(c, eps) = (c + sqrt(c^2 + eps^2)) / 2          (>= max(c, 0))
//   smooth_norm(v, eps)     = sqrt(|v|^2 + eps^2) - eps            (zero at v = 0)
//   antenna_gain(c)         = g_min + (1 - g_min) exp(-beta (1 - c)), c a cosine
//
// The textbook forms overflow: exp(-z) for z < -709 (the occlusion's
// sigmoid of a blocker 33 m off the Sun line: its derivative inf / inf),
// c^2 or |v|^2 beyond 1e154, and they cancel: c + sqrt(c^2 + eps^2) for
// c << -eps, sqrt(|v|^2 + eps^2) - eps for |v| << eps.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

namespace wolf {

inline double value_of(double x) {
  return x;
}
template <class D>
double value_of(const Eigen::AutoDiffScalar<D>& x) {
  return x.value();
}

template <class T>
T sigmoid(const T& z) {
  using std::exp;
  if (value_of(z) >= 0.0) return 1.0 / (1.0 + exp(-z));
  const T e = exp(z);  // <= 1
  return e / (1.0 + e);
}

// sqrt(a^2 + b^2) scaled by max(|a|, |b|) (b > 0 a constant).
template <class T>
T smooth_hypot(const T& a, double b) {
  using std::abs;
  using std::sqrt;
  const double s = std::max(std::abs(value_of(a)), b);
  const T as = a / s;
  return s * sqrt(as * as + (b / s) * (b / s));
}

template <class T>
T smooth_positive(const T& c, double eps) {
  const T h = smooth_hypot(c, eps);
  if (value_of(c) >= 0.0) return 0.5 * c + 0.5 * h;
  return 0.25 * eps * eps / (0.5 * h - 0.5 * c);  // the same, without the cancellation
}

template <class T, int N, int Options, int MaxN>
T smooth_norm(const Eigen::Matrix<T, N, 1, Options, MaxN, 1>& v, double eps) {
  using std::sqrt;
  double s = eps;
  for (Eigen::Index i = 0; i < v.size(); ++i) s = std::max(s, std::abs(value_of(v(i))));
  const T q = (v / s).squaredNorm();  // |v|^2 / s^2 <= size
  const double e = eps / s;           // <= 1
  // |v|^2 / (sqrt(|v|^2 + eps^2) + eps), scaled by s.
  return s * q / (sqrt(q + e * e) + e);
}

// sqrt(|v|^2 + eps^2) >= |v|, the smoothed magnitude (its gradient v / it).
template <class T, int N, int Options, int MaxN>
T smooth_magnitude(const Eigen::Matrix<T, N, 1, Options, MaxN, 1>& v, double eps) {
  return smooth_norm(v, eps) + eps;
}

// g_min + (1 - g_min) exp(-beta (1 - c)) for a cosine c <= 1. A cosine
// rounded above 1 (a boresight pointed exactly along its line of sight)
// continues as 1 + x / (1 + x), x = beta (c - 1): the same value and slope at
// c = 1, bounded (< 2) for any input. (Cutting it to 1 zeroed the slope there,
// and with it the curvature a difference of gradients sees within ~1e-5 m
// of exact pointing.)
template <class T>
T antenna_gain(const T& c, double g_min, double beta) {
  using std::exp;
  const T x = beta * (c - 1.0);
  T e;
  if (value_of(x) <= 0.0)
    e = exp(x);
  else if (value_of(x) < 1.0)
    e = 1.0 + x / (1.0 + x);
  else
    e = 1.0 + 1.0 / (1.0 + 1.0 / x);  // the same, finite where x overflows
  return g_min + (1.0 - g_min) * e;
}

}  // namespace wolf
