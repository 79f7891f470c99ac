#include <softgrain/body/body_meshes.h>
#include <softgrain/scene/manufactured_solution_problem.h>
#include <softgrain/scene/verification_errors.h>

namespace softgrain
{
  void
  ManufacturedSolutionProblem::Parameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Manufactured solution");
    prm.declare_entry("Field",
                      "general",
                      Patterns::Selection("general|isochoric"),
                      "general: u = a (sin 1.3X cos 0.7Y, cos 0.9X sin 1.1Y); isochoric: "
                      "two composed shears with det F = 1 (for nearly incompressible "
                      "material).");
    prm.declare_entry("Amplitude",
                      "0.1",
                      Patterns::Double(0, 0.5),
                      "Amplitude a of the field [length].");
    prm.leave_subsection();
  }

  void
  ManufacturedSolutionProblem::Parameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Manufactured solution");
    field     = prm.get("Field") == "general" ? ManufacturedDisplacement::Field::general
                                              : ManufacturedDisplacement::Field::isochoric;
    amplitude = prm.get_double("Amplitude");
    prm.leave_subsection();
  }

  ManufacturedSolutionProblem::ManufacturedSolutionProblem(
      const Parameters &parameters, const NeoHookeanPlaneStrain &material)
      : exact(parameters.field, parameters.amplitude)
      , body_force(exact, material)
  {
  }

  void
  ManufacturedSolutionProblem::make_mesh(Triangulation<2>  &tria,
                                         const unsigned int refinement) const
  {
    body_meshes::disk(tria, Point<2>(), 1.0, refinement);
  }

  std::vector<DirichletCondition<2>>
  ManufacturedSolutionProblem::dirichlet_conditions() const
  {
    return {{0, &exact, ComponentMask(2, true)}};
  }

  DeadLoad<2>
  ManufacturedSolutionProblem::dead_load() const
  {
    DeadLoad<2> load;
    load.body_force = &body_force;
    return load;
  }

  double
  ManufacturedSolutionProblem::quantity(const DeformableBody<2> &body) const
  {
    return displacement_errors(body, exact).relative_L2;
  }
} // namespace softgrain
