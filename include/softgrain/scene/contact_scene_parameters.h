#pragma once

#include <softgrain/body/finite_element_parameters.h>
#include <softgrain/contact/contact_discretisation.h>
#include <softgrain/contact/contact_solver.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/io/output_parameters.h>
#include <softgrain/material/neo_hookean_plane_strain.h>
#include <softgrain/scene/equilibrium_criterion.h>
#include <softgrain/scene/mesh_parameters.h>
#include <softgrain/scene/pressure_programme.h>
#include <softgrain/scene/time_step_controller.h>
#include <softgrain/solver/moreau_jean_parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace softgrain
{
  /// What both contact scenes (single particle, assembly) read: each subsection by
  /// its own struct.
  struct ContactSceneParameters
  {
    OutputParameters                  output;
    NeoHookeanPlaneStrain::Parameters material;
    FiniteElementParameters           finite_element;
    MeshParameters                    mesh;
    MoreauJeanParameters              time_integration;
    TimeStepController::Parameters    time_steps;
    ContactSolver::Parameters         contact_solver;
    ContactDiscretisation             contact_discretisation;
    WallParameters                    walls;
    PressureProgramme                 programme;
    EquilibriumCriterion              equilibrium;
    /// the whole parameter set of the run (ShortPRM), written to parameters.prm and
    /// the key that ties a checkpoint to it
    std::string parameters_text;

    explicit ContactSceneParameters(dealii::ParameterHandler &prm);
  };
} // namespace softgrain
