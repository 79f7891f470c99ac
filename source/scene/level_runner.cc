#include <softgrain/base/exceptions.h>
#include <softgrain/base/interruption.h>
#include <softgrain/scene/level_runner.h>

#include <deal.II/base/timer.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace softgrain
{
  std::vector<ContactForce>
  contact_forces(const MoreauJeanIntegrator &integrator)
  {
    std::vector<ContactForce> forces;
    for (const auto &c : integrator.contacts())
      {
        const Tensor<1, 2> t({-c.normal[1], c.normal[0]});
        ContactForce       f;
        f.body  = c.body;
        f.other = c.wall >= 0 ? -1 - c.wall : static_cast<int>(c.other);
        f.force = c.force(0) * c.normal + c.force(1) * t;
        f.point = c.point;
        forces.push_back(f);
      }
    return forces;
  }

  LevelRunner::LevelRunner(MoreauJeanIntegrator       &integrator_,
                           BoxWalls                   &walls_,
                           const EquilibriumCriterion &criterion_,
                           TimeStepController         &time_steps_,
                           const double                young_modulus,
                           const double                length_scale_,
                           GranularMeasure             granular_,
                           const unsigned int          progress_interval_,
                           std::ostream               *log_)
      : integrator(integrator_)
      , walls(walls_)
      , criterion(criterion_)
      , time_steps(time_steps_)
      , E(young_modulus)
      , length_scale(length_scale_)
      , granular(std::move(granular_))
      , progress_interval(progress_interval_)
      , log(log_)
  {
    if (criterion.granular_tolerance > 0 && !granular)
      throw InputError("Equilibrium/Granular pressure tolerance needs a granular "
                       "measure, which this scene does not provide");
  }

  LevelRunner::Statistics
  LevelRunner::run(const unsigned int  index,
                   const double        previous,
                   const double        target,
                   const BetweenSteps &between_steps)
  {
    dealii::Timer timer;
    if (!resumed)
      {
        level = Statistics();
        time_steps.start_level();
        stage = previous;
        test.reset();
      }
    resumed                          = false;
    const double seconds_before      = level.seconds;
    const bool   pressure_controlled = walls.pressure_controlled();
    do
      {
        if (!test)
          {
            // a new stage (a level resumed in the middle goes on with its own)
            stage = pressure_controlled ? std::min(target, max_stage_ratio * stage) : 0.0;
            walls.set_pressure(stage * E);
            test.emplace(criterion, walls, length_scale, time_steps.nominal_step());
          }
        bool balanced = false;
        while (!balanced)
          {
            // between two steps: the step before is finished, its state consistent
            level.seconds = seconds_before + timer.wall_time();
            if (between_steps)
              between_steps();
            if (interruption::requested())
              interruption::stop_if_requested("level " + std::to_string(index + 1) +
                                              ", after " + std::to_string(level.steps) +
                                              " of its steps");
            if (level.steps >= criterion.max_steps)
              throw SolverFailure("level " + std::to_string(index + 1) + " (P/E = " +
                                  std::to_string(target) + ") not in equilibrium after " +
                                  std::to_string(criterion.max_steps) + " steps");
            const double h      = time_steps.step();
            const auto   report = integrator.step(h);
            level.work += report.work;
            if (!report.converged)
              {
                ++level.cuts;
                const bool cut = time_steps.cut();
                if (log)
                  *log << "    cut: step of " << h << " s failed (" << report.failure
                       << "); retrying with " << time_steps.step() << " s" << std::endl;
                if (!cut)
                  throw SolverFailure("time step below the minimum at level " +
                                      std::to_string(index + 1) + ": " + report.failure);
                continue;
              }
            ++level.steps;
            level.mass_shifts += report.mass_shifts;
            level.newton_iterations += report.newton_iterations;
            level.nlgs_sweeps += report.work.nlgs_sweeps;
            level.max_nlgs_error = std::max(level.max_nlgs_error, report.nlgs_error);
            level.max_penetration =
                std::max(level.max_penetration, report.max_penetration);
            level.last = report;
            walls.update_lengths();
            time_steps.accepted();
            balanced = test->walls_at_rest(walls, integrator.wall_contact_forces(), h);
            // the interior too: at rest, its stress is the walls'
            if (balanced && stage == target && criterion.granular_tolerance > 0)
              {
                const double walls_pressure =
                    walls.contact_pressure(integrator.wall_contact_forces());
                balanced = std::abs(granular().pressure * E - walls_pressure) <=
                           criterion.granular_tolerance * walls_pressure;
                if (!balanced)
                  ++level.granular_rejections;
              }
            if (log && progress_interval > 0 && level.steps % progress_interval == 0)
              print_progress(index, level, report, *test);
          }
        test.reset();
      }
    while (stage < target);
    level.seconds = seconds_before + timer.wall_time();
    return level;
  }

  void
  LevelRunner::print_progress(const unsigned int     index,
                              const Statistics      &level,
                              const StepReport      &report,
                              const EquilibriumTest &test) const
  {
    const StepWork &work = level.work;
    *log << "    level " << index + 1 << " step " << level.steps << ": h "
         << time_steps.step() << ", wall force imbalance " << test.imbalance()
         << ", box size change " << test.motion() << " d (box "
         << walls.width() / length_scale << " x " << walls.height() / length_scale
         << " d), kinetic energy " << report.kinetic_energy << " (largest "
         << report.max_body_kinetic_energy << ", body " << report.most_kinetic_body
         << "), min det F " << report.min_J << ", penetration "
         << report.max_penetration / length_scale << " d (body " << report.deepest_body
         << "), contacts " << report.active_contacts << "/" << report.candidates
         << "; seconds so far: assembly " << work.assembly_seconds << ", factorisation "
         << work.factorisation_seconds << ", condensation " << work.condensation_seconds
         << ", detection " << work.detection_seconds << ", contact "
         << work.contact_seconds << ", nlgs sweeps " << level.nlgs_sweeps
         << ", contact solves " << work.contact_solves << " (active set: sets "
         << work.active_set_iterations << ", primal " << work.primal_iterations
         << ", factorisations " << work.active_set_factorisations
         << "), body factorisations " << work.body_factorisations << std::endl;
  }
} // namespace softgrain
