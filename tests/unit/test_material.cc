// The closed-form neo-Hookean stress and tangent against Sacado AD of the energy and
// against finite differences, and the plane-strain pure-shear solution.
#include <softgrain/material/neo_hookean_plane_strain.h>

#include <deal.II/differentiation/ad/sacado_product_types.h>

#include <Sacado.hpp>
#include <gtest/gtest.h>

#include <random>

using namespace softgrain;
using dealii::Tensor;

namespace
{
  using Inner = Sacado::Fad::DFad<double>;
  using Outer = Sacado::Fad::DFad<Inner>;

  /// dpsi/dF and d2psi/dFdF of an energy by forward-over-forward AD.
  template <typename Energy>
  void
  ad_derivatives(const Energy       &energy,
                 const Tensor<2, 2> &F,
                 Tensor<2, 2>       &P,
                 Tensor<4, 2>       &A)
  {
    Tensor<2, 2, Outer> F_ad;
    for (unsigned int k = 0; k < 4; ++k)
      F_ad[k / 2][k % 2] = Outer(4, k, Inner(4, k, F[k / 2][k % 2]));
    const Outer psi = energy(F_ad);
    for (unsigned int k = 0; k < 4; ++k)
      {
        P[k / 2][k % 2] = psi.dx(k).val();
        for (unsigned int l = 0; l < 4; ++l)
          A[k / 2][k % 2][l / 2][l % 2] = psi.dx(k).dx(l);
      }
  }

  std::vector<Tensor<2, 2>>
  sample_deformations()
  {
    std::mt19937                           rng(42);
    std::uniform_real_distribution<double> d(-0.6, 0.6);
    std::vector<Tensor<2, 2>>              samples;
    while (samples.size() < 50)
      {
        Tensor<2, 2> F;
        F[0][0] = 1 + d(rng);
        F[0][1] = d(rng);
        F[1][0] = d(rng);
        F[1][1] = 1 + d(rng);
        if (determinant(F) > 0.1)
          samples.push_back(F);
      }
    // large stretches and near-isochoric states
    Tensor<2, 2> F;
    F[0][0] = 3.0;
    F[1][1] = 1.0 / 3.0 + 1e-3;
    F[0][1] = 0.5;
    samples.push_back(F);
    F[0][0] = 0.3;
    F[1][1] = 1.0 / 0.3;
    F[0][1] = 0.0;
    F[1][0] = -0.7;
    samples.push_back(F);
    return samples;
  }

  double
  relative_difference(const Tensor<4, 2> &a, const Tensor<4, 2> &b)
  {
    return (a - b).norm() / std::max(b.norm(), 1e-300);
  }
  double
  relative_difference(const Tensor<2, 2> &a, const Tensor<2, 2> &b)
  {
    return (a - b).norm() / std::max(b.norm(), 1e-300);
  }
} // namespace

TEST(NeoHookeanPlaneStrain, ModuliFromYoungAndPoisson)
{
  const auto law = NeoHookeanPlaneStrain::from_young_poisson(1.0, 0.4999);
  EXPECT_NEAR(law.shear_modulus(), 1.0 / 2.9998, 1e-14);
  EXPECT_NEAR(law.bulk_modulus() / law.shear_modulus(), 2 * 1.4999 / (3 * 0.0002), 1e-8);
  NeoHookeanPlaneStrain::Parameters p;
  p.young_modulus       = 2.0;
  p.bulk_to_shear_ratio = 1e6;
  const auto stiff      = NeoHookeanPlaneStrain::from_parameters(p);
  EXPECT_NEAR(stiff.bulk_modulus() / stiff.shear_modulus(), 1e6, 1e-4);
  const double nu = NeoHookeanPlaneStrain::poisson_ratio_from_bulk_to_shear_ratio(1e6);
  EXPECT_NEAR(stiff.shear_modulus(), 2.0 / (2 * (1 + nu)), 1e-14);
}

TEST(NeoHookeanPlaneStrain, StressAndTangentMatchSacado)
{
  for (const double ratio : {1.0, 5000.0, 1e6})
    {
      const NeoHookeanPlaneStrain law(0.7, 0.7 * ratio);
      for (const auto &F : sample_deformations())
        {
          Tensor<2, 2> P, P_ad;
          Tensor<4, 2> A, A_ad;
          law.stress_and_tangent(F, P, A);
          ad_derivatives(
              [&](const auto &X) {
                return law.energy(X);
              },
              F,
              P_ad,
              A_ad);
          EXPECT_LT(relative_difference(P, P_ad), 1e-10) << "F = " << F;
          EXPECT_LT(relative_difference(A, A_ad), 1e-10) << "F = " << F;

          law.isochoric_stress_and_tangent(F, P, A);
          ad_derivatives(
              [&](const auto &X) {
                return law.isochoric_energy(X);
              },
              F,
              P_ad,
              A_ad);
          EXPECT_LT(relative_difference(P, P_ad), 1e-10);
          EXPECT_LT(relative_difference(A, A_ad), 1e-10);
        }
    }
}

// the residual-only assemblies (kept factorisations) use the stresses without the
// tangents: the same bits, so a residual does not depend on whether A was wanted
TEST(NeoHookeanPlaneStrain, StressesAloneAreThoseOfTheStressAndTangent)
{
  const NeoHookeanPlaneStrain law(0.7, 0.7 * 5000.0);
  for (const auto &F : sample_deformations())
    {
      Tensor<2, 2> P;
      Tensor<4, 2> A;
      law.stress_and_tangent(F, P, A);
      EXPECT_EQ(law.stress(F), P) << "F = " << F;
      law.isochoric_stress_and_tangent(F, P, A);
      NeoHookeanPlaneStrain::add_pressure_stress_and_tangent(F, -1.7, P, A);
      Tensor<2, 2> P_alone = law.isochoric_stress(F);
      NeoHookeanPlaneStrain::add_pressure_stress(F, -1.7, P_alone);
      EXPECT_EQ(P_alone, P) << "F = " << F;
    }
}

TEST(NeoHookeanPlaneStrain, PressureTermMatchesSacado)
{
  // P = p J F^-T is the derivative of p det F at fixed p
  const double p = -1.7;
  for (const auto &F : sample_deformations())
    {
      Tensor<2, 2> P, P_ad;
      Tensor<4, 2> A, A_ad;
      NeoHookeanPlaneStrain::add_pressure_stress_and_tangent(F, p, P, A);
      ad_derivatives(
          [&](const auto &X) -> Outer {
            return p * (X[0][0] * X[1][1] - X[0][1] * X[1][0]);
          },
          F,
          P_ad,
          A_ad);
      EXPECT_LT(relative_difference(P, P_ad), 1e-12);
      EXPECT_LT(relative_difference(A, A_ad), 1e-12);
    }
}

TEST(NeoHookeanPlaneStrain, StressAndTangentMatchFiniteDifferences)
{
  const NeoHookeanPlaneStrain law(1.0, 50.0);
  const double                h = 1e-6;
  for (const auto &F : sample_deformations())
    {
      Tensor<2, 2> P, Pp, Pm;
      Tensor<4, 2> A, scratch;
      law.stress_and_tangent(F, P, A);
      Tensor<2, 2> P_fd;
      Tensor<4, 2> A_fd;
      for (unsigned int k = 0; k < 2; ++k)
        for (unsigned int l = 0; l < 2; ++l)
          {
            Tensor<2, 2> Fp = F, Fm = F;
            Fp[k][l] += h;
            Fm[k][l] -= h;
            P_fd[k][l] = (law.energy(Fp) - law.energy(Fm)) / (2 * h);
            law.stress_and_tangent(Fp, Pp, scratch);
            law.stress_and_tangent(Fm, Pm, scratch);
            for (unsigned int i = 0; i < 2; ++i)
              for (unsigned int j = 0; j < 2; ++j)
                A_fd[i][j][k][l] = (Pp[i][j] - Pm[i][j]) / (2 * h);
          }
      EXPECT_LT(relative_difference(P, P_fd), 1e-6);
      EXPECT_LT(relative_difference(A, A_fd), 1e-6);
    }
}

TEST(NeoHookeanPlaneStrain, TangentHasMajorSymmetry)
{
  const NeoHookeanPlaneStrain law(1.0, 1e4);
  for (const auto &F : sample_deformations())
    {
      Tensor<2, 2> P;
      Tensor<4, 2> A;
      law.stress_and_tangent(F, P, A);
      for (unsigned int i = 0; i < 2; ++i)
        for (unsigned int j = 0; j < 2; ++j)
          for (unsigned int k = 0; k < 2; ++k)
            for (unsigned int l = 0; l < 2; ++l)
              EXPECT_NEAR(A[i][j][k][l], A[k][l][i][j], 1e-12 * A.norm());
    }
}

TEST(NeoHookeanPlaneStrain, PureShearExactStressDifference)
{
  // F = diag(lambda, 1/lambda) is isochoric: sigma11 - sigma22 = mu (lambda^2 -
  // lambda^-2)
  const double                mu = 0.37;
  const NeoHookeanPlaneStrain law(mu, 1e3 * mu);
  for (const double lambda : {1.01, 1.3, 2.0, 3.5})
    {
      Tensor<2, 2> F;
      F[0][0]                  = lambda;
      F[1][1]                  = 1.0 / lambda;
      const Tensor<2, 2> sigma = law.cauchy_stress(F);
      const double       exact = mu * (lambda * lambda - 1.0 / (lambda * lambda));
      EXPECT_NEAR(sigma[0][0] - sigma[1][1], exact, 1e-12 * exact);
      EXPECT_NEAR(sigma[0][1], 0.0, 1e-14);
    }
}

TEST(NeoHookeanPlaneStrain, PureShearIncompressibleLimit)
{
  // Stretch lambda along x with the lateral face free (sigma22 = 0): as kappa/mu grows,
  // lambda2 -> 1/lambda and sigma11 -> mu (lambda^2 - lambda^-2).
  const double        mu     = 1.0;
  const double        lambda = 1.8;
  const double        exact  = mu * (lambda * lambda - 1.0 / (lambda * lambda));
  std::vector<double> errors;
  for (const double ratio : {1e4, 1e5, 1e6})
    {
      const NeoHookeanPlaneStrain law(mu, ratio * mu);
      double                      l2 = 1.0 / lambda;
      for (int it = 0; it < 60; ++it) // Newton on sigma22(l2) = 0, numerical slope
        {
          Tensor<2, 2> F;
          F[0][0]            = lambda;
          F[1][1]            = l2;
          const double s     = law.cauchy_stress(F)[1][1];
          F[1][1]            = l2 * (1 + 1e-7);
          const double slope = (law.cauchy_stress(F)[1][1] - s) / (l2 * 1e-7);
          l2 -= s / slope;
          if (std::abs(s) < 1e-13 * ratio)
            break;
        }
      Tensor<2, 2> F;
      F[0][0] = lambda;
      F[1][1] = l2;
      EXPECT_NEAR(law.cauchy_stress(F)[1][1], 0.0, 1e-8 * mu);
      errors.push_back(std::abs(law.cauchy_stress(F)[0][0] - exact) / exact);
    }
  EXPECT_LT(errors.back(), 1e-5);
  // the deviation is O(mu/kappa)
  EXPECT_NEAR(errors[0] / errors[2], 100.0, 5.0);
}
