#pragma once

#include <softgrain/scene/verification_problem.h>

namespace softgrain
{
  /// Cook's membrane in plane strain: the trapezoid (0,0), (48,44), (48,60), (0,44),
  /// left edge clamped, a dead vertical load of given total (per unit thickness)
  /// spread uniformly over the right edge. The quantity is the vertical displacement of
  /// the corner (48, 60), compared with a published converged value.
  class CookMembraneProblem : public VerificationProblem
  {
  public:
    struct Parameters
    {
      double total_load          = 100;
      double reference_tip_value = 6.9083;

      static void
      declare(ParameterHandler &prm);
      void
      parse(ParameterHandler &prm);
    };

    explicit CookMembraneProblem(const Parameters &parameters);
    ~CookMembraneProblem() override;

    void
    make_mesh(Triangulation<2> &tria, unsigned int refinement) const override;
    std::vector<DirichletCondition<2>>
    dirichlet_conditions() const override;
    DeadLoad<2>
    dead_load() const override;
    std::string
    quantity_name() const override
    {
      return "tip_displacement_y";
    }
    double
    quantity(const DeformableBody<2> &body) const override;
    double
    reference_quantity() const override
    {
      return settings.reference_tip_value;
    }

  private:
    Parameters                   settings;
    std::unique_ptr<Function<2>> zero, traction;
  };
} // namespace softgrain
