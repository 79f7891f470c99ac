#pragma once

#include <vector>

namespace softgrain
{
  /// The paper's single-particle law P/E = -b ln((phi_max - phi) / (phi_max - phi_0)),
  /// fitted by Levenberg-Marquardt (Eigen) to measured (phi, P/E) pairs.
  struct SingleParticleFit
  {
    double       b             = 0;
    double       phi_max       = 0;
    double       b_error       = 0; ///< standard error from the Jacobian at the optimum
    double       phi_max_error = 0;
    double       r_squared     = 0;
    unsigned int n_points      = 0;
    bool         converged     = false;

    /// The law's P/E at @p phi.
    double
    pressure_over_E(double phi, double phi_0) const;
  };

  /// Fits b and phi_max with phi_0 fixed; needs at least three points with phi > phi_0.
  SingleParticleFit
  fit_single_particle_law(const std::vector<double> &phi,
                          const std::vector<double> &pressure_over_E,
                          double                     phi_0);
} // namespace softgrain
