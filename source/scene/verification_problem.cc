#include <softgrain/base/exceptions.h>
#include <softgrain/scene/annulus_problem.h>
#include <softgrain/scene/cook_membrane_problem.h>
#include <softgrain/scene/manufactured_solution_problem.h>
#include <softgrain/scene/verification_problem.h>

namespace softgrain
{
  namespace verification_problems
  {
    void
    declare(ParameterHandler &prm)
    {
      AnnulusProblem::Parameters::declare(prm);
      CookMembraneProblem::Parameters::declare(prm);
      ManufacturedSolutionProblem::Parameters::declare(prm);
    }

    std::unique_ptr<VerificationProblem>
    create(const std::string           &scene,
           ParameterHandler            &prm,
           const NeoHookeanPlaneStrain &material)
    {
      if (scene == "annulus")
        {
          AnnulusProblem::Parameters p;
          p.parse(prm);
          return std::make_unique<AnnulusProblem>(p, material);
        }
      if (scene == "cook_membrane")
        {
          CookMembraneProblem::Parameters p;
          p.parse(prm);
          return std::make_unique<CookMembraneProblem>(p);
        }
      if (scene == "manufactured_solution")
        {
          ManufacturedSolutionProblem::Parameters p;
          p.parse(prm);
          return std::make_unique<ManufacturedSolutionProblem>(p, material);
        }
      throw InputError("parameter 'Scene': '" + scene + "' is not a verification scene");
    }
  } // namespace verification_problems
} // namespace softgrain
