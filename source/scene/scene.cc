#include <softgrain/analysis/bulk_modulus_models.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_file.h>
#include <softgrain/base/parameter_helpers.h>
#include <softgrain/base/thread_limit.h>
#include <softgrain/body/finite_element_parameters.h>
#include <softgrain/contact/body_contact.h>
#include <softgrain/contact/contact_discretisation.h>
#include <softgrain/contact/contact_solver.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/io/output_parameters.h>
#include <softgrain/material/neo_hookean_plane_strain.h>
#include <softgrain/scene/disk_packing.h>
#include <softgrain/scene/equilibrium_criterion.h>
#include <softgrain/scene/isotropic_compression_scene.h>
#include <softgrain/scene/mesh_parameters.h>
#include <softgrain/scene/pressure_programme.h>
#include <softgrain/scene/refinement_study.h>
#include <softgrain/scene/scene.h>
#include <softgrain/scene/single_particle_scene.h>
#include <softgrain/scene/time_step_controller.h>
#include <softgrain/scene/verification_scene.h>
#include <softgrain/solver/moreau_jean_parameters.h>
#include <softgrain/solver/static_solver.h>

#include <fstream>
#include <iostream>
#include <regex>

namespace softgrain
{
  void
  Scene::resume()
  {
    throw InputError("this scene writes no checkpoints, so there is nothing to resume: "
                     "run its prm file again");
  }

  void
  Scene::record_contact_problems(const ContactProblemRecorder::Settings &)
  {
    throw InputError("--write-contact-problems: this scene solves no contact problems");
  }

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
      // every subsection once, each by the struct that parses it
      OutputParameters::declare(prm);
      ThreadLimit::declare(prm);
      MeshParameters::declare(prm);
      RefinementStudy::declare(prm);
      FiniteElementParameters::declare(prm);
      NeoHookeanPlaneStrain::Parameters::declare(prm);
      // the static scenes
      StaticSolver<2>::Parameters::declare(prm);
      verification_problems::declare(prm);
      // the contact scenes
      PressureProgramme::declare(prm);
      EquilibriumCriterion::declare(prm);
      TimeStepController::Parameters::declare(prm);
      MoreauJeanParameters::declare(prm);
      ContactSolver::Parameters::declare(prm);
      ContactDiscretisation::declare(prm);
      WallParameters::declare(prm);
      SingleParticleScene::Parameters::declare(prm);
      SampleParameters::declare(prm);
      bulk_modulus_models::Parameters::declare(prm);
      BodyContact::Parameters::declare(prm);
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

    ParameterFile
    read_parameter_file(ParameterHandler &prm, const std::string &filename)
    {
      declare_parameters(prm);
      // the files first: deal.II has no guard against include cycles, NUL bytes or
      // a directory, and names only an entry's last component
      const ParameterFile files = ParameterFile::scan(filename);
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
          const std::string message = exception_message(exc);
          // the regexes see a bounded head of the message: std::regex recurses once
          // per character it matches, and a hostile line can be 1e5 characters long
          const std::string head = message.substr(0, 400);
          // (deal.II's message for an unknown subsection lacks the '>')
          static const std::regex located("Line <([0-9]+)> of file <([^>]{1,300}?)>?: ");
          std::smatch             location;
          if (!std::regex_search(head, location, located))
            throw InputError(filename + ": " + shortened(message, 300));
          const std::string  file           = location[2];
          const unsigned int line           = std::stoul(location[1]);
          const std::size_t  after_location = location.position(0) + location.length(0);
          const auto         statement      = files.statement(file, line);
          const std::string  where          = file + ":" + std::to_string(line) + ": ";
          const std::string  full =
              (statement.path.empty() ? "" : statement.path + "/") + statement.name;
          // a value out of its pattern: the full path, the value, what is allowed
          static const std::string pattern = "does not match the given pattern: ";
          if (const auto p = message.find(pattern);
              p != std::string::npos && !statement.name.empty())
            throw InputError(where + "'" + full + "' = '" + shortened(statement.value) +
                             "' is not allowed: " +
                             shortened(message.substr(p + pattern.size()), 300));
          // an entry that is not declared where the file sets it: if it moved, say
          // where to
          static const std::regex undeclared(
              "No entry with name <([^>]{1,300})> was declared in the current "
              "subsection");
          std::smatch undeclared_entry;
          if (std::regex_search(head, undeclared_entry, undeclared))
            {
              const std::string entry = undeclared_entry[1];
              const std::string path =
                  (statement.path.empty() ? "" : statement.path + "/") + entry;
              const std::string moved =
                  moved_parameter_message(file + ":" + std::to_string(line), path);
              if (!moved.empty())
                throw InputError(moved);
              throw InputError(where + "no parameter '" +
                               (statement.path.empty() ? "" : statement.path + "/") +
                               shortened(entry) +
                               "' (softgrain --print-parameters lists them)");
            }
          throw InputError(where + shortened(message.substr(after_location), 300));
        }
      if (!files.sets_scene())
        throw InputError(filename +
                         ": no Scene given (set Scene = annulus, cook_membrane, "
                         "manufactured_solution, single_particle or "
                         "isotropic_compression)");
      return files;
    }

    std::unique_ptr<Scene>
    create_from_file(ParameterHandler &prm, const std::string &filename)
    {
      const ParameterFile files = read_parameter_file(prm, filename);
      try
        {
          return create(prm);
        }
      catch (const InputError &error)
        {
          throw InputError(files.located(error.what()));
        }
    }
  } // namespace scenes
} // namespace softgrain
