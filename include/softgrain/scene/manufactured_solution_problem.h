#pragma once

#include <softgrain/analysis/manufactured_solution.h>
#include <softgrain/scene/verification_problem.h>

namespace softgrain
{
  /// Method of manufactured solutions on the unit disk: a smooth displacement field,
  /// the body force that makes it an equilibrium, and its values on the whole boundary.
  /// The quantity is the relative L2 displacement error.
  class ManufacturedSolutionProblem : public VerificationProblem
  {
  public:
    struct Parameters
    {
      ManufacturedDisplacement::Field field = ManufacturedDisplacement::Field::general;
      double                          amplitude = 0.1;

      static void
      declare(ParameterHandler &prm);
      void
      parse(ParameterHandler &prm);
    };

    ManufacturedSolutionProblem(const Parameters            &parameters,
                                const NeoHookeanPlaneStrain &material);

    void
    make_mesh(Triangulation<2> &tria, unsigned int refinement) const override;
    std::vector<DirichletCondition<2>>
    dirichlet_conditions() const override;
    DeadLoad<2>
    dead_load() const override;
    std::string
    quantity_name() const override
    {
      return "relative_error_L2";
    }
    double
    quantity(const DeformableBody<2> &body) const override;
    double
    reference_quantity() const override
    {
      return 0.0;
    }
    const Function<2> *
    exact_displacement() const override
    {
      return &exact;
    }

  private:
    ManufacturedDisplacement exact;
    ManufacturedBodyForce    body_force;
  };
} // namespace softgrain
