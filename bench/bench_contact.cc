// Contact-layer performance figures.
//  1. The NLGS on the fc2d problems of SOFTGRAIN_FC2D_DIR: sweeps, seconds and contacts
//  per
//     second (contact updates / s) to the tolerance used by the tests.
//  2. The frictionless active set on synthetic dense packings up to the size of the
//     N_p = 256 compression near P/E = 0.5 (G x G bodies on a triangular lattice, 8
//     node contacts per neighbour pair, a dense random SPD compliance block per body,
//     ~87 % of the contacts active in the exact solution): seconds and factorisations
//     of ActiveSetSolver::solve from a cold start, and one factorisation of the whole
//     normal block by Eigen's simplicial LDL^T against CHOLMOD's supernodal LL^T (the
//     size from which the solver uses CHOLMOD comes from this table); then, up to
//     23560 contacts, CHOLMOD's factorisation against solves with its factor, beside
//     the budget of new columns that the solver derives from its cost model.
//  3. The single-particle compression (pressure mode, a short programme of levels) for
//     k = 1..4: seconds per Moreau-Jean step, per contact solve, and for the whole run.
// Usage: bench_contact [fc2d folder=SOFTGRAIN_FC2D_DIR] [refinement=3] [levels=10]
#include <softgrain/base/blas_threads.h>
#include <softgrain/contact/active_set_factorisation.h>
#include <softgrain/contact/active_set_solver.h>
#include <softgrain/contact/friction_contact_problem.h>
#include <softgrain/contact/nlgs_solver.h>
#include <softgrain/scene/scene.h>
#include <softgrain/scene/single_particle_scene.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

using namespace softgrain;

namespace
{
  /// A synthetic dense packing: G x G bodies on a triangular lattice, 8 node contacts
  /// per neighbour pair, a dense random SPD compliance block per body, q from a known
  /// solution @p r_exact with ~87 % of the contacts loaded
  FrictionContactProblem
  synthetic_packing(const unsigned int G, std::mt19937 &random, Eigen::VectorXd &r_exact)
  {
    const unsigned int                     per_pair = 8;
    std::vector<std::vector<unsigned int>> on_body(G * G);
    unsigned int                           nc  = 0;
    const auto                             add = [&](unsigned int a, unsigned int b) {
      for (unsigned int k = 0; k < per_pair; ++k, ++nc)
        {
          on_body[a].push_back(nc);
          on_body[b].push_back(nc);
        }
    };
    for (unsigned int i = 0; i < G; ++i)
      for (unsigned int j = 0; j < G; ++j)
        {
          const unsigned int b = i * G + j;
          if (j + 1 < G)
            add(b, b + 1);
          if (i + 1 < G)
            add(b, b + G);
          if (i + 1 < G && j + 1 < G)
            add(b, b + G + 1);
        }
    std::uniform_real_distribution<double> uniform(0, 1);
    std::vector<Eigen::Triplet<double>>    entries;
    for (const auto &list : on_body)
      {
        const long            m = list.size();
        const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(m, m, [&]() {
          return 2 * uniform(random) - 1;
        });
        const Eigen::MatrixXd block =
            B * B.transpose() / m + 0.1 * Eigen::MatrixXd::Identity(m, m);
        for (long a = 0; a < m; ++a)
          for (long b = 0; b < m; ++b)
            {
              entries.emplace_back(2 * list[a], 2 * list[b], block(a, b));
              if (a == b)
                entries.emplace_back(2 * list[a] + 1, 2 * list[a] + 1, 1.0);
            }
      }
    FrictionContactProblem problem;
    problem.n_contacts = nc;
    problem.W.resize(2 * nc, 2 * nc);
    problem.W.setFromTriplets(entries.begin(), entries.end());
    problem.mu = Eigen::VectorXd::Zero(nc);
    // q from a known solution: r* > 0 on the active contacts, u* > 0 on the others
    r_exact                 = Eigen::VectorXd::Zero(2 * nc);
    Eigen::VectorXd u_exact = r_exact;
    for (unsigned int i = 0; i < nc; ++i)
      (uniform(random) < 0.87 ? r_exact : u_exact)(2 * i) = 0.1 + uniform(random);
    problem.q = u_exact - problem.W * r_exact;
    return problem;
  }

  /// W's normal rows and columns (with @p lower_only, their lower triangle, as the
  /// solver hands it to CHOLMOD)
  Eigen::SparseMatrix<double>
  normal_block(const FrictionContactProblem &problem, const bool lower_only)
  {
    const unsigned int                  nc = problem.n_contacts;
    std::vector<Eigen::Triplet<double>> normal;
    for (unsigned int i = 0; i < nc; ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(problem.W,
                                                                          2 * i);
           it;
           ++it)
        if (it.col() % 2 == 0 && (!lower_only || it.col() / 2 >= long(i)))
          normal.emplace_back(it.col() / 2, i, it.value());
    Eigen::SparseMatrix<double> S(nc, nc);
    S.setFromTriplets(normal.begin(), normal.end());
    return S;
  }

  FrictionContactProblem
  synthetic_packing(const unsigned int G)
  {
    std::mt19937    random(1);
    Eigen::VectorXd r_exact;
    return synthetic_packing(G, random, r_exact);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string  folder     = argc > 1 ? argv[1] : std::string(SOFTGRAIN_FC2D_DIR);
  const unsigned int refinement = argc > 2 ? std::atoi(argv[2]) : 3;
  const unsigned int n_levels   = argc > 3 ? std::atoi(argv[3]) : 10;

  std::printf(
      "# NLGS on fc2d problems (natural-map error, doc/contact.md), best of 3 runs\n");
  std::printf("%-44s %8s %10s %8s %12s %12s %14s\n",
              "problem",
              "contacts",
              "tolerance",
              "sweeps",
              "error",
              "seconds",
              "contacts/s");
  const std::pair<const char *, double> problems[] = {
      {"FC2D_SliderCrankLagrangian00000.dat", 1e-10},
      {"fc2d_granularflowonwall_00667_00000.dat", 1e-10},
      {"fc2d_granularflowonwall_02020_00213.dat", 1e-6}};
  for (const auto &[name, tolerance] : problems)
    {
      const std::string path = folder + "/" + name;
      if (!std::filesystem::exists(path))
        {
          std::printf("%-44s absent\n", name);
          continue;
        }
      const auto             problem = read_fc2d(path);
      NlgsSolver::Parameters parameters;
      parameters.tolerance      = tolerance;
      parameters.max_iterations = 100000;
      NlgsSolver::Result best;
      best.seconds = 1e300;
      for (int repeat = 0; repeat < 3; ++repeat)
        {
          Eigen::VectorXd r, u;
          const auto      result = NlgsSolver(parameters).solve(problem, r, u);
          if (result.seconds < best.seconds)
            best = result;
        }
      std::printf("%-44s %8u %10.0e %8u %12.3e %12.4e %14.4e\n",
                  name,
                  problem.n_contacts,
                  tolerance,
                  best.iterations,
                  best.error,
                  best.seconds,
                  double(problem.n_contacts) * best.iterations / best.seconds);
    }

  std::printf(
      "\n# frictionless active set, synthetic packings of G x G bodies, best of 3 "
      "runs: sets solved, factorisations, error, distance to the known solution "
      "and time from r = 0; the same for the next problem (q perturbed by 30 %%) from "
      "this "
      "solution; one factorisation of the whole normal block S (ordering included) "
      "by Eigen's simplicial LDL^T and by CHOLMOD's supernodal LL^T\n");
  std::printf("%4s %8s %10s %6s %8s %12s %12s %12s %6s %8s %12s %14s %14s\n",
              "G",
              "contacts",
              "nnz(S)",
              "sets",
              "factors",
              "error",
              "|r-r*|/|r*|",
              "solve_s",
              "sets",
              "factors",
              "warm_s",
              "simplicial_s",
              "supernodal_s");
  for (const unsigned int G : {6u, 8u, 10u, 12u, 16u})
    {
      std::mt19937                           random(1);
      std::uniform_real_distribution<double> uniform(0, 1);
      Eigen::VectorXd                        r_exact;
      const FrictionContactProblem problem = synthetic_packing(G, random, r_exact);
      const unsigned int           nc      = problem.n_contacts;
      ActiveSetSolver::Result      best;
      double                       seconds = 1e300, difference = 0;
      for (int repeat = 0; repeat < 3; ++repeat)
        {
          Eigen::VectorXd r, u;
          dealii::Timer   timer;
          const auto      result = ActiveSetSolver::solve(problem, r, u, 1e-10);
          if (timer.wall_time() < seconds)
            {
              seconds    = timer.wall_time();
              best       = result;
              difference = (r - r_exact).norm() / r_exact.norm();
            }
        }
      // the next step's problem: q perturbed by 30 % of its size, solved from this
      // answer (the integrator's warm start); most of the set stays, a few contacts
      // change, which the factorisation's updates take
      FrictionContactProblem next = problem;
      for (unsigned int i = 0; i < nc; ++i)
        next.q(2 * i) += 0.3 * std::abs(problem.q(2 * i)) * (2 * uniform(random) - 1);
      ActiveSetSolver::Result warm;
      double                  warm_seconds = 1e300;
      for (int repeat = 0; repeat < 3; ++repeat)
        {
          Eigen::VectorXd r = r_exact, u;
          dealii::Timer   timer;
          warm         = ActiveSetSolver::solve(next, r, u, 1e-10);
          warm_seconds = std::min(warm_seconds, timer.wall_time());
          if (!warm.converged)
            std::printf("# G = %u: the warm solve did not converge (error %.3e)\n",
                        G,
                        warm.error);
        }
      const Eigen::SparseMatrix<double> S = normal_block(problem, false);
      use_single_threaded_numerics(); // as in the solver (it did it already)
      double simplicial = 1e300, supernodal = 1e300;
      for (int repeat = 0; repeat < 3; ++repeat)
        {
          dealii::Timer                                      timer;
          Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(S);
          simplicial = std::min(simplicial, timer.wall_time());
          timer.restart();
          Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt;
          ActiveSetFactorisation::set_supernodal_options(llt.cholmod());
          llt.compute(S);
          supernodal = std::min(supernodal, timer.wall_time());
        }
      std::printf(
          "%4u %8u %10ld %6u %8u %12.3e %12.3e %12.4f %6u %8u %12.4f %14.4f %14.4f\n",
          G,
          nc,
          long(S.nonZeros()),
          best.iterations,
          best.factorisations,
          best.error,
          difference,
          seconds,
          warm.iterations,
          warm.factorisations,
          warm_seconds,
          simplicial,
          supernodal);
    }

  std::printf(
      "\n# when a set becomes a new base: one supernodal factorisation of the normal "
      "block of a synthetic packing (analysis included, best of 3) against solves with "
      "its factor in blocks of 10 and 100 columns; 'ratio' is the factorisation's "
      "seconds over those of one column (blocks of 10 and 100), 'model' the budget of "
      "new columns the solver derives from fl, nnz and lnz "
      "(ActiveSetFactorisation::supernodal_solves_per_factorisation)\n");
  std::printf("%4s %8s %10s %10s %10s %12s %12s %12s %8s %8s %8s\n",
              "G",
              "contacts",
              "nnz_lower",
              "fl",
              "lnz",
              "factor_s",
              "column10_s",
              "column100_s",
              "ratio10",
              "ratio100",
              "model");
  for (const unsigned int G : {8u, 12u, 16u, 24u, 32u})
    {
      const FrictionContactProblem      problem  = synthetic_packing(G);
      const unsigned int                nc       = problem.n_contacts;
      const Eigen::SparseMatrix<double> S        = normal_block(problem, true);
      double                            factor_s = 1e300, fl = 0, lnz = 0;
      Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt;
      for (int repeat = 0; repeat < 3; ++repeat)
        {
          ActiveSetFactorisation::set_supernodal_options(llt.cholmod());
          dealii::Timer timer;
          llt.compute(S);
          factor_s = std::min(factor_s, timer.wall_time());
          fl       = llt.cholmod().fl;
          lnz      = llt.cholmod().lnz;
        }
      double column_s[2] = {1e300, 1e300};
      for (int b = 0; b < 2; ++b)
        for (int repeat = 0; repeat < 3; ++repeat)
          {
            const long            k = b == 0 ? 10 : 100;
            const Eigen::MatrixXd V = Eigen::MatrixXd::Random(nc, k);
            dealii::Timer         timer;
            const Eigen::MatrixXd X = llt.solve(V);
            column_s[b]             = std::min(column_s[b], timer.wall_time() / k);
          }
      std::printf("%4u %8u %10ld %10.3e %10.3e %12.4f %12.3e %12.3e %8.0f %8.0f %8.0f\n",
                  G,
                  nc,
                  long(S.nonZeros()),
                  fl,
                  lnz,
                  factor_s,
                  column_s[0],
                  column_s[1],
                  factor_s / column_s[0],
                  factor_s / column_s[1],
                  ActiveSetFactorisation::supernodal_solves_per_factorisation(
                      fl, double(S.nonZeros()), lnz));
    }

  std::printf(
      "\n# single particle, pressure mode, Q_k three-field, refinement %u, %u levels "
      "P/E 1e-4 .. 0.5 (prm/single_particle.prm)\n",
      refinement,
      n_levels);
  std::printf("%2s %8s %8s %8s %10s %12s %14s %12s\n",
              "k",
              "dofs",
              "steps",
              "newton",
              "solves",
              "s/step",
              "s/contact_solve",
              "total_s");
  std::filesystem::current_path(SOFTGRAIN_SOURCE_DIR);
  for (unsigned int k = 1; k <= 4; ++k)
    {
      dealii::ParameterHandler prm;
      scenes::declare_parameters(prm);
      prm.parse_input("prm/single_particle.prm", "", false, false);
      prm.parse_input_from_string(
          "subsection Pressure programme\n set Number of levels = " +
          std::to_string(n_levels) +
          "\nend\n"
          "subsection Mesh\n set Boundary refinements = 0\nend\n");
      SingleParticleScene scene(prm, nullptr);
      try
        {
          const auto   run   = scene.run_case(k, refinement);
          unsigned int steps = 0, newton = 0, solves = 0;
          double       contact = 0;
          for (const auto &level : run.levels)
            {
              steps += level.run.steps;
              newton += level.run.newton_iterations;
              solves += level.run.work.contact_solves;
              contact += level.run.work.contact_seconds;
            }
          std::printf("%2u %8zu %8u %8u %10u %12.4e %14.4e %12.3f\n",
                      k,
                      run.dofs,
                      steps,
                      newton,
                      solves,
                      run.total_seconds / steps,
                      contact / std::max(1u, solves),
                      run.total_seconds);
        }
      catch (const std::exception &error)
        {
          std::printf("%2u failed: %s\n", k, error.what());
        }
    }
  return 0;
}
