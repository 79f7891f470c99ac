// Compression performance per level against the number of particles: for N_p = 16, 64,
// 256, 1024 the isotropic compression scene of a prm file (default
// prm/isotropic_compression.prm), run from its geometric deposit through the first
// levels of its pressure programme, as `softgrain FILE.prm` runs them (nothing is
// written). One row per level: P/E, phi, node contacts, steps (and cut steps), wall
// seconds, seconds per step and per particle-step, the share of body steps that
// factorised their iteration matrix, the share of the phases (per-body work summed
// over bodies: assembly, factorisation, condensation; then detection and the contact
// solve), the peak memory so far, and the contact solves per step (a repeated or cut
// attempt solves again), the active set's factorisations per solve and the contact
// seconds per solve; then one row for all levels. Below 64 disks the
// deposit starts at a solid fraction of at most 0.6 (a denser one cannot be placed).
// Level 1 is the creep from the deposit to the jammed state, the dearest level of a run.
// Usage: bench_compression [levels=3] [threads=0 (all)] [N_p list=16,64,256,1024]
// [prm=prm/isotropic_compression.prm]
#include "bench_helpers.h"

#include <softgrain/base/exceptions.h>
#include <softgrain/scene/isotropic_compression_scene.h>
#include <softgrain/scene/pressure_programme.h>
#include <softgrain/scene/scene.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace softgrain;

namespace
{
  /// one row of the table: a level, or the sum of the levels
  struct Row
  {
    unsigned int steps = 0, cuts = 0, node_contacts = 0;
    double       seconds = 0;
    StepWork     work;
  };

  void
  print_row(const char        *level,
            const double       P_over_E,
            const double       phi,
            const unsigned int n_particles,
            const Row         &r)
  {
    const double body_steps = double(n_particles) * (r.steps + r.cuts);
    const double solves     = std::max(1.0, double(r.work.contact_solves));
    std::printf(
        "%6u %5s %9.3e %7.4f %8u %6u %5u %9.2f %8.4f %9.3e %6.1f |%s %8.0f | %9.3f "
        "%10.3f %11.4f\n",
        n_particles,
        level,
        P_over_E,
        phi,
        r.node_contacts,
        r.steps,
        r.cuts,
        r.seconds,
        r.seconds / r.steps,
        r.seconds / (double(r.steps) * n_particles),
        100 * r.work.body_factorisations / body_steps,
        bench::phase_shares(r.work, 6).c_str(),
        bench::peak_memory_mb(),
        r.work.contact_solves / std::max(1.0, double(r.steps)),
        r.work.active_set_factorisations / solves,
        r.work.contact_seconds / solves);
    std::fflush(stdout);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  try
    {
      const unsigned int              n_levels = argc > 1 ? std::atoi(argv[1]) : 3;
      const unsigned int              threads  = argc > 2 ? std::atoi(argv[2]) : 0;
      const std::vector<unsigned int> sizes =
          bench::parse_sizes(argc > 3 ? argv[3] : "16,64,256,1024");
      const std::string file =
          argc > 4 ? argv[4]
                   : std::string(SOFTGRAIN_SOURCE_DIR) + "/prm/isotropic_compression.prm";
      if (n_levels == 0)
        throw InputError("the number of levels must be positive");

      dealii::ParameterHandler prm;
      scenes::read_parameter_file(prm, file);
      if (prm.get("Scene") != "isotropic_compression")
        throw InputError(file + ": Scene must be isotropic_compression");

      // the first levels of the file's programme, as an explicit list
      PressureProgramme programme;
      programme.parse(prm);
      if (n_levels > programme.levels.size())
        throw InputError(std::to_string(n_levels) + " levels asked, the programme has " +
                         std::to_string(programme.levels.size()));
      std::ostringstream levels;
      levels.precision(17);
      for (unsigned int l = 0; l < n_levels; ++l)
        levels << (l > 0 ? "," : "") << programme.levels[l];
      prm.enter_subsection("Pressure programme");
      prm.set("Levels", levels.str());
      prm.leave_subsection();
      prm.enter_subsection("Sample");
      const double initial_phi = prm.get_double("Initial solid fraction");
      prm.leave_subsection();
      prm.enter_subsection("Parallel");
      prm.set("Threads", std::to_string(threads));
      prm.leave_subsection();

      std::printf("# %s: the first %u levels from the deposit (P/E %.3e to %.3e), %u "
                  "threads\n",
                  file.c_str(),
                  n_levels,
                  programme.levels.front(),
                  programme.levels[n_levels - 1],
                  threads == 0 ? dealii::MultithreadInfo::n_cores() : threads);
      std::printf("%6s %5s %9s %7s %8s %6s %5s %9s %8s %9s %6s | %6s %6s %6s %6s %6s "
                  "%8s | %9s %10s %11s\n",
                  "N_p",
                  "level",
                  "P/E",
                  "phi",
                  "contacts",
                  "steps",
                  "cuts",
                  "seconds",
                  "s/step",
                  "s/(N*st)",
                  "fact%",
                  "assem%",
                  "fact%",
                  "cond%",
                  "det%",
                  "cont%",
                  "peak_MB",
                  "solves/st",
                  "fact/solve",
                  "s/solve");
      for (const unsigned int n : sizes)
        {
          prm.enter_subsection("Sample");
          prm.set("Number of particles", std::to_string(n));
          // the deposit of few disks is loose (bench_assembly's choice too)
          prm.set("Initial solid fraction",
                  n < 64 ? std::min(initial_phi, 0.6) : initial_phi);
          prm.leave_subsection();
          IsotropicCompressionScene scene(prm, nullptr);
          const auto                rows = scene.compress(false);
          Row                       total;
          for (std::size_t l = 0; l < rows.size(); ++l)
            {
              const auto &r = rows[l];
              const Row   row{
                  r.run.steps, r.run.cuts, r.node_contacts, r.seconds, r.run.work};
              print_row(std::to_string(l + 1).c_str(), r.P_over_E, r.phi, n, row);
              total.steps += row.steps;
              total.cuts += row.cuts;
              total.seconds += row.seconds;
              total.work += row.work;
            }
          total.node_contacts = rows.back().node_contacts;
          print_row("all", rows.back().P_over_E, rows.back().phi, n, total);
        }
    }
  catch (const std::exception &exc)
    {
      std::cerr << "bench_compression: " << exc.what() << std::endl;
      return 1;
    }
  return 0;
}
