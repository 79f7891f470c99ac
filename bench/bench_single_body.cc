// Single-body performance figures: for a disk mesh and k = 1..4, DoFs, assembly
// throughput, and factorisation / solve seconds per Newton iteration for Amesos (KLU),
// UMFPACK and CG + ML AMG. Usage: bench_single_body [refinement=4] [repeats=3]
#include <softgrain/analysis/manufactured_solution.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/body/body_meshes.h>
#include <softgrain/body/deformable_body.h>
#include <softgrain/solver/linear_solver.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <cstdio>
#include <cstdlib>

using namespace softgrain;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int               refinement = argc > 1 ? std::atoi(argv[1]) : 4;
  const unsigned int               repeats    = argc > 2 ? std::atoi(argv[2]) : 3;
  const auto law = NeoHookeanPlaneStrain::from_young_poisson(1.0, 0.4999);
  const ManufacturedDisplacement state_field(ManufacturedDisplacement::Field::isochoric,
                                             0.2);

  std::printf("# disk (hyper_ball, %u refinements), three-field, nu = 0.4999, a deformed "
              "state; times are means over %u repeats; CG to 1e-8 relative, max 5000 "
              "iterations (cg_its = -1: not reached)\n",
              refinement,
              repeats);
  std::printf("%2s %8s %10s %14s | %12s %12s | %12s %12s | %12s %12s %6s\n",
              "k",
              "dofs",
              "assembly_s",
              "assembly_dof/s",
              "klu_factor_s",
              "klu_solve_s",
              "umf_factor_s",
              "umf_solve_s",
              "amg_setup_s",
              "cg_solve_s",
              "cg_its");
  for (unsigned int k = 1; k <= 4; ++k)
    {
      FiniteElementParameters fe;
      fe.degree = k;
      DeformableBody<2> body(fe, law);
      body_meshes::disk(body.triangulation(), Point<2>(), 0.5, refinement);
      body.setup();
      VectorTools::interpolate(
          body.mapping(), body.dof_handler(), state_field, body.displacement());
      AffineConstraints<double> constraints;
      // clamp the boundary so that the system is definite
      VectorTools::interpolate_boundary_values(body.mapping(),
                                               body.dof_handler(),
                                               0,
                                               Functions::ZeroFunction<2>(2),
                                               constraints);
      constraints.close();
      Vector<double> rhs(body.n_dofs()), x(body.n_dofs());

      Timer timer;
      for (unsigned int r = 0; r < repeats; ++r)
        body.assemble(body.displacement(),
                      {},
                      0.0,
                      constraints,
                      &body.tangent_matrix(),
                      &rhs,
                      nullptr);
      const double assembly = timer.wall_time() / repeats;

      double                     times[3][2];
      int                        cg_iterations = 0;
      const LinearSolver::Method methods[3]    = {LinearSolver::Method::direct,
                                                  LinearSolver::Method::umfpack,
                                                  LinearSolver::Method::cg_amg};
      for (unsigned int m = 0; m < 3; ++m)
        {
          LinearSolver::Parameters p;
          p.method    = methods[m];
          p.tolerance = 1e-8; // what a Newton step needs, not round-off
          LinearSolver solver(p);
          if (methods[m] == LinearSolver::Method::cg_amg)
            {
              std::vector<std::vector<bool>> modes;
              DoFTools::extract_constant_modes(
                  body.dof_handler(), ComponentMask(2, true), modes);
              solver.set_constant_modes(modes);
            }
          double factor = 0, solve = 0;
          bool   failed = false;
          for (unsigned int r = 0; r < repeats && !failed; ++r)
            {
              timer.restart();
              solver.factorize(body.tangent_matrix());
              factor += timer.wall_time();
              timer.restart();
              try
                {
                  solver.solve(x, rhs);
                }
              catch (const SolverFailure &)
                {
                  failed = true; // reported as a negative iteration count
                }
              solve += timer.wall_time();
            }
          times[m][0] = factor / repeats;
          times[m][1] = solve / repeats;
          if (methods[m] == LinearSolver::Method::cg_amg)
            cg_iterations = failed ? -1 : int(solver.last_iterations());
        }
      std::printf(
          "%2u %8zu %10.4f %14.3e | %12.4f %12.5f | %12.4f %12.5f | %12.4f %12.5f %6d\n",
          k,
          body.n_dofs(),
          assembly,
          body.n_dofs() / assembly,
          times[0][0],
          times[0][1],
          times[1][0],
          times[1][1],
          times[2][0],
          times[2][1],
          cg_iterations);
    }
  return 0;
}
