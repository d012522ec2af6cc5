// The attitude error bound Gamma (tube_model.hpp) over the whole attitude
// range WOLF plans, |sigma*| from 0 to the planning bound 2: the full
// nonlinear spacecraft flies the sliding-mode controller against its
// nominal (at rest or spinning) under a torque disturbance at the tube's
// bound, redrawn every 10 s (random directions, or every component at the
// bound), from zero error as every plan starts. |sigma - sigma*|_2 stays
// under Gamma (worst 0.92, at sigma* = 0 under the worst case) and each rate
// error under Phi_j + lambda Gamma; the paper's Phi / alpha is exceeded from
// |sigma*| = 1.2 at 30 s (up to 7 at 2) and from 0.9 at 60 s.
#include <gtest/gtest.h>

#include <cmath>

#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/sim/sampled_disturbance.hpp"
#include "wolf/sim/truth_simulator.hpp"
#include "wolf/tube/plan_reference.hpp"
#include "wolf/tube/sliding_mode.hpp"

namespace wolf {
namespace {

constexpr double kLambda = 0.1, kAlpha = 0.1;  // the space games' settings
constexpr double kDelta_rad_s2 = 2e-5;         // torque disturbance bound per axis (J^-1 d)
const Eigen::Vector3d kInertia(10.0, 12.0, 8.0);

ChiefOrbit leo() {
  KeplerElements e;
  e.semi_major_axis_m = 6878137.0;
  return ChiefOrbit(e);
}

// Torque disturbance with |(J^-1 d)_j| <= Delta per body axis, drawn per
// 10 s interval: random in the box, or on its corners (worst case).
class TorqueDisturbance final : public Disturbance {
 public:
  TorqueDisturbance(bool worst_case, std::uint64_t seed) {
    SplitMix64 rng(seed);
    for (int j = 0; j < kIntervals; ++j) {
      Eigen::Vector3d a;
      for (int c = 0; c < 3; ++c) {
        const double x = 2.0 * rng.uniform() - 1.0;
        a(c) = worst_case ? (x < 0.0 ? -1.0 : 1.0) : x;
      }
      torques_.push_back(kDelta_rad_s2 * kInertia.cwiseProduct(a));
    }
  }
  void disturbance(double t, const VecRef&, VecOut d) const override {
    d.setZero();
    const int j = std::min(static_cast<int>(t / kInterval_s), kIntervals - 1);
    d.tail(3) = torques_[static_cast<std::size_t>(j)];
  }
  std::vector<double> breakpoints() const override {
    std::vector<double> b;
    for (int j = 1; j < kIntervals; ++j) b.push_back(j * kInterval_s);
    return b;
  }

 private:
  static constexpr double kInterval_s = 10.0;
  static constexpr int kIntervals = 100;
  std::vector<Eigen::Vector3d> torques_;
};

struct Worst {
  double gamma_ratio = 0.0;  // max |sigma~|_2 / Gamma
  double rate_excess = 0.0;  // max |omega~_j| - (Phi_j + lambda Gamma)
  double paper_ratio = 0.0;  // max |sigma~_j| / (Phi_j / alpha)
};

// One plan of `horizon_s` around a nominal at sigma0 spinning at omega0
// (torque free), flown from the nominal's initial state.
Worst fly(const Eigen::Vector3d& sigma0, const Eigen::Vector3d& omega0, double horizon_s,
          bool worst_case, std::uint64_t seed) {
  const ChiefOrbit chief = leo();
  SpacecraftParameters sp;
  sp.mass_kg = 100.0;
  sp.inertia_kg_m2 = kInertia.asDiagonal();
  const std::shared_ptr<const DynamicsModel> core = make_spacecraft_model(chief, sp);
  const SlidingPairs pairs = spacecraft_pairs(kLambda, kLambda);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(12);
  x0.segment<3>(6) = sigma0;
  x0.segment<3>(9) = omega0;
  const std::vector<NormBound> blocks = {{0, 3, 1.0}, {3, 3, 0.1}};
  auto bounds = std::make_shared<const TubeBounds>(
      *core, pairs, spacecraft_reference_states(x0, 0.05, 2.0), 1.5, blocks, 0.0);
  TubeParameters params;
  params.model_error_bound.resize(6);
  params.model_error_bound << Eigen::Vector3d::Constant(1e-6),
      Eigen::Vector3d::Constant(kDelta_rad_s2);
  params.eta = Eigen::VectorXd::Constant(6, 1e-7);
  params.alpha_min = 0.01;
  params.alpha_max = kAlpha;
  params.v_max = 1e-3;
  const TubeModel model(
      core, bounds, params,
      VectorLayout({{"phi_translation_m_s", 3, "m/s"}, {"phi_rotation_rad_s", 3, "rad/s"}}),
      VectorLayout({{"position_bound_translation_m", 3, "m"}, {"attitude_bound_mrp", 1, "1"}}));
  const double dt = 1.0;
  const int K = static_cast<int>(horizon_s / dt);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(model.state_dim(), K + 1);
  X.col(0).head(12) = x0;
  X.col(0).segment(12, 6).setConstant(1e-5);  // a fresh layer
  X(model.alpha_offset(), 0) = kAlpha;
  const Eigen::MatrixXd U = Eigen::MatrixXd::Zero(model.control_dim(), K);  // torque free
  const PlanTubeReference reference(model, X, U, 0.0, dt);
  const SlidingModeController controller(*core, pairs, reference);
  const TorqueDisturbance disturbance(worst_case, seed);
  IntegratorSettings settings;
  settings.rtol = settings.atol = 1e-11;
  const TruthResult r =
      simulate_truth({{core.get(), &controller, &disturbance, x0}}, 0.0, horizon_s, 0.25, settings);
  EXPECT_EQ(r.status, SimStatus::kSuccess) << r.message;
  Worst worst;
  Eigen::VectorXd x_star(12), u_star(6), phi(6);
  for (Eigen::Index k = 1; k < r.t_s.size(); ++k) {
    const double t = r.t_s(k);
    const double alpha = reference.sample(t, x_star, u_star, phi);
    const double gamma = reference.tube_state(t)(bounds->attitude_bound_index());
    const Eigen::VectorXd x = r.agents[0].x.row(k).transpose();
    Eigen::Vector3d sigma = x.segment<3>(6);
    const Eigen::Vector3d sigma_star = x_star.segment<3>(6);
    const Eigen::Vector3d shadow = -sigma / sigma.squaredNorm();
    if ((shadow - sigma_star).norm() < (sigma - sigma_star).norm()) sigma = shadow;
    const Eigen::Vector3d e = sigma - sigma_star;
    const Eigen::Vector3d w_err = x.segment<3>(9) - x_star.segment<3>(9);
    worst.gamma_ratio = std::max(worst.gamma_ratio, e.norm() / gamma);
    for (int c = 0; c < 3; ++c) {
      worst.rate_excess =
          std::max(worst.rate_excess, std::abs(w_err(c)) - (phi(3 + c) + kLambda * gamma));
      worst.paper_ratio = std::max(worst.paper_ratio, std::abs(e(c)) / (phi(3 + c) / alpha));
    }
  }
  return worst;
}

TEST(AttitudeBound, HoldsOverThePlannedAttitudeRangeWhereThePapersBoundFails) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  double worst_paper_near_one = 0.0;
  for (const double magnitude : {0.0, 0.4, 0.7, 0.9, 1.0, 1.2, 1.6, 2.0}) {
    for (const bool worst_case : {false, true}) {
      for (const Eigen::Vector3d& omega :
           {Eigen::Vector3d::Zero().eval(), Eigen::Vector3d(0.0, 0.0, 0.01).eval()}) {
        // Two look-aheads: the games' 30 s and 60 s. (At |sigma*| = 2 the
        // bound's rate grows with Gamma^3 and escapes to infinity near 70 s:
        // a longer plan there has no guarantee, and its tightening no
        // solution.)
        for (const double horizon_s : {30.0, 60.0}) {
          // A nominal spinning from the planning bound would leave it.
          if (omega.norm() > 0.0 && magnitude >= 2.0) continue;
          SCOPED_TRACE(::testing::Message()
                       << "|sigma*| " << magnitude << ", worst case " << worst_case << ", spin "
                       << omega.z() << ", horizon " << horizon_s);
          const Worst w = fly(magnitude * axis, omega, horizon_s, worst_case, 11);
          EXPECT_LE(w.gamma_ratio, 1.0);
          EXPECT_LE(w.rate_excess, 1e-12);
          if (magnitude >= 0.9)
            worst_paper_near_one = std::max(worst_paper_near_one, w.paper_ratio);
        }
      }
    }
  }
  EXPECT_GT(worst_paper_near_one, 1.0) << "the paper's Phi / alpha should fail near |sigma| = 1";
}

}  // namespace
}  // namespace wolf
