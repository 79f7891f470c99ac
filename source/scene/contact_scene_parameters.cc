#include <softgrain/scene/contact_scene_parameters.h>

#include <sstream>

namespace softgrain
{
  ContactSceneParameters::ContactSceneParameters(dealii::ParameterHandler &prm)
  {
    output.parse(prm);
    material.parse(prm);
    finite_element.parse(prm);
    mesh.parse(prm);
    time_integration.parse(prm);
    time_steps.parse(prm);
    contact_solver.parse(prm);
    contact_discretisation.parse(prm);
    walls.parse(prm);
    programme.parse(prm);
    equilibrium.parse(prm);
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::OutputStyle::ShortPRM);
    parameters_text = text.str();
  }
} // namespace softgrain
