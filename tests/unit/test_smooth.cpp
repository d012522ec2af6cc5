// The overflow-safe smooth functions (game/smooth.hpp) over the whole double
// range: value, derivative (automatic differentiation) and second derivative
// (central differences of that derivative, as the cost Hessians take it)
// finite everywhere, equal to the textbook forms where those are accurate,
// and with the right limits where those overflow or cancel.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "wolf/game/smooth.hpp"

namespace wolf {
namespace {

using Ad1 = Eigen::AutoDiffScalar<Eigen::VectorXd>;

Ad1 seeded(double x) {
  return Ad1(x, 1, 0);
}

// Extreme and ordinary inputs of both signs.
std::vector<double> sweep() {
  std::vector<double> v = {0.0};
  for (double m : {1e-300, 1e-12, 1e-3, 0.5, 1.0, 30.0, 700.0, 710.0, 1e5, 1e154, 1e200, 1e308,
                   std::numeric_limits<double>::max()}) {
    v.push_back(m);
    v.push_back(-m);
  }
  return v;
}

// f's value, derivative and a central difference of the derivative.
template <class F>
void expect_finite_to_second_order(F f, double x, const char* name) {
  const Ad1 y = f(seeded(x));
  ASSERT_TRUE(std::isfinite(y.value())) << name << "(" << x << ")";
  const double d = y.derivatives().size() ? y.derivatives()(0) : 0.0;
  ASSERT_TRUE(std::isfinite(d)) << name << "'(" << x << ")";
  const double h = 1e-6 * std::max(1.0, std::abs(x));
  if (!std::isfinite(x + h) || !std::isfinite(x - h)) return;
  const Ad1 yp = f(seeded(x + h)), ym = f(seeded(x - h));
  const double dp = yp.derivatives().size() ? yp.derivatives()(0) : 0.0;
  const double dm = ym.derivatives().size() ? ym.derivatives()(0) : 0.0;
  EXPECT_TRUE(std::isfinite((dp - dm) / (2.0 * h))) << name << "''(" << x << ")";
}

TEST(Smooth, SigmoidIsFiniteEverywhereAndMatchesTheTextbookForm) {
  for (double z : sweep()) {
    expect_finite_to_second_order([](const Ad1& a) { return sigmoid(a); }, z, "sigmoid");
    const double s = sigmoid(z);
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
    if (std::abs(z) < 30.0) {
      EXPECT_NEAR(s, 1.0 / (1.0 + std::exp(-z)), 1e-15) << z;
    }
  }
  EXPECT_EQ(sigmoid(-1e6), 0.0);
  EXPECT_EQ(sigmoid(1e6), 1.0);
  // The derivative s (1 - s) where exp(-z) overflows (the textbook form gives inf / inf).
  const Ad1 far = sigmoid(seeded(-800.0));
  EXPECT_EQ(far.derivatives()(0), 0.0);
  EXPECT_TRUE(std::isnan((std::exp(800.0) / ((1.0 + std::exp(800.0)) * (1.0 + std::exp(800.0))))));
}

TEST(Smooth, SmoothPositiveIsFiniteEverywhereWithoutCancellation) {
  const double eps = 0.05;
  for (double c : sweep()) {
    expect_finite_to_second_order([&](const Ad1& a) { return smooth_positive(a, eps); }, c,
                                  "smooth_positive");
    const double v = smooth_positive(c, eps);
    EXPECT_GE(v, std::max(c, 0.0)) << c;
    EXPECT_GT(v, 0.0) << c;  // positive where the textbook form cancels to 0
    if (std::abs(c) < 1e3) {
      EXPECT_NEAR(v, 0.5 * (c + std::sqrt(c * c + eps * eps)), 1e-12 * std::max(1.0, c)) << c;
    }
  }
  // Far below zero: eps^2 / (4 |c|), where c + sqrt(c^2 + eps^2) rounds to 0.
  EXPECT_NEAR(smooth_positive(-1e8, eps), eps * eps / 4e8, 1e-12 * eps * eps / 4e8);
  EXPECT_EQ(0.5 * (-1e8 + std::sqrt(1e16 + eps * eps)), 0.0);
}

TEST(Smooth, SmoothNormIsFiniteEverywhereWithoutCancellation) {
  const double eps = 1e-4;
  for (double a : sweep())
    for (double b : {0.0, 1e-8, -3.0, 1e200}) {
      auto f = [&](const Ad1& x) {
        return smooth_norm(Eigen::Matrix<Ad1, 3, 1>(x, Ad1(b), Ad1(0.5 * b)), eps);
      };
      expect_finite_to_second_order(f, a, "smooth_norm");
      const Eigen::Vector3d v(a, b, 0.5 * b);
      const double n = smooth_norm(v, eps);
      EXPECT_GE(n, 0.0);
      if (v.norm() < 1e3) {
        EXPECT_NEAR(n, std::sqrt(v.squaredNorm() + eps * eps) - eps,
                    1e-12 * std::max(1.0, v.norm()));
      }
      const double norm = v.stableNorm();  // finite where v.norm() overflows
      if (norm > 1e3) {
        EXPECT_NEAR(n, norm - eps, 1e-12 * norm);
      }
    }
  // Small |v|: |v|^2 / (2 eps), where sqrt(|v|^2 + eps^2) - eps loses every digit.
  const Eigen::Vector3d tiny(1e-12, 0.0, 0.0);
  EXPECT_NEAR(smooth_norm(tiny, eps), 1e-24 / (2.0 * eps), 1e-12 * 1e-24 / (2.0 * eps));
  EXPECT_EQ(smooth_magnitude(Eigen::Vector3d(1e300, 1e300, 0.0), eps), std::sqrt(2.0) * 1e300);
}

TEST(Smooth, AntennaGainIsFiniteForAnyCosineInput) {
  const double g_min = 0.01, beta = 20.6;
  for (double c : sweep()) {
    expect_finite_to_second_order([&](const Ad1& a) { return antenna_gain(a, g_min, beta); }, c,
                                  "antenna_gain");
    const double g = antenna_gain(c, g_min, beta);
    EXPECT_GE(g, g_min);
    if (c <= 1.0) {
      EXPECT_LE(g, 1.0) << c;
    } else {  // not a cosine: above 1 by at most what c's excess implies, and bounded
      EXPECT_LE(g - 1.0, (1.0 - g_min) * beta * (c - 1.0)) << c;
      EXPECT_LT(g, 2.0) << c;
    }
  }
  EXPECT_DOUBLE_EQ(antenna_gain(1.0, g_min, beta), 1.0);
  EXPECT_NEAR(antenna_gain(0.9, g_min, beta), g_min + (1 - g_min) * std::exp(-beta * 0.1), 1e-15);
}

// A cosine rounded above 1 keeps the gain's slope (1 - g_min) beta: a
// boresight pointed exactly along its line of sight sits there, and a zero
// slope above 1 would hide the gain's curvature from a difference of
// gradients.
TEST(Smooth, AntennaGainKeepsItsSlopeThroughExactPointing) {
  const double g_min = 0.01, beta = 20.6;
  for (double c : {1.0 - 1e-15, 1.0, 1.0 + 1e-15, 1.0 + 1e-9}) {
    const Ad1 g = antenna_gain(Ad1(c, Eigen::VectorXd::Ones(1)), g_min, beta);
    EXPECT_NEAR(g.derivatives()(0), (1.0 - g_min) * beta, 1e-6) << c - 1.0;
  }
}

}  // namespace
}  // namespace wolf
