#include <softgrain/scene/contact_scene_settings.h>

#include <cmath>

namespace softgrain
{
  ContactSceneSettings::ContactSceneSettings(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    write_vtu         = prm.get_bool("Write VTU");
    progress_interval = prm.get_integer("Progress interval");
    prm.leave_subsection();
    NeoHookeanPlaneStrain::Parameters material;
    material.parse(prm);
    law = NeoHookeanPlaneStrain::from_parameters(material);
    fe_parameters.parse(prm);
    time_parameters.parse(prm);
    contact_parameters.parse(prm);
    linear_parameters.parse(prm);
    wall_parameters.parse(prm);
    prm.enter_subsection("Mesh");
    refinement = prm.get_integer("Global refinement");
    max_dofs   = prm.get_double("Maximum DoFs");
    prm.leave_subsection();
  }

  double
  ContactSceneSettings::disk_dofs(const unsigned int k, const unsigned int refinements)
  {
    return 2.0 * std::pow(k * std::sqrt(5.0 * std::pow(4.0, refinements)) + 1, 2);
  }
} // namespace softgrain
