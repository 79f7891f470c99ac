#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <cmath>

namespace softgrain
{
  using dealii::Tensor;

  /// Nearly incompressible neo-Hookean solid in plane strain (doc/formulation.md):
  /// the 3D deformation gradient has F33 = 1, J = det F, I1 = tr C_2D + 1 and
  ///   psi(F) = mu/2 (J^(-2/3) I1 - 3) + U(J),   U(J) = kappa/4 (J^2 - 1 - 2 ln J).
  /// Written once as an energy (energy(), templated for automatic differentiation);
  /// stress P = dpsi/dF (first Piola-Kirchhoff, in-plane block) and tangent
  /// A = d^2 psi / dF dF come in closed form, checked against Sacado in the tests.
  /// The isochoric and volumetric parts are separate because the three-field
  /// formulation evaluates U on the projected dilatation, not on det F.
  class NeoHookeanPlaneStrain
  {
  public:
    struct Parameters
    {
      double young_modulus       = 1.0;
      double poisson_ratio       = 0.4999;
      double bulk_to_shear_ratio = 0.0;
      /// mass density per unit thickness [kg/m^2] (the contact scenes' inertia)
      double density = 1.0;

      static void
      declare(dealii::ParameterHandler &prm);
      void
      parse(dealii::ParameterHandler &prm);
    };

    NeoHookeanPlaneStrain(double shear_modulus, double bulk_modulus);

    /// mu = E / (2 (1 + nu)), kappa = 2 mu (1 + nu) / (3 (1 - 2 nu)); a positive
    /// bulk-to-shear ratio replaces nu (E is kept).
    static NeoHookeanPlaneStrain
    from_parameters(const Parameters &parameters);

    static NeoHookeanPlaneStrain
    from_young_poisson(double young_modulus, double poisson_ratio);

    /// The Poisson ratio giving kappa/mu = @p ratio.
    static double
    poisson_ratio_from_bulk_to_shear_ratio(double ratio);

    /// Young's modulus E = 9 kappa mu / (3 kappa + mu) [Pa].
    double
    youngs_modulus() const
    {
      return 9.0 * kappa * mu / (3.0 * kappa + mu);
    }
    double
    shear_modulus() const
    {
      return mu;
    }
    double
    bulk_modulus() const
    {
      return kappa;
    }

    /// mu/2 (J^(-2/3) (tr(F^T F) + 1) - 3) for the in-plane F.
    template <typename Number>
    Number
    isochoric_energy(const Tensor<2, 2, Number> &F) const
    {
      using std::pow;
      const Number J  = F[0][0] * F[1][1] - F[0][1] * F[1][0];
      const Number I1 = F[0][0] * F[0][0] + F[0][1] * F[0][1] + F[1][0] * F[1][0] +
                        F[1][1] * F[1][1] + 1.0;
      return 0.5 * mu * (pow(J, -2.0 / 3.0) * I1 - 3.0);
    }

    template <typename Number>
    Number
    volumetric_energy(const Number &J) const
    {
      using std::log;
      return 0.25 * kappa * (J * J - 1.0 - 2.0 * log(J));
    }

    /// The whole energy psi(F) (pure-displacement formulation).
    template <typename Number>
    Number
    energy(const Tensor<2, 2, Number> &F) const
    {
      const Number J = F[0][0] * F[1][1] - F[0][1] * F[1][0];
      return isochoric_energy(F) + volumetric_energy(J);
    }

    /// U'(J) = kappa/2 (J - 1/J): the pressure for a dilatation J.
    double
    pressure(const double J) const
    {
      return 0.5 * kappa * (J - 1.0 / J);
    }

    /// U''(J) = kappa/2 (1 + 1/J^2).
    double
    pressure_derivative(const double J) const
    {
      return 0.5 * kappa * (1.0 + 1.0 / (J * J));
    }

    /// Isochoric first Piola-Kirchhoff stress and its tangent dP/dF.
    void
    isochoric_stress_and_tangent(const Tensor<2, 2> &F,
                                 Tensor<2, 2>       &P,
                                 Tensor<4, 2>       &A) const;

    /// The isochoric stress alone, the same numbers as isochoric_stress_and_tangent()
    /// (assemblies of a residual without its tangent).
    Tensor<2, 2>
    isochoric_stress(const Tensor<2, 2> &F) const;

    /// Adds the part of a pressure p acting through J: P += p J F^-T and
    /// A += p d(J F^-T)/dF.
    static void
    add_pressure_stress_and_tangent(const Tensor<2, 2> &F,
                                    double              p,
                                    Tensor<2, 2>       &P,
                                    Tensor<4, 2>       &A);

    /// P += p J F^-T alone, the same numbers as add_pressure_stress_and_tangent().
    static void
    add_pressure_stress(const Tensor<2, 2> &F, double p, Tensor<2, 2> &P);

    /// Full stress of energy(F) alone, the same numbers as stress_and_tangent().
    Tensor<2, 2>
    stress(const Tensor<2, 2> &F) const;

    /// Full stress and tangent of energy(F): the pure-displacement formulation.
    void
    stress_and_tangent(const Tensor<2, 2> &F, Tensor<2, 2> &P, Tensor<4, 2> &A) const;

    /// In-plane Cauchy stress for F (pure-displacement energy).
    Tensor<2, 2>
    cauchy_stress(const Tensor<2, 2> &F) const;

    /// Out-of-plane Cauchy stress sigma_33 for F (plane-strain reaction).
    double
    cauchy_stress_33(const Tensor<2, 2> &F) const;

  private:
    double mu;
    double kappa;
  };
} // namespace softgrain
