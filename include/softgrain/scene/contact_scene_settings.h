#pragma once

#include <softgrain/body/deformable_body.h>
#include <softgrain/contact/nlgs_solver.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/solver/linear_solver.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <deal.II/base/parameter_handler.h>

namespace softgrain
{
  /// What every contact scene (single particle, assembly) reads from the shared
  /// subsections: output, material, finite element, mesh, time integration, contact
  /// solver, linear solver and walls.
  struct ContactSceneSettings
  {
    bool                             write_vtu         = false;
    unsigned int                     progress_interval = 100; ///< steps, 0: none
    NeoHookeanPlaneStrain            law{1, 1};
    FiniteElementParameters          fe_parameters;
    MoreauJeanIntegrator::Parameters time_parameters;
    NlgsSolver::Parameters           contact_parameters;
    LinearSolver::Parameters         linear_parameters;
    WallParameters                   wall_parameters;
    unsigned int                     refinement = 0;
    double                           max_dofs   = 0;

    explicit ContactSceneSettings(dealii::ParameterHandler &prm);

    /// DoFs of a Q_k disk (hyper_ball, 5 cells) after @p refinements, an estimate for
    /// checking 'Mesh/Maximum DoFs' before anything is built.
    static double
    disk_dofs(unsigned int k, unsigned int refinements);
  };
} // namespace softgrain
