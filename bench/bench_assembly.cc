// Assembly performance against the number of particles: for N_p = 16, 64, 256, 1024
// (Q2, 20 cells per disk, the sample and solver settings of
// prm/isotropic_compression.prm: linearly implicit steps, Lemke / active set / NLGS) a
// fixed number of Moreau-Jean steps under P/E = 1e-3 from the geometric deposit, and per
// step: wall seconds, the share of the phases (per-body work summed over bodies:
// assembly, factorisation, condensation; then detection and the contact solve),
// candidates, loaded contacts, Newton iterations, NLGS sweeps and active-set iterations;
// then the peak memory. Usage: bench_assembly [steps=20] [threads=0 (all)] [N_p
// list=16,64,256,1024]
#include "bench_helpers.h"

#include <softgrain/body/body_meshes.h>
#include <softgrain/body/deformable_body.h>
#include <softgrain/scene/box_walls.h>
#include <softgrain/scene/disk_packing.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

using namespace softgrain;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int                       n_steps = argc > 1 ? std::atoi(argv[1]) : 20;
  const unsigned int                       threads = argc > 2 ? std::atoi(argv[2]) : 0;
  const std::vector<unsigned int>          sizes =
      bench::parse_sizes(argc > 3 ? argv[3] : "16,64,256,1024");
  dealii::MultithreadInfo::set_thread_limit(
      threads == 0 ? dealii::numbers::invalid_unsigned_int : threads);
  std::printf("# %u Moreau-Jean steps at P/E = 1e-3 from the deposit, Q2 refinement 1, "
              "%u threads\n",
              n_steps,
              dealii::MultithreadInfo::n_threads());
  std::printf("%6s %8s %10s %9s %8s %7s %7s %7s %8s | %7s %7s %7s %7s %7s %9s\n",
              "N_p",
              "DoFs",
              "candidates",
              "contacts",
              "s/step",
              "newton",
              "sweeps",
              "aset",
              "setup_s",
              "assem%",
              "fact%",
              "cond%",
              "detect%",
              "nlgs%",
              "peak_MB");

  NeoHookeanPlaneStrain::Parameters material;
  material.young_modulus      = 1;
  material.poisson_ratio      = 0.4999;
  const auto              law = NeoHookeanPlaneStrain::from_parameters(material);
  FiniteElementParameters fe;
  fe.degree = 2;
  MoreauJeanIntegrator::Parameters time;
  time.mass_damping     = 0.1;
  time.newton_tolerance = 1e-8;
  // as prm/isotropic_compression.prm
  time.alert_distance    = 0.01;
  time.linearly_implicit = true;
  time.max_mass_shift    = 1e4;
  ContactSolver::Parameters contact;
  contact.tolerance           = 1e-6;
  contact.nlgs.max_iterations = 20000;
  contact.nlgs.check_interval = 10;
  BodyContact::Parameters body_contact;
  body_contact.enabled = true;

  for (const unsigned int n : sizes)
    {
      dealii::Timer setup;
      const auto    diameters = random_diameters(n, 1.5, 1);
      double        area      = 0;
      for (const double d : diameters)
        area += M_PI * d * d / 4;
      const double side  = std::sqrt(area / (n < 64 ? 0.6 : 0.7));
      const auto   disks = deposit_disks(diameters, side);
      std::vector<std::unique_ptr<DeformableBody<2>>> bodies;
      std::vector<DeformableBody<2> *>                pointers;
      std::size_t                                     dofs = 0;
      for (const auto &disk : disks)
        {
          bodies.push_back(std::make_unique<DeformableBody<2>>(fe, law));
          body_meshes::disk(
              bodies.back()->triangulation(), disk.centre, 0.5 * disk.diameter, 1);
          bodies.back()->setup();
          pointers.push_back(bodies.back().get());
          dofs += bodies.back()->n_dofs();
        }
      WallParameters wall_parameters;
      wall_parameters.mode = RigidWall::Mode::pressure;
      wall_parameters.mass = 0.01;
      BoxWalls walls(wall_parameters, 0, side, 0, side);
      walls.set_pressure(1e-3);
      MoreauJeanIntegrator integrator(
          pointers, walls.walls(), 1.0, time, contact, body_contact, 1.0);
      const double setup_seconds = setup.wall_time();

      StepWork      total;
      unsigned int  newton = 0, done = 0, candidates = 0, contacts = 0;
      dealii::Timer timer;
      double        h = 2;
      while (done < n_steps)
        {
          const auto r = integrator.step(h);
          if (!r.converged)
            {
              h /= 2;
              continue;
            }
          ++done;
          total += r.work;
          newton += r.newton_iterations;
          candidates = r.candidates;
          contacts   = r.active_contacts;
          walls.update_lengths();
          h = std::min(2.0, 1.5 * h);
        }
      const double seconds = timer.wall_time();
      // per-body phases are summed over bodies: shares of their total with the serial
      // ones
      std::printf("%6u %8zu %10u %9u %8.4f %7.2f %7.0f %7.1f %8.2f |%s %9.0f\n",
                  n,
                  dofs,
                  candidates,
                  contacts,
                  seconds / n_steps,
                  double(newton) / n_steps,
                  double(total.nlgs_sweeps) / n_steps,
                  double(total.active_set_iterations) / n_steps,
                  setup_seconds,
                  bench::phase_shares(total, 7).c_str(),
                  bench::peak_memory_mb());
      std::fflush(stdout);
    }
  return 0;
}
