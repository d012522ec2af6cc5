// Dynamic tubes as planning states: the tube model's Jacobians, the error and
// correction bounds against the sliding controller itself (sampled states in
// the boundary layer), and the WOLF constraints (tightened keep-out,
// ancillary authority): Jacobians against central differences, and the
// tightened keep-out's robustness against sampled deviations.
#include <gtest/gtest.h>

#include <random>

#include "../support/finite_difference.hpp"
#include "../support/weighted_hessian.hpp"
#include "wolf/dynamics/linear_model.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/games/keep_out/constraint.hpp"
#include "wolf/tube/robust_constraints.hpp"
#include "wolf/tube/sliding_mode.hpp"
#include "wolf/tube/tightening.hpp"

namespace wolf {
namespace {

constexpr double kLambdaT = 0.5, kLambdaR = 0.5;

ChiefOrbit leo_chief() {
  KeplerElements e;
  e.semi_major_axis_m = 6878137.0;
  e.eccentricity = 0.001;
  e.inclination_rad = 0.9;
  return ChiefOrbit(e);
}

std::shared_ptr<const DynamicsModel> spacecraft(const ChiefOrbit& chief) {
  SpacecraftParameters p;
  p.mass_kg = 100.0;
  p.inertia_kg_m2 = Eigen::Vector3d(10.0, 12.0, 8.0).asDiagonal();
  return make_spacecraft_model(chief, p);
}

Eigen::VectorXd spacecraft_state() {
  Eigen::VectorXd x(12);
  x << 40.0, -25.0, 10.0, 0.02, -0.01, 0.005, 0.1, -0.2, 0.05, 1e-3, -2e-3, 5e-4;
  return x;
}

const std::vector<NormBound> kBlocks = {{0, 3, 1.0}, {3, 3, 0.1}};  // thrust, torque

std::shared_ptr<const TubeBounds> tube_bounds(const DynamicsModel& core, double fraction) {
  return std::make_shared<TubeBounds>(core, spacecraft_pairs(kLambdaT, kLambdaR),
                                      std::vector<Eigen::VectorXd>{spacecraft_state()}, 1.5,
                                      kBlocks, fraction);
}

TubeParameters tube_parameters() {
  TubeParameters t;
  t.model_error_bound = Eigen::VectorXd::Constant(6, 1e-5);
  t.eta = Eigen::VectorXd::Constant(6, 1e-5);
  t.alpha_min = 0.05;
  t.alpha_max = 0.5;
  t.v_max = 0.01;
  return t;
}

VectorLayout phi_layout() {
  return VectorLayout({{"phi_translation_m_s", 3, "m/s"}, {"phi_rotation_rad_s", 3, "rad/s"}});
}

VectorLayout bound_layout() {
  return VectorLayout({{"position_bound_translation_m", 3, "m"}, {"attitude_bound_mrp", 1, "1"}});
}

// The tube state [Phi; P; Gamma; alpha] of a spacecraft: P for the three
// translations, Gamma for the MRP.
Eigen::VectorXd tube_state(const Eigen::VectorXd& phi, const Eigen::Vector3d& bound,
                           double attitude_bound, double alpha) {
  Eigen::VectorXd z(11);
  z << phi, bound, attitude_bound, alpha;
  return z;
}

// A spacecraft's state with its tube state, and a control with the tube's v.
Eigen::VectorXd tube_model_state() {
  Eigen::VectorXd x(23);
  x << spacecraft_state(), 2e-3, 1e-3, 3e-3, 4e-3, 2e-3, 1e-3, 5e-3, 2e-3, 8e-3, 0.03, 0.2;
  return x;
}

Eigen::VectorXd tube_model_control() {
  Eigen::VectorXd u(7);
  u << 0.3, -0.2, 0.1, 0.01, -0.02, 0.03, 0.004;
  return u;
}

TEST(TubeModel, JacobiansMatchCentralDifferences) {
  const ChiefOrbit chief = leo_chief();
  const auto core = spacecraft(chief);
  const TubeModel model(core, tube_bounds(*core, 0.03), tube_parameters(), phi_layout(),
                        bound_layout());
  // The translations are kinematic (r' = v), the MRP is not.
  ASSERT_EQ(model.bounds().kinematic_pairs(), (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(model.state_dim(), 23);
  ASSERT_EQ(model.control_dim(), 7);
  ASSERT_EQ(model.bounds().attitude_bound_index(), 9);
  const Eigen::VectorXd x = tube_model_state(), u = tube_model_control();
  Eigen::MatrixXd A(23, 23), B(23, 7);
  model.jacobians(100.0, x, u, A, B);
  auto f_x = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd d(23);
    model.dynamics(100.0, y, u, d);
    return d;
  };
  auto f_u = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd d(23);
    model.dynamics(100.0, x, v, d);
    return d;
  };
  EXPECT_LE(test::worst_excess(A, test::central_difference(f_x, x), 1e-10, 1e-6), 0.0);
  EXPECT_LE(test::worst_excess(B, test::central_difference(f_u, u), 1e-10, 1e-6), 0.0);
  // Phi' = -alpha Phi + Delta + D + eta, P' = -lambda P + Phi, Gamma' of
  // the attitude bound, alpha' = v; D of a translational pair: 3 % of
  // (|F*| + |dF|) over the mass.
  Eigen::VectorXd xdot(23), D(6), du(6);
  model.dynamics(0.0, x, u, xdot);
  model.bounds().correction(x.segment(12, 11), du);
  const double applied_N = std::sqrt(u.head(3).squaredNorm() + 0.05 * 0.05) + du.head(3).norm();
  EXPECT_NEAR(xdot(12), -0.2 * 2e-3 + 1e-5 + 0.03 * applied_N / 100.0 + 1e-5, 1e-15);
  EXPECT_NEAR(xdot(20), -kLambdaT * 8e-3 + 3e-3, 1e-15);
  // Gamma' closed form: a = |sigma*|, w = |omega*| (smoothed by 1e-3), S = |Phi_att|.
  const double a = std::hypot(spacecraft_state().segment<3>(6).norm(), 1e-3);
  const double w = std::hypot(spacecraft_state().segment<3>(9).norm(), 1e-3);
  const double S = Eigen::Vector3d(4e-3, 2e-3, 1e-3).norm(), G = 0.03, r = a + G;
  EXPECT_NEAR(xdot(21),
              -0.25 * kLambdaR * (1 - r * r) * G + 0.25 * (1 + r * r) * S +
                  0.25 * (2 + 3 * (2 * a + G)) * w * G,
              1e-15);
  EXPECT_DOUBLE_EQ(xdot(22), 0.004);
}

// The structured weighted Hessian (the core's parts, -alpha Phi exact, D and
// Gamma' differenced alone) is the generic differences of the whole weighted
// Jacobian, to roundoff; the RK4 stage sum over it is the differences of the
// step's weighted gradient. The weights reach every row (Phi, P, Gamma,
// alpha included).
TEST(TubeModel, WeightedHessiansMatchDifferencesOfTheWeightedJacobians) {
  const ChiefOrbit chief = leo_chief();
  const auto core = spacecraft(chief);
  const TubeModel model(core, tube_bounds(*core, 0.03), tube_parameters(), phi_layout(),
                        bound_layout());
  const Eigen::VectorXd x = tube_model_state(), u = tube_model_control();
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(23, -1.0, 2.0);
  Eigen::MatrixXd H(30, 30), H_generic(30, 30);
  H.setConstant(42.0);  // must be assigned completely
  model.weighted_hessian(100.0, x, u, a, H);
  model.DynamicsModel::weighted_hessian(100.0, x, u, a, H_generic);
  EXPECT_LE(test::worst_excess(H, H_generic, 1e-8 * test::derivative_scale(H_generic), 0.0), 0.0)
      << "H =\n"
      << H << "\ngeneric =\n"
      << H_generic;
  Rk4Discretization rk4(model);
  rk4.weighted_hessian(100.0, 10.0, x, u, a, H);
  // A step small against the tube states (~1e-3) and their smoothing.
  const Eigen::MatrixXd H_rk4 =
      test::rk4_weighted_hessian_reference(model, 100.0, 10.0, x, u, a, 1e-6);
  EXPECT_LE(test::worst_excess(H, H_rk4, 1e-7 * test::derivative_scale(H_rk4), 1e-6), 0.0)
      << "H =\n"
      << H << "\nFD =\n"
      << H_rk4;
}

// A fixed nominal (state, control, tube) for the controller.
class FixedNominal final : public TubeReference {
 public:
  FixedNominal(Eigen::VectorXd x, Eigen::VectorXd u, Eigen::VectorXd phi, double alpha)
      : x_(std::move(x)), u_(std::move(u)), phi_(std::move(phi)), alpha_(alpha) {}
  double sample(double, VecOut x, VecOut u, VecOut phi) const override {
    x = x_;
    u = u_;
    phi = phi_;
    return alpha_;
  }

 private:
  Eigen::VectorXd x_, u_, phi_;
  double alpha_;
};

TEST(TubeBounds, BoundTheSlidingControllersCorrectionAndTheErrorsInTheLayer) {
  const ChiefOrbit chief = leo_chief();
  const auto model = spacecraft(chief);
  const SlidingPairs pairs = spacecraft_pairs(kLambdaT, kLambdaR);
  const Eigen::VectorXd x_star = spacecraft_state();
  const TubeBounds bounds(*model, pairs, {x_star}, 1.5, kBlocks, 0.0);
  Eigen::VectorXd phi(6);
  phi << 2e-3, 1e-3, 3e-3, 4e-3, 2e-3, 1e-3;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double alpha : {0.05, 0.2, 0.5}) {
    const FixedNominal nominal(x_star, Eigen::VectorXd::Zero(6), phi, alpha);
    const SlidingModeController controller(*model, pairs, nominal);
    // The translations' position bounds P, at and off the layer's steady
    // Phi / lambda; the attitude bound at its steady value at sigma* = 0.
    const Eigen::Vector3d bound(phi(0) / kLambdaT, 0.5 * phi(1) / kLambdaT, 3e-3);
    const double attitude_bound = phi.tail(3).norm() / kLambdaR;
    const Eigen::VectorXd z = tube_state(phi, bound, attitude_bound, alpha);
    Eigen::VectorXd du_bound(6), gamma(18);
    bounds.correction(z, du_bound);
    bounds.deviation(z, Eigen::VectorXd::Zero(6), gamma);
    double worst_ratio = 0.0;
    for (int trial = 0; trial < 2000; ++trial) {
      // A state in the layer, |s_j| <= Phi_j, with |p~_j| <= P_j
      // (translations) or |sigma~| <= Gamma (attitude: per component up to
      // Gamma / sqrt(3)).
      Eigen::VectorXd x = x_star;
      for (int j = 0; j < 6; ++j) {
        const double s = phi(j) * unit(rng);
        const double p_err = (j < 3 ? bound(j) : attitude_bound / std::sqrt(3.0)) * unit(rng);
        x(pairs.position[j]) += p_err;
        x(pairs.velocity[j]) += s - pairs.lambda(j) * p_err;
      }
      const Eigen::VectorXd err = (x - x_star).cwiseAbs();
      ASSERT_LE(((err - gamma.head(12)).array()).maxCoeff(), 1e-15);
      Eigen::VectorXd u(6);
      controller.control(0.0, x, u);
      worst_ratio = std::max(worst_ratio, u.cwiseAbs().cwiseQuotient(du_bound).maxCoeff());
    }
    EXPECT_LE(worst_ratio, 1.0) << "alpha " << alpha;
    // Not vacuous: the bound is within a factor of a few of what is reached.
    EXPECT_GT(worst_ratio, 0.25) << "alpha " << alpha;
  }
}

// At high body rates and a large MRP the gyroscopic coupling and the MRP
// rate matrix (|B(sigma)| / 4 doubles from sigma = 0 to |sigma| = 1) exceed
// what the initial state's Jacobian shows: the reference set of
// spacecraft_reference_states covers them, the initial state alone does not.
TEST(TubeBounds, TheReferenceSetCoversFastSlewsTheInitialStateDoesNot) {
  const ChiefOrbit chief = leo_chief();
  const auto model = spacecraft(chief);
  const SlidingPairs pairs = spacecraft_pairs(kLambdaT, kLambdaR);
  Eigen::VectorXd x0 = spacecraft_state();
  x0.segment<6>(6).setZero();  // at rest, sigma = 0
  Eigen::VectorXd x_star = x0;
  x_star.segment<3>(6) << 0.5, 0.3, -0.4;
  x_star.segment<3>(9) << 0.12, -0.06, 0.09;
  const TubeBounds covered(*model, pairs, spacecraft_reference_states(x0, 0.2, 2.0), 1.0, kBlocks,
                           0.0);
  const TubeBounds at_rest(*model, pairs, {x0}, 1.5, kBlocks, 0.0);
  Eigen::VectorXd phi = Eigen::VectorXd::Constant(6, 2e-3);
  const double alpha = 0.05;
  const FixedNominal nominal(x_star, Eigen::VectorXd::Zero(6), phi, alpha);
  const SlidingModeController controller(*model, pairs, nominal);
  Eigen::VectorXd du_covered(6), du_at_rest(6);
  const Eigen::VectorXd z =
      tube_state(phi, phi.head(3) / kLambdaT, phi.tail(3).norm() / kLambdaR, alpha);
  covered.correction(z, du_covered);
  at_rest.correction(z, du_at_rest);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_covered = 0.0, worst_at_rest = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::VectorXd x = x_star;
    for (int j = 0; j < 6; ++j) {
      const double s = phi(j) * (trial % 2 ? unit(rng) : (unit(rng) > 0 ? 1.0 : -1.0));
      const double p_err =
          (j < 3 ? phi(j) / pairs.lambda(j) : phi.tail(3).norm() / kLambdaR / std::sqrt(3.0)) *
          unit(rng);
      x(pairs.position[j]) += p_err;
      x(pairs.velocity[j]) += s - pairs.lambda(j) * p_err;
    }
    Eigen::VectorXd u(6);
    controller.control(0.0, x, u);
    worst_covered = std::max(worst_covered, u.cwiseAbs().cwiseQuotient(du_covered).maxCoeff());
    worst_at_rest = std::max(worst_at_rest, u.cwiseAbs().cwiseQuotient(du_at_rest).maxCoeff());
  }
  EXPECT_LE(worst_covered, 1.0);
  EXPECT_GT(worst_at_rest, 1.0);
}

// The region the correction bound claims (docs/method.md; wolf.coupling_margin
// 1.5 over spacecraft_reference_states): nominal attitudes |sigma*| <= 2 and
// body rates |omega*| <= rate_bound, sampled uniformly in both balls, with
// errors anywhere in the layer and within the position and attitude bounds.
// With the shipped sliding slope (0.1 1/s) and a faster one. Each block is
// checked on its own: the translation's ratios (about 0.7) would hide an
// attitude bound too small (about 0.2 of it reached here; the reference set
// of the initial state alone reaches more than 1).
TEST(TubeBounds, TheCorrectionBoundHoldsOverTheWholePlannedAttitudeAndRateRegion) {
  const ChiefOrbit chief = leo_chief();
  const auto model = spacecraft(chief);
  constexpr double kRateBound = 0.2, kSigmaBound = 2.0, kMargin = 1.5;
  Eigen::VectorXd x0 = spacecraft_state();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto in_ball = [&](double radius) {
    Eigen::Vector3d v;
    do v = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    while (v.norm() > 1.0);
    return Eigen::Vector3d(radius * v);
  };
  for (const double lambda : {0.1, 0.5}) {
    const SlidingPairs pairs = spacecraft_pairs(lambda, lambda);
    const TubeBounds bounds(*model, pairs, spacecraft_reference_states(x0, kRateBound, kSigmaBound),
                            kMargin, kBlocks, 0.0);
    const Eigen::VectorXd phi = Eigen::VectorXd::Constant(6, 1e-3);
    const double alpha = 0.1, attitude_bound = phi.tail(3).norm() / lambda;
    const Eigen::VectorXd z = tube_state(phi, phi.head(3) / lambda, attitude_bound, alpha);
    Eigen::VectorXd du_bound(6);
    bounds.correction(z, du_bound);
    Eigen::Vector2d worst = Eigen::Vector2d::Zero();  // translation, attitude
    for (int nominal_draw = 0; nominal_draw < 400; ++nominal_draw) {
      Eigen::VectorXd x_star = x0;
      x_star.segment<3>(6) = in_ball(kSigmaBound);
      x_star.segment<3>(9) = in_ball(kRateBound);
      const FixedNominal nominal(x_star, Eigen::VectorXd::Zero(6), phi, alpha);
      const SlidingModeController controller(*model, pairs, nominal);
      for (int trial = 0; trial < 50; ++trial) {
        Eigen::VectorXd x = x_star;
        for (int j = 0; j < 3; ++j) {
          const double p_err = phi(j) / lambda * unit(rng);
          x(pairs.position[j]) += p_err;
          x(pairs.velocity[j]) += phi(j) * unit(rng) - lambda * p_err;
        }
        const Eigen::Vector3d sigma_err = in_ball(attitude_bound);
        for (int j = 3; j < 6; ++j) {
          x(pairs.position[j]) += sigma_err(j - 3);
          x(pairs.velocity[j]) += phi(j) * unit(rng) - lambda * sigma_err(j - 3);
        }
        Eigen::VectorXd u(6);
        controller.control(0.0, x, u);
        const Eigen::VectorXd ratio = u.cwiseAbs().cwiseQuotient(du_bound);
        worst = worst.cwiseMax(Eigen::Vector2d(ratio.head(3).maxCoeff(), ratio.tail(3).maxCoeff()));
      }
    }
    EXPECT_LE(worst.maxCoeff(), 1.0) << "lambda " << lambda << ": " << worst.transpose();
    // Not vacuous in either block.
    EXPECT_GT(worst(0), 0.25) << "lambda " << lambda;
    EXPECT_GT(worst(1), 0.1) << "lambda " << lambda;
  }
}

// The bounds' per-call storage holds TubeBounds::kMaxPairs sliding pairs: a
// chain of double integrators with that many is bounded (its correction
// grows with the layer), one more is refused by name.
TEST(TubeBounds, AnAgentWithMorePairsThanTheStorageHoldsIsRefused) {
  auto integrators = [](int pairs) {
    const int n = 2 * pairs;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, pairs);
    A.topRightCorner(pairs, pairs).setIdentity();
    B.bottomRows(pairs).setIdentity();
    SlidingPairs p;
    for (int j = 0; j < pairs; ++j) {
      p.position.push_back(j);
      p.velocity.push_back(pairs + j);
    }
    p.lambda = Eigen::VectorXd::Ones(pairs);
    const LinearModel model(A, B);
    return TubeBounds(model, p, {Eigen::VectorXd::Zero(n)}, 1.0, {{0, pairs, 1.0}}, 0.03);
  };
  const int most = TubeBounds::kMaxPairs;
  const TubeBounds largest = integrators(most);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(largest.tube_dim());
  z.head(most).setConstant(0.1);
  z(largest.tube_dim() - 1) = 0.5;  // alpha
  Eigen::VectorXd du(most), D(most);
  largest.correction(z, du);
  largest.disturbance(z, Eigen::VectorXd::Constant(most, 0.01), D);
  EXPECT_TRUE((du.array() > 0.0).all());
  EXPECT_TRUE((D.array() > 0.0).all());
  try {
    integrators(most + 1);
    ADD_FAILURE() << "a tube with " << most + 1 << " pairs was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at most " + std::to_string(most)), std::string::npos)
        << e.what();
  }
}

TEST(TubeBounds, DerivativesMatchCentralDifferences) {
  const ChiefOrbit chief = leo_chief();
  const auto model = spacecraft(chief);
  const auto bounds = tube_bounds(*model, 0.03);
  Eigen::VectorXd z(17);  // [Phi; P; Gamma; alpha; u*]
  z << 2e-3, 1e-3, 3e-3, 4e-3, 2e-3, 1e-3, 5e-3, 2e-3, 8e-3, 0.03, 0.2, 0.3, -0.2, 0.1, 0.01, -0.02,
      0.03;
  auto gamma_of = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd g(18);
    bounds->deviation(y.head(11), y.tail(6), g);
    return g;
  };
  auto D_of = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd D(6);
    bounds->disturbance(y.head(11), y.tail(6), D);
    return D;
  };
  Eigen::MatrixXd J(18, 17), JD(6, 17);
  bounds->deviation_jacobian(z.head(11), z.tail(6), J);
  bounds->disturbance_jacobian(z.head(11), z.tail(6), JD);
  EXPECT_LE(test::worst_excess(J, test::central_difference(gamma_of, z), 1e-9, 1e-6), 0.0);
  EXPECT_LE(test::worst_excess(JD, test::central_difference(D_of, z), 1e-11, 1e-6), 0.0);
}

// Two tube spacecraft and the keep-out between them, on the joint stage vector.
struct TwoPlayers {
  ChiefOrbit chief = leo_chief();
  std::vector<Player> players;
  JointLayout layout;
  std::vector<PlayerTube> tubes;
  TwoPlayers() {
    const auto core = spacecraft(chief);
    const auto bounds = tube_bounds(*core, 0.03);
    for (int i = 0; i < 2; ++i) {
      Player p;
      p.model = std::make_shared<TubeModel>(core, bounds, tube_parameters(), phi_layout(),
                                            bound_layout());
      players.push_back(p);
    }
    layout = JointLayout(players);
    for (int i = 0; i < 2; ++i)
      tubes.push_back({layout.x_offset(i), layout.w_u_offset(i), layout.x_offset(i) + 12, bounds});
  }
  Eigen::VectorXd stage(const Eigen::Vector3d& r_a, const Eigen::Vector3d& r_b) const {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(layout.nw());
    for (int i = 0; i < 2; ++i) {
      const int x = layout.x_offset(i);
      w.segment(x, 12) = spacecraft_state();
      w.segment<3>(x) = i == 0 ? r_a : r_b;
      w.segment(x + 12, 6) << 2e-3, 1e-3, 3e-3, 4e-3, 2e-3, 1e-3;
      w.segment(x + 18, 3) << 2e-2, 1e-2, 3e-2;
      w(x + 21) = 0.02;
      w(x + 22) = 0.1 + 0.05 * i;
      w.segment(layout.w_u_offset(i), 7) << 0.3, -0.2, 0.1, 0.01, -0.02, 0.03, 0.0;
    }
    return w;
  }
};

TEST(RobustConstraints, JacobiansMatchCentralDifferences) {
  const TwoPlayers g;
  const auto keep_out = std::make_shared<KeepOutConstraint>(g.layout, 0, 0, 1, 0, 3, 5.0);
  const Eigen::VectorXd h = Eigen::VectorXd::Constant(g.layout.nw(), keep_out_hessian_bound(2.5));
  const TightenedConstraint tightened(keep_out, g.tubes, h),
      smoothed(keep_out, g.tubes, h, /*gradient_smoothing=*/0.5);
  const AncillaryAuthority authority(g.tubes[0], {{0, 3, 1.0}, {3, 3, 0.1}}, 0.03);
  const Eigen::VectorXd w = g.stage({10.0, 3.0, -2.0}, {4.0, -1.0, 1.0});
  for (const ConstraintFunction* c :
       std::initializer_list<const ConstraintFunction*>{&tightened, &smoothed, &authority}) {
    Eigen::MatrixXd J(c->dim(), w.size());
    c->jacobian(0.0, w, J);
    auto value = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd v(c->dim());
      c->value(0.0, y, v);
      return v;
    };
    EXPECT_LE(test::worst_excess(J, test::central_difference(value, w), 1e-7, 1e-5), 0.0)
        << J << "\n\n"
        << test::central_difference(value, w);
    // Both at once are the two apart.
    Eigen::VectorXd v_both(c->dim());
    Eigen::MatrixXd J_both(c->dim(), w.size());
    c->value_and_jacobian(0.0, w, v_both, J_both);
    EXPECT_EQ(v_both, value(w));
    EXPECT_EQ(J_both, J);
  }
}

TEST(RobustConstraints, TightenedKeepOutHoldsForEverySampledDeviation) {
  const TwoPlayers g;
  constexpr double kRadius = 5.0;
  const auto keep_out = std::make_shared<KeepOutConstraint>(g.layout, 0, 0, 1, 0, 3, kRadius);
  const double H_max = keep_out_hessian_bound(kRadius / 2.0);
  const TightenedConstraint tightened(keep_out, g.tubes,
                                      Eigen::VectorXd::Constant(g.layout.nw(), H_max));
  // Place b on the tightened boundary along a direction off the axes.
  const Eigen::Vector3d r_a(10.0, 3.0, -2.0), dir = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  auto tight_at = [&](double d) {
    Eigen::VectorXd c(1);
    tightened.value(0.0, g.stage(r_a, r_a + d * dir), c);
    return c(0);
  };
  double lo = kRadius, hi = 2.0 * kRadius;
  for (int i = 0; i < 60; ++i) (tight_at(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
  const Eigen::VectorXd w = g.stage(r_a, r_a + hi * dir);
  Eigen::VectorXd gamma;
  tightened.deviation(w, gamma, nullptr);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = -1e9;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::VectorXd dw(w.size());
    for (Eigen::Index j = 0; j < dw.size(); ++j)
      dw(j) = gamma(j) * (trial % 2 ? unit(rng) : (unit(rng) > 0 ? 1.0 : -1.0));
    Eigen::VectorXd c(1);
    keep_out->value(0.0, w + dw, c);
    worst = std::max(worst, c(0));
  }
  EXPECT_LE(worst, 0.0);
  // The keep-out is concave (c = r - |d|), so its linear term is exact up to
  // curvature: the gradient's corner reaches the boundary less the Hessian
  // term (H_max / 2) |gamma|^2, which sums over every component of psi
  // (states and controls of both players) as the theorem does.
  const double hessian_term = 0.5 * H_max * gamma.squaredNorm();
  EXPECT_NEAR(worst, -hessian_term, 1e-2) << "Hessian term " << hessian_term;
}

// c(w) = a w_i^2 + w_j - b: all its curvature in component i (the first
// player's x-velocity), none in j (its thrust).
class CurvedInOneComponent final : public ConstraintFunction {
 public:
  CurvedInOneComponent(int i, int j, double a, double b) : i_(i), j_(j), a_(a), b_(b) {}
  int dim() const override { return 1; }
  void value(double, const VecRef& w, VecOut c) const override {
    c(0) = a_ * w(i_) * w(i_) + w(j_) - b_;
  }
  void jacobian(double, const VecRef& w, MatOut J) const override {
    J.setZero();
    J(0, i_) = 2.0 * a_ * w(i_);
    J(0, j_) = 1.0;
  }

 private:
  int i_, j_;
  double a_, b_;
};

// The diagonal form of the theorem: h_i = 2a on the curved component and 0
// elsewhere guarantees robustness; half of it does not. With the gradient's
// magnitude smoothed (kappa = 1, the largest allowed) the smoothing adds
// kappa h_i gamma_i^2 where the gradient vanishes: 2a / 2 still covers the
// curvature, a third of 2a (1.5 h_i gamma_i^2 < a gamma_i^2) does not.
TEST(RobustConstraints, DiagonalHessianBoundGuaranteesRobustnessAndTooSmallFails) {
  const TwoPlayers g;
  const int i = g.layout.x_offset(0) + 3, j = g.layout.w_u_offset(0);
  constexpr double kA = 50.0;
  auto worst_sampled = [&](double h_i, double kappa = 0.0) {
    Eigen::VectorXd h = Eigen::VectorXd::Zero(g.layout.nw());
    h(i) = h_i;
    Eigen::VectorXd w = g.stage({10.0, 3.0, -2.0}, {4.0, -1.0, 1.0});
    w(i) = 0.0;  // the linear term vanishes: only the Hessian term covers v~
    // b puts the nominal on the tightened boundary.
    Eigen::VectorXd c(1);
    TightenedConstraint(std::make_shared<CurvedInOneComponent>(i, j, kA, 0.0), g.tubes, h, kappa)
        .value(0.0, w, c);
    const auto inner = std::make_shared<CurvedInOneComponent>(i, j, kA, c(0));
    Eigen::VectorXd gamma;
    TightenedConstraint(inner, g.tubes, h, kappa).deviation(w, gamma, nullptr);
    double worst = -1e9;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int trial = 0; trial < 4000; ++trial) {
      Eigen::VectorXd dw(w.size());
      for (Eigen::Index k = 0; k < dw.size(); ++k) dw(k) = gamma(k) * unit(rng);
      dw(i) = gamma(i) * (trial % 2 ? 1.0 : -1.0);
      if (trial % 4 < 2) dw(j) = gamma(j);  // the linear term's worst corner
      Eigen::VectorXd v(1);
      inner->value(0.0, w + dw, v);
      worst = std::max(worst, v(0));
    }
    return worst;
  };
  EXPECT_LE(worst_sampled(2.0 * kA), 1e-12);
  EXPECT_GT(worst_sampled(kA), 0.0);
  EXPECT_LE(worst_sampled(kA, 1.0), 1e-12);
  EXPECT_GT(worst_sampled(2.0 * kA / 3.0 * 0.99, 1.0), 0.0);
}

}  // namespace
}  // namespace wolf
