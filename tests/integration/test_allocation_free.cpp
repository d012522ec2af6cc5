// What WOLF computes in every SCP iteration allocates no memory once its
// workspaces exist (Ipopt's own work aside): the linearisation of the convex
// subproblem, the callbacks Ipopt makes into it, and the merit's nonlinear
// evaluations, on the WOLF planning games of both shipped space games (tubes,
// tightened rows, automatic derivatives, accumulators, integral budgets).
//
// The count comes from this executable's malloc, which takes the place of
// the C library's for the whole process (operator new and Eigen allocate
// through it); not built with sanitizers, which replace malloc themselves.
#include <gtest/gtest.h>

#include <cstddef>
#include <functional>

#include "wolf/falcon/convex_subproblem.hpp"
#include "wolf/falcon/falcon_config.hpp"
#include "wolf/runner/game_run.hpp"
#include "wolf/scenario/scenario.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
bool counting = false;
long allocations = 0;
void* counted(void* p) {
  if (counting) ++allocations;
  return p;
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  return counted(__libc_malloc(size));
}
void* calloc(std::size_t count, std::size_t size) {
  return counted(__libc_calloc(count, size));
}
void* realloc(void* p, std::size_t size) {
  return counted(__libc_realloc(p, size));
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  return counted(__libc_memalign(alignment, size));
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  *p = counted(__libc_memalign(alignment, size));
  return *p ? 0 : 12;  // ENOMEM
}
}

namespace wolf {
namespace {

long allocations_of(const std::function<void()>& work) {
  allocations = 0;
  counting = true;
  work();
  counting = false;
  return allocations;
}

TEST(AllocationFree, TheCountSeesEigenAndTheStandardLibrary) {
  EXPECT_GT(allocations_of([] { Eigen::VectorXd v(100); }), 0);
  EXPECT_GT(allocations_of([] { std::vector<int> v(100); }), 0);
}

class AllocationFreeOn : public ::testing::TestWithParam<std::string> {};

TEST_P(AllocationFreeOn, AnScpIterationOfTheWolfStepGame) {
  const std::string source = WOLF_SOURCE_DIR;
  // One receding-horizon step's look-ahead (30 s, the shipped config's).
  const std::vector<Override> overrides{parse_override("duration_s=30", 1)};
  const ScenarioSpec scenario =
      load_scenario(source + "/scenarios/" + GetParam() + ".yaml", overrides);
  const ConfigSpec config = load_config(source + "/configs/space_games.yaml", overrides);
  TubeGame tubes;
  const PreparedGame planning = prepare_game(scenario, &config, &tubes);
  const Game& game = planning.game;
  const FalconSettings settings = falcon_settings(config.falcon);

  GameEvaluator evaluator(game);
  ConvexSubproblem sub(evaluator);
  sub.set_row_curvature(settings.row_curvature);
  sub.set_dynamics_curvature(settings.dynamics_curvature);
  PenaltyState penalty;
  for (int i = 0; i < game.layout.players(); ++i)
    penalty.lambda.push_back(Eigen::MatrixXd::Constant(game.layout.n(i), game.intervals, 0.1));
  penalty.mu = Eigen::VectorXd::Constant(evaluator.inequality_rows(), 0.1);
  penalty.weight = 1e5;
  sub.set_penalty(penalty);
  sub.set_trust_radius(1.0);

  const GameTrajectory reference = zero_control_rollout(game);
  GameTrajectory candidate = reference;
  for (Eigen::MatrixXd& U : candidate.U) U.setConstant(1e-3);
  const int n = sub.variable_count(), m = sub.constraint_count();
  Eigen::VectorXd z(n), grad(n), g(m), lambda = Eigen::VectorXd::Constant(m, 0.1);
  std::vector<double> jacobian(sub.jacobian_pattern().size()),
      hessian(sub.hessian_pattern().size());
  std::vector<Eigen::MatrixXd> defects;
  Eigen::VectorXd h;
  const std::vector<std::pair<const char*, std::function<void()>>> steps{
      {"linearize", [&] { ASSERT_TRUE(sub.linearize(reference)); }},
      {"initial_point", [&] { sub.initial_point(z); }},
      {"objective", [&] { sub.objective(z); }},
      {"gradient", [&] { sub.gradient(z, grad); }},
      {"constraints", [&] { sub.constraints(z, g); }},
      {"jacobian_values", [&] { sub.jacobian_values(z, jacobian.data()); }},
      {"hessian_values", [&] { sub.hessian_values(z, 1.0, lambda, hessian.data()); }},
      {"unilateral_cost",
       [&] {
         for (int i = 0; i < game.layout.players(); ++i)
           evaluator.unilateral_cost(i, candidate, reference);
       }},
      {"residuals", [&] { evaluator.residuals(candidate, defects, h); }},
      {"unilateral_private_rows",
       [&] { evaluator.unilateral_private_rows(candidate, reference, h); }},
  };
  for (const auto& [name, work] : steps) work();  // the workspaces grow here
  for (const auto& [name, work] : steps) EXPECT_EQ(allocations_of(work), 0) << name;
}

INSTANTIATE_TEST_SUITE_P(ShippedGames, AllocationFreeOn,
                         ::testing::Values("jamming", "sun_blocking"));

}  // namespace
}  // namespace wolf
