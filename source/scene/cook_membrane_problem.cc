#include <softgrain/body/body_meshes.h>
#include <softgrain/scene/cook_membrane_problem.h>

#include <deal.II/base/function_lib.h>
#include <deal.II/numerics/vector_tools.h>

namespace softgrain
{
  void
  CookMembraneProblem::Parameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Cook membrane");
    prm.declare_entry("Total load",
                      "100",
                      Patterns::Double(-1e9, 1e9),
                      "Total vertical dead load on the right edge [force per unit "
                      "thickness], spread uniformly over its 16 units of length.");
    prm.declare_entry("Reference tip displacement",
                      "6.9083",
                      Patterns::Double(-1e9, 1e9),
                      "Published converged vertical displacement of (48,60) [length] "
                      "for the defaults (E = 240.565, nu = 0.4999, load 100).");
    prm.leave_subsection();
  }

  void
  CookMembraneProblem::Parameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Cook membrane");
    total_load          = prm.get_double("Total load");
    reference_tip_value = prm.get_double("Reference tip displacement");
    prm.leave_subsection();
  }

  CookMembraneProblem::CookMembraneProblem(const Parameters &parameters)
      : settings(parameters)
      , zero(std::make_unique<Functions::ZeroFunction<2>>(2))
      , traction(std::make_unique<Functions::ConstantFunction<2>>(
            std::vector<double>{0.0, parameters.total_load / 16.0}))
  {
  }

  CookMembraneProblem::~CookMembraneProblem() = default;

  void
  CookMembraneProblem::make_mesh(Triangulation<2>  &tria,
                                 const unsigned int refinement) const
  {
    body_meshes::cook_membrane(tria, refinement);
  }

  std::vector<DirichletCondition<2>>
  CookMembraneProblem::dirichlet_conditions() const
  {
    return {{1, zero.get(), ComponentMask(2, true)}};
  }

  DeadLoad<2>
  CookMembraneProblem::dead_load() const
  {
    DeadLoad<2> load;
    load.tractions[2] = traction.get();
    return load;
  }

  double
  CookMembraneProblem::quantity(const DeformableBody<2> &body) const
  {
    Vector<double> value(2);
    VectorTools::point_value(body.mapping(),
                             body.dof_handler(),
                             body.displacement(),
                             Point<2>(48.0, 60.0),
                             value);
    return value(1);
  }
} // namespace softgrain
