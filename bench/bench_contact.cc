// Contact-layer performance figures.
//  1. The NLGS on the fc2d problems of ../shared/fc2d: sweeps, seconds and contacts per
//     second (contact updates / s) to the tolerance used by the tests.
//  2. The single-particle compression (pressure mode, a short programme of levels) for
//     k = 1..4: seconds per Moreau-Jean step, per contact solve, and for the whole run.
// Usage: bench_contact [fc2d folder=../shared/fc2d] [refinement=3] [levels=10]
#include <softgrain/contact/friction_contact_problem.h>
#include <softgrain/contact/nlgs_solver.h>
#include <softgrain/scene/scene.h>
#include <softgrain/scene/single_particle_scene.h>

#include <deal.II/base/mpi.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

using namespace softgrain;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string                        folder =
      argc > 1 ? argv[1] : std::string(SOFTGRAIN_SOURCE_DIR) + "/../shared/fc2d";
  const unsigned int refinement = argc > 2 ? std::atoi(argv[2]) : 3;
  const unsigned int n_levels   = argc > 3 ? std::atoi(argv[3]) : 10;

  std::printf(
      "# NLGS on fc2d problems (natural-map error of DESIGN.md), best of 3 runs\n");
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
          std::to_string(n_levels) + "\nend\n");
      SingleParticleScene scene(prm, nullptr);
      try
        {
          const auto   run   = scene.run_case(k, refinement);
          unsigned int steps = 0, newton = 0, solves = 0;
          double       contact = 0;
          for (const auto &level : run.levels)
            {
              steps += level.steps;
              newton += level.newton_iterations;
              solves += level.contact_solves;
              contact += level.contact_seconds;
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
