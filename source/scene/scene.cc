#include <softgrain/base/exceptions.h>
#include <softgrain/scene/isotropic_compression_scene.h>
#include <softgrain/scene/pressure_programme.h>
#include <softgrain/scene/scene.h>
#include <softgrain/scene/single_particle_scene.h>
#include <softgrain/scene/verification_scene.h>

#include <fstream>
#include <iostream>

namespace softgrain
{
  namespace scenes
  {
    void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
          "Scene",
          "annulus",
          Patterns::Selection(
              "annulus|cook_membrane|manufactured_solution|single_particle|"
              "isotropic_compression"),
          "What to run: annulus (exact thick-cylinder solution), "
          "cook_membrane (published benchmark), manufactured_solution "
          "(convergence rates), single_particle (one disk compressed in a box by four "
          "walls), isotropic_compression (an assembly of disks compressed by four "
          "pressure-controlled walls: K(phi) and the paper's models).");
      prm.declare_entry("Output directory",
                        "out",
                        Patterns::DirectoryName(),
                        "Folder for statistics.csv, summary.json, convergence.csv and "
                        "VTU/PVD files; created if missing.");
      prm.enter_subsection("Output");
      prm.declare_entry("Write VTU",
                        "false",
                        Patterns::Bool(),
                        "Write a VTU file per converged step and a PVD index (ParaView), "
                        "with the displacement and J - 1.");
      prm.declare_entry("Progress interval",
                        "100",
                        Patterns::Integer(0, 100000000),
                        "Steps between two progress lines inside a pressure level of "
                        "the contact scenes (time split, forces, contacts); 0: only "
                        "the line per level [-].");
      prm.leave_subsection();
      VerificationScene::declare(prm);
      // shared by the contact scenes
      PressureProgramme::declare(prm);
      EquilibriumCriterion::declare(prm);
      MoreauJeanIntegrator::Parameters::declare(prm);
      NlgsSolver::Parameters::declare(prm);
      WallParameters::declare(prm);
      SingleParticleScene::declare(prm);
      IsotropicCompressionScene::declare(prm);
    }

    std::unique_ptr<Scene>
    create(ParameterHandler &prm)
    {
      if (prm.get("Scene") == "isotropic_compression")
        return std::make_unique<IsotropicCompressionScene>(prm, &std::cout);
      if (prm.get("Scene") == "single_particle")
        return std::make_unique<SingleParticleScene>(prm, &std::cout);
      return std::make_unique<VerificationScene>(prm, &std::cout);
    }

    void
    read_parameter_file(ParameterHandler &prm, const std::string &filename)
    {
      declare_parameters(prm);
      {
        std::ifstream probe(filename);
        if (!probe)
          throw InputError("cannot read parameter file '" + filename + "'");
      }
      try
        {
          prm.parse_input(filename, "", false, false);
        }
      catch (const InputError &)
        {
          throw;
        }
      catch (const std::exception &exc)
        {
          throw InputError(filename + ": " + exception_message(exc));
        }
    }

    std::unique_ptr<Scene>
    create_from_file(ParameterHandler &prm, const std::string &filename)
    {
      read_parameter_file(prm, filename);
      return create(prm);
    }
  } // namespace scenes
} // namespace softgrain
