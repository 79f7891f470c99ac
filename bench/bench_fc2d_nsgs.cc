// softgrain's NLGS against Siconos' NSGS in C (libsiconos-numerics-dev: fc2d_driver with
// SICONOS_FRICTION_2D_NSGS on sparse-block storage, W's 2x2 blocks), in one process on
// the same fc2d files at the same tolerance: sweeps, natural-map error, seconds, seconds
// per sweep and their ratio (median of REPEATS solves each; start-up and reading not
// counted). Both stop on the same error (fc2d_compute_error's, the one natural_map_error
// computes), checked after every sweep, or after MAX_SWEEPS (default 200000). Then
// softgrain's semismooth Newton method (FrictionalActiveSetSolver) from r = 0 to the
// same error: linear systems, error, seconds, and NSGS's seconds over its.
// Usage: [REPEATS=5] [MAX_SWEEPS=200000] bench_fc2d_nsgs TOLERANCE FILE.dat [FILE ...]
#include <softgrain/contact/friction_contact_problem.h>
#include <softgrain/contact/frictional_active_set_solver.h>
#include <softgrain/contact/nlgs_solver.h>

#include <siconos/numerics/FrictionContactProblem.h>
#include <siconos/numerics/Friction_cst.h>
#include <siconos/numerics/NonSmoothDrivers.h>
#include <siconos/numerics/NumericsMatrix.h>
#include <siconos/numerics/SolverOptions.h>
#include <siconos/numerics/SparseBlockMatrix.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace
{
  double
  median(std::vector<double> values)
  {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
  }

  struct Figures
  {
    unsigned int sweeps  = 0;
    double       error   = 0;
    double       seconds = 0;
  };

  unsigned int
  max_sweeps()
  {
    return std::getenv("MAX_SWEEPS") ? std::atoi(std::getenv("MAX_SWEEPS")) : 200000;
  }

  /// median seconds of @p repeats calls of @p solve, which returns (iterations, error)
  template <typename Solve>
  Figures
  timed(const int repeats, const Solve &solve)
  {
    Figures             figures;
    std::vector<double> seconds;
    for (int k = 0; k < repeats; ++k)
      {
        const auto start                        = std::chrono::steady_clock::now();
        std::tie(figures.sweeps, figures.error) = solve();
        seconds.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                .count());
      }
    figures.seconds = median(seconds);
    return figures;
  }

  Figures
  softgrain_newton(const std::string &file, const double tolerance, const int repeats)
  {
    const softgrain::FrictionContactProblem problem = softgrain::read_fc2d(file);
    return timed(repeats, [&]() {
      Eigen::VectorXd r, u;
      const auto      result =
          softgrain::FrictionalActiveSetSolver::solve(problem, r, u, tolerance);
      return std::make_pair(result.iterations, result.error);
    });
  }

  Figures
  softgrain_nlgs(const std::string &file, const double tolerance, const int repeats)
  {
    const softgrain::FrictionContactProblem problem = softgrain::read_fc2d(file);
    softgrain::NlgsSolver::Parameters       parameters;
    parameters.tolerance      = tolerance;
    parameters.max_iterations = max_sweeps();
    const softgrain::NlgsSolver nlgs(parameters);
    return timed(repeats, [&]() {
      Eigen::VectorXd r, u;
      const auto      result = nlgs.solve(problem, r, u);
      return std::make_pair(result.iterations, result.error);
    });
  }

  Figures
  siconos_nsgs(const std::string &file, const double tolerance, const int repeats)
  {
    FrictionContactProblem *problem = frictionContact_new_from_filename(file.c_str());
    // W on sparse-block storage: 2x2 blocks, as NSGS reads them
    const int                    n   = problem->M->size0;
    SparseBlockStructuredMatrix *sbm = SBM_new();
    if (SBM_from_csparse(2, NM_csc(problem->M), sbm) != 0)
      {
        std::fprintf(stderr, "%s: no sparse-block form\n", file.c_str());
        std::exit(1);
      }
    NumericsMatrix *blocks = NM_new();
    NM_fill(blocks, NM_SPARSE_BLOCK, n, n, sbm);
    NumericsMatrix *given = problem->M;
    problem->M            = blocks;
    Figures             figures;
    std::vector<double> seconds;
    for (int k = 0; k < repeats; ++k)
      {
        std::vector<double> r(n, 0.0), u(n, 0.0);
        SolverOptions      *options = solver_options_create(SICONOS_FRICTION_2D_NSGS);
        options->dparam[SICONOS_DPARAM_TOL]      = tolerance;
        options->iparam[SICONOS_IPARAM_MAX_ITER] = max_sweeps();
        const auto start                         = std::chrono::steady_clock::now();
        fc2d_driver(problem, r.data(), u.data(), options);
        seconds.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                .count());
        figures.sweeps = options->iparam[SICONOS_IPARAM_ITER_DONE];
        figures.error  = options->dparam[SICONOS_DPARAM_RESIDU];
        solver_options_delete(options);
      }
    problem->M = given;
    NM_free(blocks);
    frictionContactProblem_free(problem);
    figures.seconds = median(seconds);
    return figures;
  }
} // namespace

int
main(int argc, char **argv)
{
  if (argc < 3)
    {
      std::fprintf(stderr, "usage: bench_fc2d_nsgs TOLERANCE FILE.dat [FILE.dat ...]\n");
      return 2;
    }
  const double tolerance = std::atof(argv[1]);
  const int    repeats   = std::getenv("REPEATS") ? std::atoi(std::getenv("REPEATS")) : 5;
  std::printf("%-42s %8s | %8s %9s %9s %10s | %8s %9s %9s %10s | %9s | %8s %9s %9s %9s\n",
              "problem",
              "tol",
              "sweeps",
              "error",
              "s",
              "s/sweep",
              "sweeps",
              "error",
              "s",
              "s/sweep",
              "per sweep",
              "systems",
              "error",
              "s",
              "NSGS/it");
  std::printf("%-42s %8s | %-40s | %-40s | %9s | %s\n",
              "",
              "",
              "softgrain NLGS",
              "Siconos NSGS (C, sparse blocks)",
              "NLGS/NSGS",
              "softgrain semismooth Newton");
  for (int a = 2; a < argc; ++a)
    {
      const std::string file     = argv[a];
      const Figures     mine     = softgrain_nlgs(file, tolerance, repeats);
      const Figures     peer     = siconos_nsgs(file, tolerance, repeats);
      const Figures     newton   = softgrain_newton(file, tolerance, repeats);
      const double      mine_per = mine.seconds / std::max(mine.sweeps, 1u);
      const double      peer_per = peer.seconds / std::max(peer.sweeps, 1u);
      std::printf(
          "%-42s %8.0e | %8u %9.2e %9.4f %10.3e | %8u %9.2e %9.4f %10.3e | %9.2f | "
          "%8u %9.2e %9.4f %9.1f\n",
          file.substr(file.find_last_of('/') + 1).c_str(),
          tolerance,
          mine.sweeps,
          mine.error,
          mine.seconds,
          mine_per,
          peer.sweeps,
          peer.error,
          peer.seconds,
          peer_per,
          mine_per / peer_per,
          newton.sweeps,
          newton.error,
          newton.seconds,
          peer.seconds / newton.seconds);
    }
}
