// The contact solver: the exact local 2x2 Signorini-Coulomb solve, the fc2d reader and
// the NLGS on the real Siconos problems of the fc2d folder (SOFTGRAIN_FC2D_DIR), each
// checked against an independent solve (enumeration of all status combinations, or the
// trivial solution).
#include <softgrain/base/exceptions.h>
#include <softgrain/contact/active_set_factorisation.h>
#include <softgrain/contact/active_set_solver.h>
#include <softgrain/contact/friction_contact_problem.h>
#include <softgrain/contact/lemke_solver.h>
#include <softgrain/contact/local_coulomb_solver.h>
#include <softgrain/contact/nlgs_solver.h>

#include "contact_test_problems.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

using namespace softgrain;

using namespace softgrain::test_problems;

TEST(LocalContact, EachBranchInClosedForm)
{
  const Eigen::Matrix2d W  = (Eigen::Matrix2d() << 2.0, 0.3, 0.3, 1.0).finished();
  const double          mu = 0.4;
  // separating: open
  auto open = solve_local_contact(W, Eigen::Vector2d(0.5, 1.0), mu);
  EXPECT_EQ(open.status, ContactStatus::open);
  EXPECT_EQ(open.r.norm(), 0.0);
  // approaching with small tangential velocity: stick, u = 0, r = -W^-1 b inside K
  const Eigen::Vector2d b_stick(-1.0, -0.1);
  auto                  stick = solve_local_contact(W, b_stick, mu);
  EXPECT_EQ(stick.status, ContactStatus::stick);
  EXPECT_LT((W * stick.r + b_stick).norm(), 1e-14);
  EXPECT_LT(std::abs(stick.r(1)), mu * stick.r(0));
  // approaching with large tangential velocity: slides, r_t = -mu r_n sign(u_t)
  for (const double bt : {5.0, -5.0})
    {
      const Eigen::Vector2d b(-1.0, bt);
      auto                  slide = solve_local_contact(W, b, mu);
      EXPECT_EQ(slide.status,
                bt > 0 ? ContactStatus::slide_forward : ContactStatus::slide_backward);
      const Eigen::Vector2d u = W * slide.r + b;
      EXPECT_NEAR(u(0), 0.0, 1e-14);
      EXPECT_GT(u(1) * bt, 0.0);
      EXPECT_NEAR(slide.r(1), -mu * slide.r(0) * (bt > 0 ? 1 : -1), 1e-14);
      EXPECT_LT(slide.residual, 1e-14);
    }
}

TEST(LocalContact, RandomProblemsAreSolvedExactly)
{
  std::mt19937                           generator(42);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (unsigned int trial = 0; trial < 2000; ++trial)
    {
      Eigen::Matrix2d L;
      L << 1 + std::abs(uniform(generator)), 0, uniform(generator),
          0.1 + std::abs(uniform(generator));
      const Eigen::Matrix2d W = L * L.transpose();
      const Eigen::Vector2d b(uniform(generator), 3 * uniform(generator));
      const double          mu    = 1.0 + uniform(generator);
      const auto            local = solve_local_contact(W, b, mu);
      EXPECT_LT(local_natural_map_residual(local.r, W * local.r + b, mu), 1e-13)
          << "trial " << trial;
    }
}

TEST(Fc2dReader, BadFilesNameTheProblem)
{
  const std::string path = std::filesystem::temp_directory_path() / "softgrain_bad.dat";
  auto expect_error      = [&](const std::string &content, const std::string &what) {
    std::ofstream(path) << content;
    try
      {
        read_fc2d(path);
        ADD_FAILURE() << "no error for: " << what;
      }
    catch (const InputError &error)
      {
        EXPECT_NE(std::string(error.what()).find(what), std::string::npos)
            << error.what();
      }
  };
  expect_error("3\n1\n0\n", "dimension");
  expect_error("2\n1\n0\n2\n3\n", "W must be 2 x 2");
  expect_error("2\n1\n0\n2\n2\n2 2\n1 0\n0 x\n", "'x' is not a finite number");
  expect_error("2\n1\n0\n2\n2\n2 2\n1 0\n0 1\n-1 0\n", "unexpected end of file");
  expect_error("2\n1\n0\n2\n2\n2 2\n1 0\n0 1\n-1 0\n-0.5\n", "negative");
  expect_error("2\n1\n7\n2\n2\n", "unknown storage kind 7");
  // sizes the file cannot hold are refused before anything is allocated
  expect_error("2\n50000000\n2\n100000000\n100000000\n",
               "the header declares 50000000 contacts");
  expect_error("2\n1\n0\n2\n2\n2 2\n1 0\n0 1\n-1 0\n0.3\n0.1\n",
               "unexpected '0.1' after the last number");
  EXPECT_THROW(read_fc2d("/nonexistent/problem.dat"), InputError);
  std::filesystem::remove(path);
}

TEST(Nlgs, SliderCrankTwoContactsAgainstEnumeration)
{
  const std::string file = fc2d_file("FC2D_SliderCrankLagrangian00000.dat");
  if (file.empty())
    GTEST_SKIP() << fc2d_folder << " is absent";
  const auto problem = read_fc2d(file);
  ASSERT_EQ(problem.n_contacts, 2u);

  NlgsSolver::Parameters parameters;
  parameters.tolerance      = 1e-10;
  parameters.max_iterations = 100000;
  Eigen::VectorXd r, u;
  const auto      result = NlgsSolver(parameters).solve(problem, r, u);
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.error, 1e-10);

  const auto solutions = enumerate_solutions(problem);
  ASSERT_FALSE(solutions.empty());
  // velocities of every exact solution agree with the NLGS ones
  for (const auto &exact : solutions)
    {
      const Eigen::VectorXd u_exact = problem.W * exact + problem.q;
      EXPECT_LT(natural_map_error(problem, exact, u_exact), 1e-12);
      EXPECT_LT((u - u_exact).norm(), 1e-8 * std::max(1.0, u_exact.norm()));
    }
}

TEST(Nlgs, GranularFlow667ContactsAgainstTrivialSolution)
{
  const std::string file = fc2d_file("fc2d_granularflowonwall_00667_00000.dat");
  if (file.empty())
    GTEST_SKIP() << fc2d_folder << " is absent";
  const auto problem = read_fc2d(file);
  ASSERT_EQ(problem.n_contacts, 667u);

  NlgsSolver::Parameters parameters;
  parameters.tolerance = 1e-10;
  Eigen::VectorXd r, u;
  const auto      result = NlgsSolver(parameters).solve(problem, r, u);
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.error, 1e-10);
  // independent: q vanishes up to round-off (|q| ~ 4e-18 while W ~ 1e3), so r = 0,
  // u = q solves it to an absolute natural-map residual of |q|; the NLGS answer must be
  // that solution up to round-off of the data's scale (relative errors are meaningless
  // here: the error is normalised by max(|r|, |u|, |q|) ~ 4e-18)
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2 * problem.n_contacts);
  const double          absolute_residual =
      natural_map_error(problem, zero, problem.q) * problem.q.norm();
  EXPECT_LE(absolute_residual, problem.q.norm());
  EXPECT_LT(problem.q.norm(), 1e-15);
  EXPECT_LT(r.norm(), 1e-15);
  EXPECT_LT((u - problem.q).norm(), 1e-15);
}

TEST(Nlgs, GranularFlow2020ContactsReaches1e6)
{
  const std::string file = fc2d_file("fc2d_granularflowonwall_02020_00213.dat");
  if (file.empty())
    GTEST_SKIP() << fc2d_folder << " is absent";
  const auto problem = read_fc2d(file);
  ASSERT_EQ(problem.n_contacts, 2020u);
  EXPECT_EQ(problem.W.nonZeros(), 20616);

  NlgsSolver::Parameters parameters;
  parameters.tolerance      = 1e-6;
  parameters.max_iterations = 20000;
  Eigen::VectorXd r, u;
  const auto      result = NlgsSolver(parameters).solve(problem, r, u);
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.error, 1e-6);
  // the answer is a solution in every contact to that accuracy: u = W r + q, r in K
  for (unsigned int i = 0; i < problem.n_contacts; ++i)
    EXPECT_LE(std::abs(r(2 * i + 1)), problem.mu(i) * r(2 * i) + 1e-15);
  // (the comparison with an independent pivoting solve, Siconos' Lemke, is in
  // tests/cli/test_fc2d_against_siconos.py)
}

// The projection onto the Coulomb cone is the closest point of the cone (checked
// against a brute-force search over the cone's two edges and its interior), including
// the frictionless cone (a half-line) and points on the normal axis.
TEST(ContactSolver, ProjectionOntoCoulombConeIsTheClosestPoint)
{
  std::mt19937                           generator(7);
  std::uniform_real_distribution<double> value(-1, 1);
  for (const double mu : {0.0, 0.3, 1.0})
    for (int trial = 0; trial < 400; ++trial)
      {
        Eigen::Vector2d x(value(generator), trial % 4 == 0 ? 0.0 : value(generator));
        const Eigen::Vector2d p = project_on_coulomb_cone(x, mu);
        EXPECT_GE(p(0), 0);
        EXPECT_LE(std::abs(p(1)), mu * p(0) + 1e-15);
        // closest point on each edge r = s (1, +-mu), s >= 0, or the apex
        double best = x.norm();
        for (const double sign : {-1.0, 1.0})
          {
            const Eigen::Vector2d e = Eigen::Vector2d(1, sign * mu).normalized();
            best = std::min(best, (x - std::max(x.dot(e), 0.0) * e).norm());
          }
        if (x(0) >= 0 && std::abs(x(1)) <= mu * x(0))
          best = 0;
        EXPECT_NEAR((x - p).norm(), best, 1e-14)
            << "x = " << x.transpose() << " mu " << mu;
      }
  // an open frictionless contact at rest tangentially: r = 0, u = (u_n > 0, 0) is exact
  FrictionContactProblem open;
  open.n_contacts = 1;
  open.W          = Eigen::MatrixXd::Identity(2, 2).sparseView();
  open.q          = Eigen::Vector2d(0.02, 0);
  open.mu         = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(natural_map_error(open, Eigen::Vector2d::Zero(), open.q), 0.0);
}

// A pressure wall's compliance 1/m couples all contacts on it: kept as rank-one terms,
// the NLGS does the same Gauss-Seidel iteration as on the dense Delassus matrix (same
// sweeps, same answer), and Lemke builds the same LCP.
TEST(Nlgs, RankOneWallTermsEqualTheDenseDelassus)
{
  std::mt19937                           generator(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const unsigned int                     nc = 12;
  const Eigen::MatrixXd body = random_banded_spd(generator, 2 * nc, 5, 2.0);

  FrictionContactProblem split;
  split.n_contacts = nc;
  split.W          = body.sparseView();
  split.rank_one   = {{50.0, {0, 2, 5, 7, 11}}, {0.5, {1, 3, 4}}};
  split.q.resize(2 * nc);
  split.mu.resize(nc);
  for (unsigned int i = 0; i < nc; ++i)
    {
      split.q(2 * i)     = uniform(generator) - 0.3;
      split.q(2 * i + 1) = uniform(generator);
      split.mu(i)        = i % 3 == 0 ? 0.0 : 0.3;
    }
  FrictionContactProblem dense = split;
  dense.rank_one.clear();
  dense.W = split.dense_delassus().sparseView();
  EXPECT_NEAR(Eigen::MatrixXd(dense.W)(0, 10), body(0, 10) + 50.0, 1e-14);
  EXPECT_NEAR(Eigen::MatrixXd(dense.W)(2, 8), body(2, 8) + 0.5, 1e-14);

  NlgsSolver::Parameters parameters;
  parameters.tolerance = 1e-12;
  const NlgsSolver solver(parameters);
  Eigen::VectorXd  r_split, u_split, r_dense, u_dense;
  const auto       a = solver.solve(split, r_split, u_split);
  const auto       b = solver.solve(dense, r_dense, u_dense);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(b.converged);
  EXPECT_NEAR(double(a.iterations), double(b.iterations), 1.0);
  EXPECT_LT((r_split - r_dense).norm(), 1e-9 * r_dense.norm());
  // the split answer solves the dense problem
  EXPECT_LT(natural_map_error(dense, r_split, dense.W * r_split + dense.q), 1e-11);
  EXPECT_LT((split.velocity(r_split) - u_split).norm(), 1e-12);
  EXPECT_GT(r_split.norm(), 0.0);

  Eigen::VectorXd r_lemke, u_lemke;
  if (solve_contact_lemke(split, r_lemke, u_lemke))
    EXPECT_LT(natural_map_error(dense, r_lemke, dense.W * r_lemke + dense.q), 1e-10);
  else
    ADD_FAILURE() << "Lemke failed on the split problem";
}

// A light pressure wall: its free velocity c I (compliance c = h / m, the impulse I = h P
// L it transmits) is cancelled by its contacts' impulses, and is 1e2-1e3 times any
// velocity of the solution. Measured against ||q|| the NLGS stops with the wall's
// velocity off by the tolerance times c I (what made the box of frictional packings
// jitter by 1e-3 d); against q_scale = ||q|| without it, the wall's velocity is as
// accurate as the bodies'.
TEST(Nlgs, LightWallIsSolvedToTheToleranceOfTheBodies)
{
  std::mt19937                           generator(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const unsigned int                     nc = 12;
  const std::vector<unsigned int>        on_wall{0, 2, 5, 7, 11};
  const double                           c = 1e3, I = 1.0;
  FrictionContactProblem                 problem;
  problem.n_contacts = nc;
  problem.W          = random_banded_spd(generator, 2 * nc, 5, 2.0).sparseView();
  problem.rank_one   = {{c, on_wall}};
  problem.q.resize(2 * nc);
  problem.mu.resize(nc);
  for (unsigned int i = 0; i < nc; ++i)
    {
      problem.q(2 * i)     = uniform(generator) - 0.3;
      problem.q(2 * i + 1) = uniform(generator);
      problem.mu(i)        = 0.3;
    }
  const double q_bodies = problem.q.norm();
  for (const unsigned int i : on_wall)
    problem.q(2 * i) -= c * I;

  // the reference: the NLGS to round-off (Lemke's pivoting fails on this scaling; the
  // error stalls at 5e-11, c times round-off)
  Eigen::VectorXd r_exact, u_exact;
  {
    NlgsSolver::Parameters exact;
    exact.tolerance          = 1e-10;
    FrictionContactProblem p = problem;
    p.q_scale                = q_bodies;
    exact.max_iterations     = 100000;
    ASSERT_TRUE(NlgsSolver(exact).solve(p, r_exact, u_exact).converged); // ~1e4 sweeps
  }
  const auto wall_impulse = [&](const Eigen::VectorXd &r) {
    double sum = 0;
    for (const unsigned int i : on_wall)
      sum += r(2 * i);
    return sum;
  };
  EXPECT_NEAR(wall_impulse(r_exact), I, 0.1 * I);
  const double scale = std::max(r_exact.norm(), u_exact.norm());

  NlgsSolver::Parameters parameters;
  parameters.tolerance = 1e-6;
  const NlgsSolver solver(parameters);
  const auto       wall_velocity_error = [&](const FrictionContactProblem &p) {
    Eigen::VectorXd r, u;
    EXPECT_TRUE(solver.solve(p, r, u).converged);
    return c * std::abs(wall_impulse(r) - wall_impulse(r_exact)) / scale;
  };
  const double against_q      = wall_velocity_error(problem);
  problem.q_scale             = q_bodies;
  const double against_bodies = wall_velocity_error(problem);
  std::cout << "wall velocity error / solution scale: " << against_q
            << " (against ||q||), " << against_bodies << " (against q_scale)\n";
  EXPECT_LT(against_bodies, 10 * parameters.tolerance);
  EXPECT_GT(against_q, 100 * against_bodies);
}

// A frictionless problem on which the primal-dual active set method "cycled" from r = 0
// (found by a search over random SPD problems). The cycle was round-off: contact 0 is
// degenerate in the solution (r_n = u_n = 0), and r_n ~ -1e-17, u_n ~ -9e-16 flipped it
// in and out of the set for ever, so the primal method had to end it. The primal-dual
// method now ends on the natural-map error in a few iterations; the primal method alone
// (max_iterations = 0) finds the same solution, that of Lemke's method and of the
// enumeration of all sign patterns.
TEST(ActiveSet, DegenerateContactEndsOnTheToleranceAndThePrimalMethodAgrees)
{
  Eigen::MatrixXd B(6, 6);
  B << -4, -3, -3, 0, -3, -5, 1, 3, 4, 0, 5, 5, 3, 0, -1, 5, 6, -7, 2, 8, 5, -1, -3, 0,
      -8, 3, -6, 2, -1, 2, -4, 5, 1, 2, 9, 1;
  FrictionContactProblem problem;
  problem.n_contacts = 3;
  problem.W          = (B * B.transpose() + Eigen::MatrixXd::Identity(6, 6)).sparseView();
  problem.q.resize(6);
  problem.q << -6, -7, 17, 14, -21, 6;
  problem.mu = Eigen::VectorXd::Zero(3);

  Eigen::VectorXd r_lemke, u_lemke;
  ASSERT_TRUE(solve_contact_lemke(problem, r_lemke, u_lemke));
  // the degenerate contact: neither an impulse nor a gap velocity
  EXPECT_LT(std::abs(r_lemke(0)), 1e-14 * r_lemke.norm());
  EXPECT_LT(std::abs(u_lemke(0)), 1e-13 * problem.q.norm());
  EXPECT_GT(r_lemke(4), 0.0);
  const auto solutions = enumerate_solutions(problem);
  ASSERT_FALSE(solutions.empty());

  for (const unsigned int cap : {0u, 30u})
    {
      Eigen::VectorXd r, u;
      const auto      result = ActiveSetSolver::solve(problem, r, u, 1e-12, cap);
      ASSERT_TRUE(result.converged) << cap;
      if (cap == 0)
        EXPECT_GT(result.primal_iterations, 0u);
      else
        {
          EXPECT_EQ(result.primal_iterations, 0u);
          EXPECT_LE(result.iterations, 3u);
        }
      EXPECT_LT(result.error, 1e-14);
      EXPECT_LT((r - r_lemke).norm(), 1e-12 * r_lemke.norm()) << cap;
      // N positive definite: one solution (found once per sign of the zero slip)
      for (const Eigen::VectorXd &solution : solutions)
        EXPECT_LT((r - solution).norm(), 1e-12 * r.norm());
      EXPECT_GT(r.norm(), 0.0);
    }
}

// A primal-dual cycle (the SPD example of Kunisch and Rendl, SIAM J. Optim. 2003, on
// which the primal-dual active set method cycles from a cold start): the cycle is
// detected when a set comes back, and the primal method takes over at once instead of
// after max_iterations factorisations; the answer is the LCP's solution.
TEST(ActiveSet, CycleIsLeftWhenASetComesBack)
{
  Eigen::MatrixXd W       = Eigen::MatrixXd::Identity(6, 6);
  const double    N[3][3] = {{4, 5, -5}, {5, 9, -5}, {-5, -5, 7}};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      W(2 * i, 2 * j) = N[i][j];
  FrictionContactProblem problem;
  problem.n_contacts = 3;
  problem.W          = W.sparseView();
  problem.q.resize(6);
  problem.q << 2, 0, 1, 0, -3, 0;
  problem.mu = Eigen::VectorXd::Zero(3);

  Eigen::VectorXd r_lemke, u_lemke;
  ASSERT_TRUE(solve_contact_lemke(problem, r_lemke, u_lemke));
  Eigen::VectorXd r, u;
  const auto      result = ActiveSetSolver::solve(problem, r, u, 1e-12, 30);
  ASSERT_TRUE(result.converged);
  EXPECT_LT(result.error, 1e-13);
  EXPECT_LT((r - r_lemke).norm(), 1e-12 * r_lemke.norm());
  // it did cycle (the primal method was needed), and the primal-dual part tried each
  // of the 2^3 sets at most once instead of going on to 30
  EXPECT_GT(result.primal_iterations, 0u);
  EXPECT_LE(result.iterations - result.primal_iterations, 8u);
}

// Redundant rows, as points to curve makes them: 90 contact rows on 30 degrees of
// freedom (each row a positive combination of three neighbouring ones, as a sample point
// interpolates its face's nodes), so N = H C H^T is only semidefinite, of rank 30, with
// a wall's rank-one term over a third of the rows. The impulses are not unique; the
// velocities are. From a cold start and from a warm start near the answer, the proximal
// sets reach the tolerance without the primal method, and the velocities are the known
// ones. The plain method (N_AA r_A = -q_A per set, then the primal one) ends far from
// the tolerance on the same problem.
TEST(ActiveSet, RedundantRowsAreSolvedByTheProximalSets)
{
  std::mt19937                           generator(5);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const unsigned int                     n_dofs = 30, nc = 90;
  Eigen::MatrixXd                        H = Eigen::MatrixXd::Zero(nc, n_dofs);
  for (unsigned int i = 0; i < nc; ++i)
    {
      const double       xi   = (i % 3 + 0.5) / 3; // a point between the nodes
      const unsigned int node = (i / 3) % (n_dofs - 2);
      H(i, node)              = (1 - xi) * (1 - 2 * xi);
      H(i, node + 1)          = 4 * xi * (1 - xi);
      H(i, node + 2)          = xi * (2 * xi - 1);
    }
  const Eigen::MatrixXd C = random_banded_spd(generator, n_dofs, 4, 1.0);
  const Eigen::MatrixXd N = H * C * H.transpose();
  Eigen::MatrixXd       W = Eigen::MatrixXd::Identity(2 * nc, 2 * nc);
  for (unsigned int i = 0; i < nc; ++i)
    for (unsigned int j = 0; j < nc; ++j)
      W(2 * i, 2 * j) = N(i, j);
  FrictionContactProblem problem;
  problem.n_contacts = nc;
  problem.W          = W.sparseView();
  problem.mu         = Eigen::VectorXd::Zero(nc);
  problem.rank_one   = {{5.0, {}}};
  for (unsigned int i = 0; i < nc; i += 3)
    problem.rank_one[0].contacts.push_back(i);
  // a known solution: impulses on the first two thirds, the rest opening
  Eigen::VectorXd r_known = Eigen::VectorXd::Zero(2 * nc), u_known = r_known;
  for (unsigned int i = 0; i < nc; ++i)
    (i < 60 ? r_known : u_known)(2 * i) = 0.1 + uniform(generator);
  problem.q = Eigen::VectorXd::Zero(2 * nc);
  problem.q = u_known - problem.velocity(r_known);
  // N with the wall's term is of rank n_dofs + 1 at most
  const Eigen::MatrixXd full = problem.dense_delassus();
  Eigen::MatrixXd       normal(nc, nc);
  for (unsigned int i = 0; i < nc; ++i)
    for (unsigned int j = 0; j < nc; ++j)
      normal(i, j) = full(2 * i, 2 * j);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(normal);
  ASSERT_LT(spectrum.eigenvalues()(nc - n_dofs - 2),
            1e-12 * spectrum.eigenvalues().maxCoeff());

  for (const bool warm : {false, true})
    {
      Eigen::VectorXd r, u;
      if (warm)
        {
          r = r_known;
          for (unsigned int i = 0; i < nc; ++i)
            r(2 * i) *= 1 + 0.2 * (uniform(generator) - 0.5);
        }
      Eigen::VectorXd r_plain = r, u_plain;
      const auto      result  = ActiveSetSolver::solve(problem, r, u, 1e-10, 60, true);
      ASSERT_TRUE(result.converged) << warm;
      EXPECT_EQ(result.primal_iterations, 0u) << warm;
      EXPECT_LT((u - u_known).norm(), 1e-8 * u_known.norm()) << warm;
      // conjugate gradients on a set that stayed, and sets solved by updates
      EXPECT_GT(result.conjugate_gradient_steps, 0u) << warm;
      EXPECT_LT(result.factorisations, result.iterations) << warm;
      // the plain method (1., then the primal one) ends far from the tolerance
      const auto plain = ActiveSetSolver::solve(problem, r_plain, u_plain, 1e-10);
      EXPECT_FALSE(plain.converged) << warm;
      EXPECT_GT(plain.error, 1e-4) << warm;
      std::cout << (warm ? "warm" : "cold") << ": " << result.iterations << " sets, "
                << result.conjugate_gradient_steps << " conjugate gradient steps, "
                << result.factorisations << " factorisations, error " << result.error
                << std::endl;
    }
}

// A new right-hand side for the same matrix: after right_hand_side_changed() the sets
// are solved from the kept factorisation (no new one) with the new q, as a fresh
// factorisation solves them.
TEST(ActiveSetFactorisation, NewRightHandSideKeepsTheFactorisation)
{
  std::mt19937                           generator(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const unsigned int                     nc = 60;
  const Eigen::MatrixXd                  N  = random_banded_spd(generator, nc, 5, 1.0);
  const ActiveSetFactorisation::RowMajorMatrix           S = N.sparseView();
  const std::vector<FrictionContactProblem::RankOneTerm> walls{{2.0, {1, 4, 9, 30}}};
  Eigen::VectorXd                                        q(nc);
  for (unsigned int i = 0; i < nc; ++i)
    q(i) = uniform(generator);
  std::vector<char> base(nc, 1), changed(nc, 1);
  for (unsigned int i = 0; i < nc; i += 7)
    changed[i] = 0;
  ActiveSetFactorisation sets(S, walls, q);
  Eigen::VectorXd        x;
  ASSERT_TRUE(sets.solve(base, x));
  ASSERT_TRUE(sets.solve(changed, x));
  ASSERT_EQ(sets.factorisations(), 1u);
  for (unsigned int i = 0; i < nc; ++i)
    q(i) = uniform(generator);
  sets.right_hand_side_changed();
  Eigen::VectorXd x_base, x_changed, y_base, y_changed;
  ASSERT_TRUE(sets.solve(base, x_base));
  ASSERT_TRUE(sets.solve(changed, x_changed));
  EXPECT_EQ(sets.factorisations(), 1u);
  ActiveSetFactorisation fresh_base(S, walls, q), fresh_changed(S, walls, q);
  ASSERT_TRUE(fresh_base.solve(base, y_base));
  ASSERT_TRUE(fresh_changed.solve(changed, y_changed));
  EXPECT_LT((x_base - y_base).norm(), 1e-12 * y_base.norm());
  EXPECT_LT((x_changed - y_changed).norm(), 1e-12 * y_changed.norm());
}

// Where S_AA is singular and only the walls' terms make N_AA definite (two contacts
// with equal rows of S, one of them on a pressure wall; a third, free one), the set is
// solved from N_AA written out, walls' terms included: the answer is the dense
// solution of N_AA x = -q_A, and the contact outside the set stays at zero.
TEST(ActiveSetFactorisation, SingularBlockIsSolvedWithTheWallsTermsWrittenOut)
{
  Eigen::MatrixXd S_dense(4, 4);
  S_dense << 1, 1, 0, 0, //
      1, 1, 0, 0,        //
      0, 0, 2, 0.5,      //
      0, 0, 0.5, 1;
  const ActiveSetFactorisation::RowMajorMatrix           S = S_dense.sparseView();
  const std::vector<FrictionContactProblem::RankOneTerm> walls{{0.5, {0, 2}}, {0.0, {1}}};
  Eigen::VectorXd                                        q(4);
  q << -1, -2, -0.5, 0.3;
  const std::vector<char> active{1, 1, 1, 0};
  ActiveSetFactorisation  sets(S, walls, q);
  Eigen::VectorXd         x;
  ASSERT_TRUE(sets.solve(active, x));
  // the factorisation of S_AA that failed, and N_AA's
  EXPECT_EQ(sets.factorisations(), 2u);
  Eigen::MatrixXd N = S_dense.topLeftCorner(3, 3);
  N(0, 0) += 0.5;
  N(0, 2) += 0.5;
  N(2, 0) += 0.5;
  N(2, 2) += 0.5;
  const Eigen::Vector3d expected = N.ldlt().solve(-q.head(3));
  EXPECT_LT((x.head(3) - expected).norm(), 1e-13 * expected.norm());
  EXPECT_EQ(x(3), 0.0);
}

// Sets that differ from the first by a few contacts are solved by updates of one
// factorisation (a capacitance system on the changes, the walls' terms included), on a
// problem of each factorisation's size (simplicial LDL^T below 1500 contacts, CHOLMOD's
// supernodal LL^T above): the next problem's known solution differs from this one's in
// 12 contacts, and from this one the method finds it exactly with a single
// factorisation.
TEST(ActiveSet, ChangedSetsAreSolvedByUpdatesOfOneFactorisation)
{
  for (const unsigned int nc : {300u, 1600u})
    {
      std::mt19937                           generator(nc);
      std::uniform_real_distribution<double> uniform(0.0, 1.0);
      // a sparse SPD W: normal rows banded (diagonally dominant, entries of both
      // signs, so no M-matrix), tangent rows the identity
      std::vector<Eigen::Triplet<double>> entries;
      for (unsigned int i = 0; i < nc; ++i)
        {
          entries.emplace_back(2 * i, 2 * i, 4.0);
          entries.emplace_back(2 * i + 1, 2 * i + 1, 1.0);
          for (unsigned int j = i + 1; j < std::min(nc, i + 4); ++j)
            {
              const double value = uniform(generator) - 0.5;
              entries.emplace_back(2 * i, 2 * j, value);
              entries.emplace_back(2 * j, 2 * i, value);
            }
        }
      FrictionContactProblem problem;
      problem.n_contacts = nc;
      problem.W.resize(2 * nc, 2 * nc);
      problem.W.setFromTriplets(entries.begin(), entries.end());
      problem.rank_one = {{20.0, {0, 7, 11, 12, 13, 40, 41}}, {0.5, {2, 3, 30, 31, 99}}};
      problem.mu       = Eigen::VectorXd::Zero(nc);
      // q from a known solution: r > 0 on the closed contacts, u > 0 on the open ones
      const auto with_solution = [&](const Eigen::VectorXd &r, const Eigen::VectorXd &u) {
        FrictionContactProblem p = problem;
        p.q                      = Eigen::VectorXd::Zero(2 * nc);
        p.q                      = u - p.velocity(r);
        return p;
      };
      Eigen::VectorXd r_first = Eigen::VectorXd::Zero(2 * nc), u_first = r_first;
      for (unsigned int i = 0; i < nc; ++i)
        (uniform(generator) < 0.8 ? r_first : u_first)(2 * i) = 0.1 + uniform(generator);
      // the next: 6 closed contacts open and 6 open ones close (some on the walls)
      Eigen::VectorXd r_next = r_first, u_next = u_first;
      unsigned int    opened = 0, closed = 0;
      for (unsigned int i = 0; i < nc && (opened < 6 || closed < 6); i += 5)
        if (r_first(2 * i) > 0 && opened < 6)
          {
            std::swap(r_next(2 * i), u_next(2 * i));
            ++opened;
          }
        else if (u_first(2 * i) > 0 && closed < 6)
          {
            std::swap(r_next(2 * i), u_next(2 * i));
            ++closed;
          }
      ASSERT_EQ(opened + closed, 12u);
      const auto first = with_solution(r_first, u_first);
      const auto next  = with_solution(r_next, u_next);

      Eigen::VectorXd r, u;
      const auto      cold = ActiveSetSolver::solve(first, r, u, 1e-13);
      ASSERT_TRUE(cold.converged) << nc;
      EXPECT_LT((r - r_first).norm(), 1e-12 * r_first.norm()) << nc;
      const auto warm = ActiveSetSolver::solve(next, r, u, 1e-13);
      ASSERT_TRUE(warm.converged) << nc;
      EXPECT_LT((r - r_next).norm(), 1e-12 * r_next.norm()) << nc;
      EXPECT_LT(natural_map_error(next, r, next.velocity(r)), 1e-13);
      // more than one set, one factorisation: the others were updates
      EXPECT_GE(warm.iterations, 2u) << nc;
      EXPECT_EQ(warm.factorisations, 1u) << nc;
    }
}

// The frictionless active set method on random SPD problems with wall terms: the exact
// LCP solution (natural-map error at round-off, the same impulses as Lemke) in a few
// iterations, and the same by the primal method alone; with friction it declines.
TEST(ActiveSet, FrictionlessProblemsSolvedExactlyAsByLemke)
{
  std::mt19937                           generator(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  unsigned int                           most_iterations = 0;
  for (unsigned int trial = 0; trial < 20; ++trial)
    {
      const unsigned int     nc   = 40;
      const Eigen::MatrixXd  body = random_banded_spd(generator, 2 * nc, 7, 1.0);
      FrictionContactProblem problem;
      problem.n_contacts = nc;
      problem.W          = body.sparseView();
      problem.rank_one   = {{30.0, {0, 5, 9, 13, 20}}, {3.0, {2, 3, 30, 31}}};
      problem.q.resize(2 * nc);
      for (long i = 0; i < problem.q.size(); ++i)
        problem.q(i) = uniform(generator) - (i % 2 == 0 ? 0.2 : 0.0);
      problem.mu = Eigen::VectorXd::Zero(nc);

      Eigen::VectorXd r, u, r_lemke, u_lemke;
      const auto      result = ActiveSetSolver::solve(problem, r, u, 1e-12);
      ASSERT_TRUE(result.converged) << "trial " << trial;
      EXPECT_LT(result.error, 1e-12);
      EXPECT_LT(natural_map_error(problem, r, problem.dense_delassus() * r + problem.q),
                1e-12);
      ASSERT_TRUE(solve_contact_lemke(problem, r_lemke, u_lemke));
      EXPECT_LT((r - r_lemke).norm(), 1e-9 * (1 + r_lemke.norm())) << "trial " << trial;
      EXPECT_GT((r.array() > 0).count(), 0);
      EXPECT_LT((r.array() > 0).count(), long(nc)); // some open, some closed
      most_iterations = std::max(most_iterations, result.iterations);
      // a warm start from the answer: one iteration
      const auto again = ActiveSetSolver::solve(problem, r, u, 1e-12);
      EXPECT_TRUE(again.converged);
      EXPECT_EQ(again.iterations, 1u);
      // the primal method alone (max_iterations = 0), from r = 0: the same answer
      Eigen::VectorXd r_primal, u_primal;
      const auto primal = ActiveSetSolver::solve(problem, r_primal, u_primal, 1e-12, 0);
      ASSERT_TRUE(primal.converged) << "trial " << trial;
      EXPECT_EQ(primal.primal_iterations, primal.iterations);
      // (each of its sets differs from the last in a few contacts: updates)
      EXPECT_LT(primal.factorisations, primal.iterations);
      EXPECT_LT((r_primal - r_lemke).norm(), 1e-9 * (1 + r_lemke.norm()));
      // the proximal method on a definite N: the same answer
      Eigen::VectorXd r_proximal, u_proximal;
      const auto      proximal =
          ActiveSetSolver::solve(problem, r_proximal, u_proximal, 1e-12, 60, true);
      ASSERT_TRUE(proximal.converged) << "trial " << trial;
      EXPECT_EQ(proximal.primal_iterations, 0u) << "trial " << trial;
      EXPECT_LT((r_proximal - r_lemke).norm(), 1e-9 * (1 + r_lemke.norm()));
    }
  EXPECT_LE(most_iterations, 15u);
  // friction: not its problem
  FrictionContactProblem frictional;
  frictional.n_contacts = 1;
  frictional.W          = Eigen::MatrixXd::Identity(2, 2).sparseView();
  frictional.q          = Eigen::Vector2d(-1, 0.5);
  frictional.mu         = Eigen::VectorXd::Constant(1, 0.3);
  Eigen::VectorXd r, u;
  EXPECT_FALSE(ActiveSetSolver::solve(frictional, r, u, 1e-12).converged);
}

namespace
{
  /// 12 contacts, 5 of them on a light wall (rank-one term 1e3 against W ~ 2, pressed
  /// by its free flight): the NLGS converges slowly (6780 sweeps to 1e-10), its error
  /// falling all the way
  FrictionContactProblem
  slow_wall_problem()
  {
    std::mt19937                           generator(5);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    const std::vector<unsigned int>        on_wall{0, 2, 5, 7, 11};
    FrictionContactProblem                 problem;
    problem.n_contacts = 12;
    problem.W          = random_banded_spd(generator, 24, 5, 2.0).sparseView();
    problem.rank_one   = {{1e3, on_wall}};
    problem.q.resize(24);
    problem.mu = Eigen::VectorXd::Constant(12, 0.3);
    for (unsigned int i = 0; i < 12; ++i)
      {
        problem.q(2 * i)     = uniform(generator) - 0.3;
        problem.q(2 * i + 1) = uniform(generator);
      }
    for (const unsigned int i : on_wall)
      problem.q(2 * i) -= 1e3;
    return problem;
  }
} // namespace

// The progress window stops only solves whose error has stopped falling: a slow solve
// is the same to the bit with and without it, and one given too few sweeps runs to
// the last of them.
TEST(Nlgs, ProgressWindowLeavesASlowSolveAlone)
{
  const FrictionContactProblem problem = slow_wall_problem();
  NlgsSolver::Parameters       sweeps;
  sweeps.tolerance      = 1e-10;
  sweeps.max_iterations = 1000000;
  sweeps.check_interval = 10;
  Eigen::VectorXd r_plain, u_plain, r_window, u_window;
  const auto      plain = NlgsSolver(sweeps).solve(problem, r_plain, u_plain);
  ASSERT_TRUE(plain.converged);
  const unsigned int needed = plain.iterations;
  ASSERT_GT(needed, 2000u); // slow, as the test wants it

  sweeps.progress_window = 200;
  const auto windowed    = NlgsSolver(sweeps).solve(problem, r_window, u_window);
  EXPECT_TRUE(windowed.converged);
  EXPECT_FALSE(windowed.given_up);
  EXPECT_EQ(windowed.iterations, needed);
  EXPECT_EQ(r_window, r_plain);

  sweeps.max_iterations = needed / 4;
  Eigen::VectorXd r_short, u_short;
  const auto      short_of = NlgsSolver(sweeps).solve(problem, r_short, u_short);
  EXPECT_FALSE(short_of.converged);
  EXPECT_FALSE(short_of.given_up);
  EXPECT_EQ(short_of.iterations, needed / 4);
}

// A Delassus operator of 4 free nodes and 10 contacts between them (rank 8 of 20,
// mu = 0.8, tests/data): the NLGS wanders at an error of 0.1 and never converges; the
// progress window stops it where its lowest error has not fallen for the window.
TEST(Nlgs, ProgressWindowStopsAWanderingSolve)
{
  const FrictionContactProblem problem = read_fc2d(
      std::string(SOFTGRAIN_SOURCE_DIR) + "/tests/data/nlgs_stall_10_contacts.dat");
  ASSERT_EQ(problem.n_contacts, 10u);
  NlgsSolver::Parameters sweeps;
  sweeps.tolerance      = 1e-8;
  sweeps.max_iterations = 20000;
  sweeps.check_interval = 10;
  Eigen::VectorXd r, u;
  const auto      plain = NlgsSolver(sweeps).solve(problem, r, u);
  EXPECT_FALSE(plain.converged);
  EXPECT_EQ(plain.iterations, 20000u);
  EXPECT_GT(plain.error, 1e-2);

  sweeps.progress_window = 500;
  r.resize(0);
  const auto windowed = NlgsSolver(sweeps).solve(problem, r, u);
  EXPECT_FALSE(windowed.converged);
  EXPECT_TRUE(windowed.given_up);
  EXPECT_LE(windowed.iterations, 1500u);
  EXPECT_GE(windowed.iterations, 500u);
}
