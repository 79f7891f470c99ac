#pragma once

#include <deal.II/base/parameter_handler.h>

#include <vector>

namespace softgrain
{
  /// The bulk modulus of a compressed assembly and the paper's two models for it.
  namespace bulk_modulus_models
  {
    /// K/E = phi dP/dphi by central differences along the levels (one-sided at the
    /// ends); 0 where two levels have the same phi.
    std::vector<double>
    finite_difference(const std::vector<double> &phi,
                      const std::vector<double> &P_over_E);

    /// Eq. (k1), spring / EMT model:
    /// K/E = Z phi / (4 pi) (5/2 - phi_0 / phi) - Z_0 phi / (8 pi).
    double
    equation_k1(double phi, double Z, double phi_0, double Z_0);

    /// Eq. (k2), micro-mechanical model:
    /// K/E = b phi^2 / (2 pi (phi_max - phi)) (Z_0 + k (phi - phi_0)^alpha).
    double
    equation_k2(double phi,
                double b,
                double phi_max,
                double phi_0,
                double Z_0,
                double k,
                double alpha);

    struct CoordinationFit
    {
      double k = 0, alpha = 0, k_error = 0, alpha_error = 0, r_squared = 0;
      bool   converged = false;
    };
    /// Levenberg-Marquardt fit of Z - Z_0 = k (phi - phi_0)^alpha over the points with
    /// phi > phi_0 (Eigen).
    CoordinationFit
    fit_coordination(const std::vector<double> &phi,
                     const std::vector<double> &Z,
                     double                     phi_0,
                     double                     Z_0);

    struct MaximumFractionFit
    {
      double phi_max = 0, phi_max_error = 0, r_squared = 0;
      bool   converged = false;
    };
    /// Least-squares fit of phi_max in Eq. (k2) to the measured K/E over the points
    /// with phi >= phi_from (relative residuals, so that the steep end does not swamp
    /// the rest).
    MaximumFractionFit
    fit_maximum_fraction(const std::vector<double> &phi,
                         const std::vector<double> &K_over_E,
                         double                     b,
                         double                     phi_0,
                         double                     Z_0,
                         double                     k,
                         double                     alpha,
                         double                     phi_from);

    /// 1 - sum (y - model)^2 / sum (y - mean y)^2.
    double
    r_squared(const std::vector<double> &y, const std::vector<double> &model);

    /// subsection "Analysis": the constants of Eq. (k2) and where the models are
    /// compared with the measured K.
    struct Parameters
    {
      double b        = 0.133; ///< the single-particle law's b
      double k        = 5;     ///< of Z - Z_0 = k (phi - phi_0)^alpha
      double alpha    = 0.5;
      double fit_from = 0.85; ///< phi_max fitted and R^2 measured above this phi

      static void
      declare(dealii::ParameterHandler &prm);
      void
      parse(dealii::ParameterHandler &prm);
    };

    /// The paper's analysis of a compression's levels: K/E by finite differences,
    /// Z_0 and phi_0 of the first level, the fit of Z - Z_0, phi_max of Eq. (k2)
    /// fitted above fit_from, and the R^2 of both models there.
    struct Assessment
    {
      std::vector<double> K_over_E;
      double              phi_0 = 0, Z_0 = 0;
      CoordinationFit     coordination;
      MaximumFractionFit  maximum;
      unsigned int        points_above = 0; ///< levels with phi > fit_from, K > 0
      double              R2_k1 = 0, R2_k2 = 0;
    };
    Assessment
    assess(const std::vector<double> &phi,
           const std::vector<double> &P_over_E,
           const std::vector<double> &Z,
           const Parameters          &parameters);
  } // namespace bulk_modulus_models
} // namespace softgrain
