// Model error of the truth plant: the mass and inertia scale errors drawn
// within their bounds and reproducibly from the seed, and the control
// effectiveness they become equal to flying the truth with the scaled mass
// and inertia (an independent model built from the scaled parameters).
#include <gtest/gtest.h>

#include <cmath>

#include "wolf/dynamics/chief_orbit.hpp"
#include "wolf/dynamics/spacecraft_model.hpp"
#include "wolf/sim/model_error.hpp"
#include "wolf/sim/truth_simulator.hpp"

namespace wolf {
namespace {

TEST(ModelError, DrawsAreWithinTheBoundsReproducibleAndDifferPerAgentAndSeed) {
  const ModelErrorSettings s{0.05, 0.1, ModelErrorSettings::Process::kRandom};
  double largest_mass = 0.0, largest_inertia = 0.0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const ModelErrorDraw e = draw_model_error(s, seed, 0);
    EXPECT_LE(std::abs(e.mass_error), 0.05);
    EXPECT_LE(std::abs(e.inertia_error), 0.1);
    largest_mass = std::max(largest_mass, std::abs(e.mass_error));
    largest_inertia = std::max(largest_inertia, std::abs(e.inertia_error));
    const ModelErrorDraw again = draw_model_error(s, seed, 0);
    EXPECT_EQ(e.mass_error, again.mass_error);
    EXPECT_EQ(e.inertia_error, again.inertia_error);
    EXPECT_NE(e.mass_error, draw_model_error(s, seed, 1).mass_error);
  }
  // The draws fill the interval (200 uniform draws reach 95 % of it).
  EXPECT_GT(largest_mass, 0.95 * 0.05);
  EXPECT_GT(largest_inertia, 0.95 * 0.1);
  EXPECT_NE(draw_model_error(s, 1, 0).mass_error, draw_model_error(s, 2, 0).mass_error);
}

TEST(ModelError, WorstCaseIsTheLightestTruthAndBoundsTheEffectivenessError) {
  const ModelErrorSettings s{0.02, 0.04, ModelErrorSettings::Process::kWorstCase};
  const ModelErrorDraw e = draw_model_error(s, 7, 3);
  EXPECT_EQ(e.mass_error, -0.02);
  EXPECT_EQ(e.inertia_error, -0.04);
  const Eigen::VectorXd scale = control_effectiveness(spacecraft_control_layout(), e);
  for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(scale(j), 1.0 / 0.98);  // thrust
  for (int j = 3; j < 6; ++j) EXPECT_DOUBLE_EQ(scale(j), 1.0 / 0.96);  // torque
  EXPECT_DOUBLE_EQ(effectiveness_error_bound(s), 0.04 / 0.96);
  EXPECT_NEAR((scale.array() - 1.0).abs().maxCoeff(), effectiveness_error_bound(s), 1e-15);
  EXPECT_THROW(draw_model_error({1.0, 0.0, ModelErrorSettings::Process::kRandom}, 0, 0),
               std::invalid_argument);
}

// Thrust and torque both on, a tumbling start: the scaled-effectiveness truth
// of the nominal spacecraft equals the nominal input flown on a spacecraft
// built with mass (1 + e_m) m and inertia (1 + e_J) J.
TEST(ModelError, EffectivenessScaleEqualsFlyingTheScaledMassAndInertia) {
  KeplerElements el;
  el.semi_major_axis_m = 6878137.0;
  const ChiefOrbit chief(el);
  SpacecraftParameters nominal;
  nominal.mass_kg = 100.0;
  nominal.inertia_kg_m2 << 10.0, 0.5, 0.0, 0.5, 12.0, -0.3, 0.0, -0.3, 8.0;
  const ModelErrorDraw e{0.04, -0.03};
  SpacecraftParameters truth = nominal;
  truth.mass_kg *= 1.0 + e.mass_error;
  truth.inertia_kg_m2 *= 1.0 + e.inertia_error;
  const auto nominal_model = make_spacecraft_model(chief, nominal);
  const auto truth_model = make_spacecraft_model(chief, truth);

  Eigen::VectorXd u(6);
  u << 0.3, -0.2, 0.1, 0.02, -0.01, 0.03;
  const PiecewiseConstantControl law(6, {{0.0, 200.0, u}});
  Eigen::VectorXd x0(12);
  x0 << 5.0, -3.0, 1.0, 0.01, 0.0, -0.02, 0.1, -0.2, 0.05, 0.02, -0.03, 0.04;
  IntegratorSettings settings;
  settings.rtol = 1e-11;
  settings.atol = 1e-12;
  TruthAgent scaled{nominal_model.get(), &law, nullptr, x0, {}};
  scaled.input_scale = control_effectiveness(spacecraft_control_layout(), e);
  const TruthResult a = simulate_truth({scaled}, 0.0, 200.0, 50.0, settings);
  const TruthResult b =
      simulate_truth({{truth_model.get(), &law, nullptr, x0, {}}}, 0.0, 200.0, 50.0, settings);
  const TruthResult unscaled =
      simulate_truth({{nominal_model.get(), &law, nullptr, x0, {}}}, 0.0, 200.0, 50.0, settings);
  const Eigen::VectorXd xa = a.agents[0].x.bottomRows(1).transpose();
  const Eigen::VectorXd xb = b.agents[0].x.bottomRows(1).transpose();
  const Eigen::VectorXd xn = unscaled.agents[0].x.bottomRows(1).transpose();
  EXPECT_LT((xa - xb).cwiseAbs().maxCoeff(), 1e-7) << (xa - xb).transpose();
  // The error is not negligible: the planning model misses it by far more.
  EXPECT_GT((xn - xb).head(3).norm(), 1.0);
  EXPECT_GT((xn - xb).segment(9, 3).norm(), 5e-3);
}

}  // namespace
}  // namespace wolf
