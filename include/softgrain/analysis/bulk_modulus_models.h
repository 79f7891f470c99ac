#pragma once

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
  } // namespace bulk_modulus_models
} // namespace softgrain
