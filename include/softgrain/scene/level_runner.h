#pragma once

#include <softgrain/analysis/granular_stress.h>
#include <softgrain/scene/box_walls.h>
#include <softgrain/scene/equilibrium_criterion.h>
#include <softgrain/scene/time_step_controller.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <functional>
#include <iosfwd>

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
    };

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
    Statistics
    run(unsigned int index, double previous, double target);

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
  };
} // namespace softgrain
