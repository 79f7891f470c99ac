#pragma once

#include <softgrain/material/neo_hookean_plane_strain.h>

#include <deal.II/base/function.h>

#include <array>

namespace softgrain
{
  using namespace dealii;

  /// Smooth displacement fields for the method of manufactured solutions, with exact
  /// gradients and second derivatives.
  ///  - general:    u = alpha (sin(1.3 X1) cos(0.7 X2), cos(0.9 X1) sin(1.1 X2))
  ///  - isochoric:  x = phi2(phi1(X)) with phi1 = (X1 + alpha sin X2, X2) and
  ///                phi2 = (Y1, Y2 + alpha sin Y1): two shears, det F = 1 exactly.
  class ManufacturedDisplacement : public Function<2>
  {
  public:
    enum class Field
    {
      general,
      isochoric
    };

    ManufacturedDisplacement(Field field, double amplitude);

    double
    value(const Point<2> &p, unsigned int component) const override;

    Tensor<1, 2>
    gradient(const Point<2> &p, unsigned int component) const override;

    /// d^2 u_component / dX_i dX_j
    Tensor<2, 2>
    second_derivatives(const Point<2> &p, unsigned int component) const;

    /// Grad u as a tensor (row = component).
    Tensor<2, 2>
    displacement_gradient(const Point<2> &p) const;

  private:
    Field  field;
    double alpha;
  };

  /// The body force per reference volume b = -Div P(I + Grad u) that makes the
  /// manufactured field an equilibrium of the (full) neo-Hookean energy.
  class ManufacturedBodyForce : public Function<2>
  {
  public:
    ManufacturedBodyForce(const ManufacturedDisplacement &displacement,
                          const NeoHookeanPlaneStrain    &material);

    void
    vector_value(const Point<2> &p, Vector<double> &values) const override;

    double
    value(const Point<2> &p, unsigned int component) const override;

  private:
    const ManufacturedDisplacement &u;
    NeoHookeanPlaneStrain           law;
  };
} // namespace softgrain
