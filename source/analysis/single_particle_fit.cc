#include <softgrain/analysis/single_particle_fit.h>
#include <softgrain/base/exceptions.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  double
  SingleParticleFit::pressure_over_E(const double phi, const double phi_0) const
  {
    return -b * std::log((phi_max - phi) / (phi_max - phi_0));
  }

  namespace
  {
    /// residuals b ln((x1 - phi)/(x1 - phi_0)) + P, unknowns x = (b, phi_max)
    struct LawResiduals : Eigen::DenseFunctor<double>
    {
      LawResiduals(const std::vector<double> &phi_,
                   const std::vector<double> &p_,
                   const double               phi_0_)
          : Eigen::DenseFunctor<double>(2, phi_.size())
          , phi(phi_)
          , p(p_)
          , phi_0(phi_0_)
      {
      }

      int
      operator()(const InputType &x, ValueType &f) const
      {
        const double top =
            std::max(x(1), *std::max_element(phi.begin(), phi.end()) + 1e-12);
        for (std::size_t i = 0; i < phi.size(); ++i)
          f(i) = x(0) * std::log((top - phi[i]) / (top - phi_0)) + p[i];
        return 0;
      }

      int
      df(const InputType &x, JacobianType &J) const
      {
        for (std::size_t i = 0; i < phi.size(); ++i)
          {
            const double a = x(1) - phi[i], c = x(1) - phi_0;
            J(i, 0) = std::log(a / c);
            J(i, 1) = x(0) * (1.0 / a - 1.0 / c);
          }
        return 0;
      }

      const std::vector<double> &phi, &p;
      double                     phi_0;
    };
  } // namespace

  SingleParticleFit
  fit_single_particle_law(const std::vector<double> &phi,
                          const std::vector<double> &pressure_over_E,
                          const double               phi_0)
  {
    if (phi.size() != pressure_over_E.size() || phi.size() < 3)
      throw SolverFailure("single-particle fit needs at least three (phi, P/E) points");
    SingleParticleFit fit;
    fit.n_points = phi.size();
    LawResiduals    functor(phi, pressure_over_E, phi_0);
    const double    phi_top = *std::max_element(phi.begin(), phi.end());
    Eigen::VectorXd x(2);
    // start: phi_max a little above the densest state, b from the last point
    x(1) = phi_top + 0.25 * (1.0 - phi_top) + 1e-3;
    x(0) = -pressure_over_E.back() / std::log((x(1) - phi.back()) / (x(1) - phi_0));
    Eigen::LevenbergMarquardt<LawResiduals> lm(functor);
    lm.setXtol(1e-14);
    lm.setFtol(1e-14);
    lm.setMaxfev(10000);
    const auto status = lm.minimize(x);
    fit.converged = status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters &&
                    x(1) > phi_top;
    fit.b       = x(0);
    fit.phi_max = x(1);

    Eigen::VectorXd f(phi.size());
    functor(x, f);
    Eigen::MatrixXd J(phi.size(), 2);
    functor.df(x, J);
    const double ssr = f.squaredNorm();
    const double mean =
        Eigen::Map<const Eigen::VectorXd>(pressure_over_E.data(), pressure_over_E.size())
            .mean();
    double sst = 0;
    for (const double p : pressure_over_E)
      sst += (p - mean) * (p - mean);
    fit.r_squared = sst > 0 ? 1.0 - ssr / sst : 1.0;
    if (phi.size() > 2)
      {
        const Eigen::Matrix2d covariance =
            (ssr / (phi.size() - 2)) * (J.transpose() * J).inverse();
        fit.b_error       = std::sqrt(std::max(0.0, covariance(0, 0)));
        fit.phi_max_error = std::sqrt(std::max(0.0, covariance(1, 1)));
      }
    return fit;
  }
} // namespace softgrain
