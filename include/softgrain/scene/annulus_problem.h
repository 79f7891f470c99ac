#pragma once

#include <softgrain/scene/verification_problem.h>

namespace softgrain
{
  /// Thick-walled cylinder A <= R <= B in plane strain (quarter, with symmetry
  /// conditions), inner boundary moved radially to a = lambda_a A, outer boundary free.
  /// Incompressible exact solution: r^2 = R^2 + a^2 - A^2 and
  ///   P_in - P_out = mu [ln(lambda_a / lambda_b) + (lambda_b^-2 - lambda_a^-2) / 2],
  ///   lambda_b^2 = 1 + (lambda_a^2 - 1) A^2 / B^2.
  /// The inner pressure is measured from the reactions on the inner boundary (virtual
  /// work with a radial unit field), which converges faster than boundary stresses.
  class AnnulusProblem : public VerificationProblem
  {
  public:
    struct Parameters
    {
      double inner_radius  = 1;
      double outer_radius  = 2;
      double inner_stretch = 1.5;

      static void
      declare(ParameterHandler &prm);
      void
      parse(ParameterHandler &prm);
    };

    AnnulusProblem(const Parameters &parameters, const NeoHookeanPlaneStrain &material);
    ~AnnulusProblem() override;

    void
    make_mesh(Triangulation<2> &tria, unsigned int refinement) const override;
    std::vector<DirichletCondition<2>>
    dirichlet_conditions() const override;
    std::string
    quantity_name() const override
    {
      return "inner_pressure_over_mu";
    }
    double
    quantity(const DeformableBody<2> &body) const override;
    double
    reference_quantity() const override;
    const Function<2> *
    exact_displacement() const override;
    void
    add_to_summary(const DeformableBody<2> &body,
                   double                   quantity,
                   JsonSummary             &summary) const override;

    /// The exact incompressible P_in / mu.
    static double
    exact_inner_pressure_over_mu(double A, double B, double lambda_a);

  private:
    Parameters                   settings;
    NeoHookeanPlaneStrain        law;
    std::unique_ptr<Function<2>> inner_motion, exact, zero;
  };
} // namespace softgrain
