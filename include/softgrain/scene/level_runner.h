#pragma once

#include <softgrain/analysis/granular_stress.h>
#include <softgrain/scene/box_walls.h>
#include <softgrain/scene/equilibrium_criterion.h>
#include <softgrain/scene/time_step_controller.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <functional>
#include <iosfwd>
#include <optional>

namespace softgrain
{
  /// The forces of the integrator's loaded contacts as the granular stress takes them:
  /// on the contact's body, from its other body or wall (other < 0), at its node.
  std::vector<ContactForce>
  contact_forces(const MoreauJeanIntegrator &integrator);

  /// The level loop shared by the contact scenes: a level's pressure is raised in
  /// stages of at most 'max_stage_ratio' x (a sudden jump throws the assembly
  /// dynamically and makes steps fail), and each stage is stepped until it is in
  /// equilibrium (EquilibriumTest; at the level's own pressure also the granular
  /// pressure), cutting the step where one fails (TimeStepController).
  class LevelRunner
  {
  public:
    /// A level's pressure is applied in stages of at most this ratio.
    static constexpr double max_stage_ratio = 1.5;

    /// What a level took, and its last (equilibrium) step.
    struct Statistics
    {
      unsigned int steps = 0, cuts = 0, newton_iterations = 0, mass_shifts = 0;
      /// NLGS sweeps of the accepted steps (their repeats included)
      unsigned int nlgs_sweeps = 0;
      /// steps that met the walls' criteria but not the granular pressure's
      unsigned int granular_rejections = 0;
      double       max_nlgs_error      = 0;
      double       max_penetration     = 0; ///< over all accepted steps [m]
      StepReport   last;                    ///< of the equilibrium step
      StepWork     work;                    ///< of all attempted steps
      double       seconds = 0;

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &steps &cuts &newton_iterations &mass_shifts &nlgs_sweeps &granular_rejections
            &max_nlgs_error &max_penetration &last &work &seconds;
      }
    };

    /// Called between two steps of a level (the state is that of a finished step,
    /// consistent): where a scene may write a checkpoint (serialize() then holds the
    /// level so far). The runner asks for an interruption right after it.
    using BetweenSteps = std::function<void()>;

    /// The granular state of the current contact forces, stresses over E.
    using GranularMeasure = std::function<GranularState()>;

    /// @p young_modulus turns P/E into pressures; @p length_scale is d [m];
    /// @p granular may be empty if 'Granular pressure tolerance' is 0.
    LevelRunner(MoreauJeanIntegrator       &integrator,
                BoxWalls                   &walls,
                const EquilibriumCriterion &criterion,
                TimeStepController         &time_steps,
                double                      young_modulus,
                double                      length_scale,
                GranularMeasure             granular,
                unsigned int                progress_interval,
                std::ostream               *log);

    /// Level @p index (from 0) from the pressure @p previous to @p target (P/E). Without
    /// pressure walls (displacement control) there is one stage at zero pressure.
    /// Throws SolverFailure if the level does not reach equilibrium.
    /// @p between_steps (may be empty) is called before every step. After a load
    /// (serialize) in the middle of a level, the next run() of that level goes on from
    /// where it stood.
    Statistics
    run(unsigned int        index,
        double              previous,
        double              target,
        const BetweenSteps &between_steps = {});

    /// Whether run() is in the middle of a level (called from between_steps).
    bool
    in_level() const
    {
      return test.has_value();
    }

    /// The level in progress (checkpoints): its stage, its equilibrium test and its
    /// statistics so far; outside a level, only that there is none.
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      bool running = test.has_value();
      ar  &running;
      if (!running)
        {
          test.reset();
          resumed = false;
          return;
        }
      ar &stage &level;
      if constexpr (Archive::is_loading::value)
        {
          test.emplace(criterion, walls, length_scale, time_steps.nominal_step());
          resumed = true;
        }
      ar &*test;
    }

  private:
    void
    print_progress(unsigned int           index,
                   const Statistics      &level,
                   const StepReport      &report,
                   const EquilibriumTest &test) const;

    MoreauJeanIntegrator       &integrator;
    BoxWalls                   &walls;
    const EquilibriumCriterion &criterion;
    TimeStepController         &time_steps;
    double                      E, length_scale;
    GranularMeasure             granular;
    unsigned int                progress_interval;
    std::ostream               *log;
    // the level in progress
    double                         stage = 0;
    Statistics                     level;
    std::optional<EquilibriumTest> test;            ///< of the stage in progress, if any
    bool                           resumed = false; ///< loaded in the middle of a level
  };
} // namespace softgrain
