#include <softgrain/base/exceptions.h>
#include <softgrain/material/neo_hookean_plane_strain.h>

#include <deal.II/base/tensor.h>

namespace softgrain
{
  using namespace dealii;

  void
  NeoHookeanPlaneStrain::Parameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Material");
    prm.declare_entry("Young modulus",
                      "1",
                      Patterns::Double(1e-12, 1e12),
                      "Young modulus E [force/length^2]; results are reported as P/E.");
    prm.declare_entry("Poisson ratio",
                      "0.4999",
                      Patterns::Double(-0.999, 0.4999999999),
                      "Small-strain Poisson ratio nu [-]; kappa/mu = 2(1+nu)/(3(1-2nu)), "
                      "0.4999 gives kappa/mu ~ 5000.");
    prm.declare_entry("Bulk to shear ratio",
                      "0",
                      Patterns::Double(0, 1e9),
                      "kappa/mu [-]. 0: use the Poisson ratio. A positive value replaces "
                      "the Poisson ratio (E is kept) and must be above 2/3.");
    prm.declare_entry("Density",
                      "1.0",
                      Patterns::Double(1e-12, 1e12),
                      "Mass density of the bodies per unit thickness [kg/m^2]: their "
                      "inertia in the contact scenes (the static scenes have none).");
    prm.leave_subsection();
  }

  void
  NeoHookeanPlaneStrain::Parameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Material");
    young_modulus       = prm.get_double("Young modulus");
    poisson_ratio       = prm.get_double("Poisson ratio");
    bulk_to_shear_ratio = prm.get_double("Bulk to shear ratio");
    density             = prm.get_double("Density");
    prm.leave_subsection();
    if (bulk_to_shear_ratio != 0.0 && bulk_to_shear_ratio <= 2.0 / 3.0 + 1e-12)
      throw InputError("parameter 'Material/Bulk to shear ratio': kappa/mu must be 0 "
                       "(unused) or above 2/3 (nu > -1)");
  }

  NeoHookeanPlaneStrain::NeoHookeanPlaneStrain(const double shear_modulus,
                                               const double bulk_modulus)
      : mu(shear_modulus)
      , kappa(bulk_modulus)
  {
  }

  double
  NeoHookeanPlaneStrain::poisson_ratio_from_bulk_to_shear_ratio(const double ratio)
  {
    return (3.0 * ratio - 2.0) / (2.0 * (3.0 * ratio + 1.0));
  }

  NeoHookeanPlaneStrain
  NeoHookeanPlaneStrain::from_young_poisson(const double young_modulus,
                                            const double poisson_ratio)
  {
    const double mu = young_modulus / (2.0 * (1.0 + poisson_ratio));
    const double kappa =
        2.0 * mu * (1.0 + poisson_ratio) / (3.0 * (1.0 - 2.0 * poisson_ratio));
    return NeoHookeanPlaneStrain(mu, kappa);
  }

  NeoHookeanPlaneStrain
  NeoHookeanPlaneStrain::from_parameters(const Parameters &parameters)
  {
    if (parameters.bulk_to_shear_ratio > 0.0)
      {
        const double nu =
            poisson_ratio_from_bulk_to_shear_ratio(parameters.bulk_to_shear_ratio);
        const double mu = parameters.young_modulus / (2.0 * (1.0 + nu));
        return NeoHookeanPlaneStrain(mu, parameters.bulk_to_shear_ratio * mu);
      }
    return from_young_poisson(parameters.young_modulus, parameters.poisson_ratio);
  }

  void
  NeoHookeanPlaneStrain::isochoric_stress_and_tangent(const Tensor<2, 2> &F,
                                                      Tensor<2, 2>       &P,
                                                      Tensor<4, 2>       &A) const
  {
    const double       J     = determinant(F);
    const Tensor<2, 2> F_iT  = transpose(invert(F));
    const double       I1    = scalar_product(F, F) + 1.0;
    const double       scale = mu * std::pow(J, -2.0 / 3.0);

    // P = mu J^(-2/3) (F - I1/3 F^-T)
    P = scale * (F - (I1 / 3.0) * F_iT);
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int j = 0; j < 2; ++j)
        for (unsigned int k = 0; k < 2; ++k)
          for (unsigned int l = 0; l < 2; ++l)
            A[i][j][k][l] = scale * ((i == k && j == l ? 1.0 : 0.0) -
                                     2.0 / 3.0 * F[i][j] * F_iT[k][l] -
                                     2.0 / 3.0 * F_iT[i][j] * F[k][l] +
                                     2.0 / 9.0 * I1 * F_iT[i][j] * F_iT[k][l] +
                                     I1 / 3.0 * F_iT[i][l] * F_iT[k][j]);
  }

  Tensor<2, 2>
  NeoHookeanPlaneStrain::isochoric_stress(const Tensor<2, 2> &F) const
  {
    const double       J     = determinant(F);
    const Tensor<2, 2> F_iT  = transpose(invert(F));
    const double       I1    = scalar_product(F, F) + 1.0;
    const double       scale = mu * std::pow(J, -2.0 / 3.0);
    return scale * (F - (I1 / 3.0) * F_iT);
  }

  void
  NeoHookeanPlaneStrain::add_pressure_stress(const Tensor<2, 2> &F,
                                             const double        p,
                                             Tensor<2, 2>       &P)
  {
    const double       J    = determinant(F);
    const Tensor<2, 2> F_iT = transpose(invert(F));
    P += (p * J) * F_iT;
  }

  Tensor<2, 2>
  NeoHookeanPlaneStrain::stress(const Tensor<2, 2> &F) const
  {
    Tensor<2, 2> P = isochoric_stress(F);
    add_pressure_stress(F, pressure(determinant(F)), P);
    return P;
  }

  void
  NeoHookeanPlaneStrain::add_pressure_stress_and_tangent(const Tensor<2, 2> &F,
                                                         const double        p,
                                                         Tensor<2, 2>       &P,
                                                         Tensor<4, 2>       &A)
  {
    const double       J    = determinant(F);
    const Tensor<2, 2> F_iT = transpose(invert(F));
    P += (p * J) * F_iT;
    // d(J F^-T)_ij / dF_kl = J (F^-T_ij F^-T_kl - F^-T_il F^-T_kj)
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int j = 0; j < 2; ++j)
        for (unsigned int k = 0; k < 2; ++k)
          for (unsigned int l = 0; l < 2; ++l)
            A[i][j][k][l] += p * J * (F_iT[i][j] * F_iT[k][l] - F_iT[i][l] * F_iT[k][j]);
  }

  void
  NeoHookeanPlaneStrain::stress_and_tangent(const Tensor<2, 2> &F,
                                            Tensor<2, 2>       &P,
                                            Tensor<4, 2>       &A) const
  {
    isochoric_stress_and_tangent(F, P, A);
    const double J = determinant(F);
    add_pressure_stress_and_tangent(F, pressure(J), P, A);
    // the derivative of U'(J) itself: U''(J) J^2 F^-T (x) F^-T
    const Tensor<2, 2> F_iT = transpose(invert(F));
    const double       c    = pressure_derivative(J) * J * J;
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int j = 0; j < 2; ++j)
        for (unsigned int k = 0; k < 2; ++k)
          for (unsigned int l = 0; l < 2; ++l)
            A[i][j][k][l] += c * F_iT[i][j] * F_iT[k][l];
  }

  Tensor<2, 2>
  NeoHookeanPlaneStrain::cauchy_stress(const Tensor<2, 2> &F) const
  {
    Tensor<2, 2> P;
    Tensor<4, 2> A;
    stress_and_tangent(F, P, A);
    return (1.0 / determinant(F)) * P * transpose(F);
  }

  double
  NeoHookeanPlaneStrain::cauchy_stress_33(const Tensor<2, 2> &F) const
  {
    // tau_33 = mu J^(-2/3) (1 - I1/3) + J U'(J) with F33 = 1
    const double J  = determinant(F);
    const double I1 = scalar_product(F, F) + 1.0;
    return (mu * std::pow(J, -2.0 / 3.0) * (1.0 - I1 / 3.0) + J * pressure(J)) / J;
  }
} // namespace softgrain
