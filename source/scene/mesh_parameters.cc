#include <softgrain/scene/mesh_parameters.h>

#include <cmath>

namespace softgrain
{
  void
  MeshParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Mesh");
    prm.declare_entry("Global refinement",
                      "2",
                      Patterns::Integer(0, 10),
                      "Uniform refinements of the scene's coarse mesh [-].");
    prm.declare_entry("Maximum DoFs",
                      "2000000",
                      Patterns::Double(1, 1e9),
                      "Largest displacement system a run may build (all bodies "
                      "together) [-]; larger requests are refused before anything is "
                      "written.");
    prm.leave_subsection();
  }

  void
  MeshParameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    refinement = prm.get_integer("Global refinement");
    max_dofs   = prm.get_double("Maximum DoFs");
    prm.leave_subsection();
  }

  double
  MeshParameters::disk_dofs(const unsigned int k, const unsigned int refinements)
  {
    return 2.0 * std::pow(k * std::sqrt(5.0 * std::pow(4.0, refinements)) + 1, 2);
  }
} // namespace softgrain
