// The frictional active set method (semismooth Newton on Alart-Curnier's functions):
// its answers against an independent solve (enumeration of the four states per contact,
// Lemke's pivoting), on redundant contacts, on the fc2d problems, and inside
// ContactSolver's automatic choice.
#include <softgrain/contact/contact_solver.h>
#include <softgrain/contact/friction_contact_problem.h>
#include <softgrain/contact/frictional_active_set_solver.h>
#include <softgrain/contact/nlgs_solver.h>

#include "contact_test_problems.h"

#include <gtest/gtest.h>

#include <array>
#include <random>

using namespace softgrain;
using namespace softgrain::test_problems;

namespace
{
  /// A random frictional problem of @p nc contacts: W SPD and banded, q pressing about
  /// half of the contacts, mu in [0.1, 0.9]
  FrictionContactProblem
  random_frictional_problem(std::mt19937 &generator, const unsigned int nc)
  {
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    FrictionContactProblem                 problem;
    problem.n_contacts = nc;
    problem.W          = random_banded_spd(generator, 2 * nc, 5, 0.5).sparseView();
    problem.q.resize(2 * nc);
    for (long i = 0; i < problem.q.size(); ++i)
      problem.q(i) = uniform(generator) - (i % 2 == 0 ? 0.2 : 0.0);
    problem.mu.resize(nc);
    for (unsigned int i = 0; i < nc; ++i)
      problem.mu(i) = 0.5 + 0.4 * uniform(generator);
    return problem;
  }

  /// how many contacts of @p r are open, sticking, sliding (u = W r + q)
  std::array<unsigned int, 3>
  states_of(const FrictionContactProblem &problem,
            const Eigen::VectorXd        &r,
            const Eigen::VectorXd        &u)
  {
    std::array<unsigned int, 3> count{{0, 0, 0}};
    for (unsigned int i = 0; i < problem.n_contacts; ++i)
      if (r(2 * i) <= 0)
        ++count[0];
      else if (std::abs(u(2 * i + 1)) < 1e-12)
        ++count[1];
      else
        ++count[2];
    return count;
  }
} // namespace

// Four contacts (4^4 combinations of states): the answer is one of the exact solutions
// that the enumeration finds, from a cold start, in a few systems; from its own answer
// it needs none.
TEST(FrictionalActiveSet, SmallProblemsAgreeWithEnumeration)
{
  std::mt19937                generator(5);
  std::array<unsigned int, 3> seen{{0, 0, 0}};
  unsigned int                most_iterations = 0;
  for (unsigned int trial = 0; trial < 40; ++trial)
    {
      const FrictionContactProblem problem = random_frictional_problem(generator, 4);
      Eigen::VectorXd              r, u;
      const auto result = FrictionalActiveSetSolver::solve(problem, r, u, 1e-12);
      ASSERT_TRUE(result.converged) << "trial " << trial;
      EXPECT_LT(natural_map_error(problem, r, problem.dense_delassus() * r + problem.q),
                1e-12);
      const auto solutions = enumerate_solutions(problem);
      ASSERT_FALSE(solutions.empty());
      double nearest = 1e300;
      for (const auto &exact : solutions)
        nearest = std::min(nearest, (r - exact).norm());
      EXPECT_LT(nearest, 1e-10 * (1 + r.norm())) << "trial " << trial;
      const auto count = states_of(problem, r, u);
      for (unsigned int k = 0; k < 3; ++k)
        seen[k] += count[k];
      most_iterations = std::max(most_iterations, result.iterations);

      const auto again = FrictionalActiveSetSolver::solve(problem, r, u, 1e-12);
      EXPECT_TRUE(again.converged);
      EXPECT_EQ(again.iterations, 0u);
    }
  // every state occurs among the answers
  EXPECT_GT(seen[0], 10u);
  EXPECT_GT(seen[1], 10u);
  EXPECT_GT(seen[2], 10u);
  EXPECT_LE(most_iterations, 8u);
}

// Forty contacts with two pressure walls (rank-one terms): an exact solution, the one
// the NLGS sweeps to (W is diagonally dominant here, so the answer is unique).
TEST(FrictionalActiveSet, ProblemsWithWallsAgreeWithTheNlgs)
{
  std::mt19937           generator(17);
  unsigned int           most_iterations = 0;
  NlgsSolver::Parameters sweeps;
  sweeps.tolerance      = 1e-13;
  sweeps.max_iterations = 1000000;
  for (unsigned int trial = 0; trial < 10; ++trial)
    {
      FrictionContactProblem problem = random_frictional_problem(generator, 40);
      problem.rank_one               = {{30.0, {0, 5, 9, 13, 20}}, {3.0, {2, 3, 30, 31}}};
      Eigen::VectorXd r, u, r_nlgs, u_nlgs;
      const auto      result = FrictionalActiveSetSolver::solve(problem, r, u, 1e-12);
      ASSERT_TRUE(result.converged) << "trial " << trial;
      EXPECT_LT(natural_map_error(problem, r, problem.dense_delassus() * r + problem.q),
                1e-12);
      ASSERT_TRUE(NlgsSolver(sweeps).solve(problem, r_nlgs, u_nlgs).converged);
      EXPECT_LT((r - r_nlgs).norm(), 1e-9 * (1 + r_nlgs.norm())) << "trial " << trial;
      most_iterations = std::max(most_iterations, result.iterations);
    }
  EXPECT_LE(most_iterations, 15u);
}

// A contact given twice (two equal rows of W: W singular) is solved with the
// compliance; the pair carries the single contact's impulse between them.
TEST(FrictionalActiveSet, RepeatedContactIsSolvedWithTheCompliance)
{
  std::mt19937                 generator(3);
  const FrictionContactProblem single = random_frictional_problem(generator, 6);
  Eigen::VectorXd              r_single, u_single;
  ASSERT_TRUE(
      FrictionalActiveSetSolver::solve(single, r_single, u_single, 1e-12).converged);
  // the contact that carries the most normal impulse, given a second time
  unsigned int loaded = 0;
  for (unsigned int i = 0; i < 6; ++i)
    if (r_single(2 * i) > r_single(2 * loaded))
      loaded = i;
  ASSERT_GT(r_single(2 * loaded), 0);
  std::vector<unsigned int> original(7);
  for (unsigned int i = 0; i < 6; ++i)
    original[i] = i;
  original[6]             = loaded;
  const Eigen::MatrixXd W = Eigen::MatrixXd(single.W);
  Eigen::MatrixXd       W_twice(14, 14);
  for (unsigned int a = 0; a < 14; ++a)
    for (unsigned int b = 0; b < 14; ++b)
      W_twice(a, b) = W(2 * original[a / 2] + a % 2, 2 * original[b / 2] + b % 2);
  FrictionContactProblem twice;
  twice.n_contacts = 7;
  twice.W          = W_twice.sparseView();
  twice.q.resize(14);
  twice.mu.resize(7);
  for (unsigned int a = 0; a < 7; ++a)
    {
      twice.q.segment<2>(2 * a) = single.q.segment<2>(2 * original[a]);
      twice.mu(a)               = single.mu(original[a]);
    }
  Eigen::VectorXd r, u;
  const auto      result = FrictionalActiveSetSolver::solve(twice, r, u, 1e-10);
  ASSERT_TRUE(result.converged);
  EXPECT_GT(result.regularised, 0u);
  // the same velocities, and the two copies' impulses sum to the one contact's
  for (unsigned int a = 0; a < 6; ++a)
    EXPECT_NEAR((u.segment<2>(2 * a) - u_single.segment<2>(2 * a)).norm(), 0, 1e-8);
  EXPECT_NEAR(r(2 * loaded) + r(12), r_single(2 * loaded), 1e-8);
  EXPECT_NEAR(r(2 * loaded + 1) + r(13), r_single(2 * loaded + 1), 1e-8);
}

// Siconos' fc2d problems: the slider crank against the enumeration, the 667-contact
// problem (q ~ 4e-18) at its trivial answer.
TEST(FrictionalActiveSet, Fc2dSliderCrankAndGranularFlow667)
{
  const std::string crank = fc2d_file("FC2D_SliderCrankLagrangian00000.dat");
  const std::string flow  = fc2d_file("fc2d_granularflowonwall_00667_00000.dat");
  if (crank.empty() || flow.empty())
    GTEST_SKIP() << fc2d_folder << " is absent";
  {
    const auto      problem = read_fc2d(crank);
    Eigen::VectorXd r, u;
    const auto      result = FrictionalActiveSetSolver::solve(problem, r, u, 1e-12);
    EXPECT_TRUE(result.converged);
    EXPECT_LE(result.iterations, 3u);
    for (const auto &exact : enumerate_solutions(problem))
      EXPECT_LT((u - (problem.W * exact + problem.q)).norm(), 1e-12 * (1 + u.norm()));
  }
  {
    const auto      problem = read_fc2d(flow);
    Eigen::VectorXd r, u;
    const auto      result = FrictionalActiveSetSolver::solve(problem, r, u, 1e-12);
    EXPECT_TRUE(result.converged);
    EXPECT_LT(r.norm(), 1e-15);
  }
}

// ContactSolver's automatic choice: a frictional problem of 100 contacts (400 LCP
// unknowns) goes to the NLGS by default, and to the Newton method (no sweep) with
// 'Newton maximum contacts' at 100; both meet the tolerance.
TEST(FrictionalActiveSet, ContactSolverTakesItUpToItsSize)
{
  std::mt19937           generator(23);
  FrictionContactProblem problem = random_frictional_problem(generator, 100);
  problem.rank_one               = {{1e3, {}}}; // a light wall on a fifth of them
  for (unsigned int i = 0; i < 100; i += 5)
    problem.rank_one[0].contacts.push_back(i);
  ContactSolver::Parameters parameters;
  parameters.tolerance      = 1e-12;
  parameters.regularisation = 0;
  for (const unsigned int largest : {75u, 100u})
    {
      parameters.newton_max_contacts = largest;
      Eigen::VectorXd r              = Eigen::VectorXd::Zero(200);
      const auto      result         = ContactSolver(parameters).solve(problem, r);
      EXPECT_TRUE(result.converged) << largest;
      EXPECT_EQ(result.nlgs_sweeps > 0, largest < 100) << largest;
      EXPECT_EQ(result.active_set_iterations > 0, largest >= 100) << largest;
      EXPECT_LE(natural_map_error(problem, r, problem.velocity(r)), 1e-12);
    }
}

// Siconos' 2020-contact granular flow (W singular up to round-off: hyperstatic rigid
// grains): without the move along the near-null direction the states cycled after 108
// systems at an error of 3e-4, and the NLGS needs ~574000 sweeps for 1e-10.
TEST(FrictionalActiveSet, Fc2dGranularFlow2020ReachesRoundOff)
{
  const std::string file = fc2d_file("fc2d_granularflowonwall_02020_00213.dat");
  if (file.empty())
    GTEST_SKIP() << fc2d_folder << " is absent";
  const auto      problem = read_fc2d(file);
  Eigen::VectorXd r, u;
  const auto      result = FrictionalActiveSetSolver::solve(problem, r, u, 1e-12);
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.iterations, 100u);
  EXPECT_LE(natural_map_error(problem, r, problem.W * r + problem.q), 1e-12);
  for (unsigned int i = 0; i < problem.n_contacts; ++i)
    {
      EXPECT_GE(r(2 * i), 0);
      EXPECT_LE(std::abs(r(2 * i + 1)), problem.mu(i) * r(2 * i) * (1 + 1e-12));
    }
}
