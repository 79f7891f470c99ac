#include <softgrain/analysis/bulk_modulus_models.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <unsupported/Eigen/NumericalDiff>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  namespace bulk_modulus_models
  {
    std::vector<double>
    finite_difference(const std::vector<double> &phi, const std::vector<double> &P)
    {
      std::vector<double> K(phi.size(), 0.0);
      for (std::size_t i = 0; i < phi.size(); ++i)
        {
          const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < phi.size() ? i + 1 : i;
          if (a != b && phi[b] != phi[a])
            K[i] = phi[i] * (P[b] - P[a]) / (phi[b] - phi[a]);
        }
      return K;
    }

    double
    equation_k1(const double phi, const double Z, const double phi_0, const double Z_0)
    {
      return Z * phi / (4 * M_PI) * (2.5 - phi_0 / phi) - Z_0 * phi / (8 * M_PI);
    }

    double
    equation_k2(const double phi,
                const double b,
                const double phi_max,
                const double phi_0,
                const double Z_0,
                const double k,
                const double alpha)
    {
      return b * phi * phi / (2 * M_PI * (phi_max - phi)) *
             (Z_0 + k * std::pow(std::max(phi - phi_0, 0.0), alpha));
    }

    double
    r_squared(const std::vector<double> &y, const std::vector<double> &model)
    {
      if (y.empty())
        return 0;
      double mean = 0;
      for (const double v : y)
        mean += v / y.size();
      double res = 0, tot = 0;
      for (std::size_t i = 0; i < y.size(); ++i)
        {
          res += (y[i] - model[i]) * (y[i] - model[i]);
          tot += (y[i] - mean) * (y[i] - mean);
        }
      return tot > 0 ? 1 - res / tot : 0;
    }

    namespace
    {
      /// standard errors from J^T J at the optimum (residual variance s^2)
      Eigen::VectorXd
      standard_errors(const Eigen::MatrixXd &J, const Eigen::VectorXd &f)
      {
        const long      dof = std::max<long>(f.size() - J.cols(), 1);
        const double    s2  = f.squaredNorm() / dof;
        Eigen::MatrixXd cov = (J.transpose() * J).inverse() * s2;
        return cov.diagonal().cwiseAbs().cwiseSqrt();
      }

      struct CoordinationResiduals : Eigen::DenseFunctor<double>
      {
        CoordinationResiduals(std::vector<double> x_, std::vector<double> y_)
            : Eigen::DenseFunctor<double>(2, x_.size())
            , x(std::move(x_))
            , y(std::move(y_))
        {
        }
        int
        operator()(const InputType &p, ValueType &f) const
        {
          for (std::size_t i = 0; i < x.size(); ++i)
            f(i) = p(0) * std::pow(x[i], p(1)) - y[i];
          return 0;
        }
        std::vector<double> x, y; ///< phi - phi_0, Z - Z_0
      };

      struct MaximumResiduals : Eigen::DenseFunctor<double>
      {
        MaximumResiduals(std::vector<double> phi_,
                         std::vector<double> K_,
                         double              b_,
                         double              phi_0_,
                         double              Z_0_,
                         double              k_,
                         double              alpha_)
            : Eigen::DenseFunctor<double>(1, phi_.size())
            , phi(std::move(phi_))
            , K(std::move(K_))
            , b(b_)
            , phi_0(phi_0_)
            , Z_0(Z_0_)
            , k(k_)
            , alpha(alpha_)
        {
        }
        int
        operator()(const InputType &p, ValueType &f) const
        {
          const double top =
              std::max(p(0), *std::max_element(phi.begin(), phi.end()) + 1e-9);
          for (std::size_t i = 0; i < phi.size(); ++i)
            f(i) = equation_k2(phi[i], b, top, phi_0, Z_0, k, alpha) / K[i] - 1;
          return 0;
        }
        std::vector<double> phi, K;
        double              b, phi_0, Z_0, k, alpha;
      };
    } // namespace

    CoordinationFit
    fit_coordination(const std::vector<double> &phi,
                     const std::vector<double> &Z,
                     const double               phi_0,
                     const double               Z_0)
    {
      CoordinationFit     fit;
      std::vector<double> x, y;
      for (std::size_t i = 0; i < phi.size(); ++i)
        if (phi[i] > phi_0)
          {
            x.push_back(phi[i] - phi_0);
            y.push_back(Z[i] - Z_0);
          }
      if (x.size() < 3)
        return fit;
      CoordinationResiduals                       functor(x, y);
      Eigen::NumericalDiff<CoordinationResiduals> diff(functor);
      Eigen::LevenbergMarquardt<decltype(diff)>   lm(diff);
      Eigen::VectorXd                             p(2);
      p << 5, 0.5; // the paper's values as the starting point
      const auto status = lm.minimize(p);
      fit.k             = p(0);
      fit.alpha         = p(1);
      Eigen::VectorXd f(x.size());
      functor(p, f);
      Eigen::MatrixXd J(x.size(), 2);
      diff.df(p, J);
      const auto errors = standard_errors(J, f);
      fit.k_error       = errors(0);
      fit.alpha_error   = errors(1);
      std::vector<double> model(x.size());
      for (std::size_t i = 0; i < x.size(); ++i)
        model[i] = fit.k * std::pow(x[i], fit.alpha);
      fit.r_squared = r_squared(y, model);
      fit.converged = status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters &&
                      std::isfinite(fit.k) && std::isfinite(fit.alpha);
      return fit;
    }

    MaximumFractionFit
    fit_maximum_fraction(const std::vector<double> &phi,
                         const std::vector<double> &K,
                         const double               b,
                         const double               phi_0,
                         const double               Z_0,
                         const double               k,
                         const double               alpha,
                         const double               phi_from)
    {
      MaximumFractionFit  fit;
      std::vector<double> x, y;
      for (std::size_t i = 0; i < phi.size(); ++i)
        if (phi[i] >= phi_from && K[i] > 0)
          {
            x.push_back(phi[i]);
            y.push_back(K[i]);
          }
      if (x.size() < 2)
        return fit;
      MaximumResiduals                          functor(x, y, b, phi_0, Z_0, k, alpha);
      Eigen::NumericalDiff<MaximumResiduals>    diff(functor);
      Eigen::LevenbergMarquardt<decltype(diff)> lm(diff);
      Eigen::VectorXd                           p(1);
      p << std::min(1.0, *std::max_element(x.begin(), x.end()) + 0.05);
      const auto status = lm.minimize(p);
      fit.phi_max       = std::max(p(0), *std::max_element(x.begin(), x.end()) + 1e-9);
      Eigen::VectorXd f(x.size());
      functor(p, f);
      Eigen::MatrixXd J(x.size(), 1);
      diff.df(p, J);
      fit.phi_max_error = standard_errors(J, f)(0);
      std::vector<double> model(x.size());
      for (std::size_t i = 0; i < x.size(); ++i)
        model[i] = equation_k2(x[i], b, fit.phi_max, phi_0, Z_0, k, alpha);
      fit.r_squared = r_squared(y, model);
      fit.converged = status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters &&
                      std::isfinite(fit.phi_max);
      return fit;
    }

    void
    Parameters::declare(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Analysis");
      prm.declare_entry("Single-particle b",
                        "0.133",
                        Patterns::Double(1e-3, 10),
                        "b of the single-particle law used in Eq. (k2); the default is "
                        "the value prm/single_particle.prm measures (the paper: 0.12) "
                        "[-].");
      prm.declare_entry("Model k",
                        "5",
                        Patterns::Double(0, 100),
                        "k of Z - Z_0 = k (phi - phi_0)^alpha in Eq. (k2) (the paper: "
                        "5) [-].");
      prm.declare_entry("Model alpha",
                        "0.5",
                        Patterns::Double(0.01, 10),
                        "alpha in Eq. (k2) (the paper: 0.5) [-].");
      prm.declare_entry("Fit above solid fraction",
                        "0.85",
                        Patterns::Double(0, 1),
                        "phi_max of Eq. (k2) is fitted, and the R^2 of Eqs. (k1) and "
                        "(k2) measured, on the levels with phi above this [-].");
      prm.leave_subsection();
    }

    void
    Parameters::parse(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Analysis");
      b        = prm.get_double("Single-particle b");
      k        = prm.get_double("Model k");
      alpha    = prm.get_double("Model alpha");
      fit_from = prm.get_double("Fit above solid fraction");
      prm.leave_subsection();
    }

    Assessment
    assess(const std::vector<double> &phi,
           const std::vector<double> &P,
           const std::vector<double> &Z,
           const Parameters          &parameters)
    {
      Assessment a;
      a.K_over_E     = finite_difference(phi, P);
      a.phi_0        = phi.front();
      a.Z_0          = Z.front();
      a.coordination = fit_coordination(phi, Z, a.phi_0, a.Z_0);
      a.maximum      = fit_maximum_fraction(phi,
                                       a.K_over_E,
                                       parameters.b,
                                       a.phi_0,
                                       a.Z_0,
                                       parameters.k,
                                       parameters.alpha,
                                       parameters.fit_from);
      std::vector<double> K_high, k1_high, k2_high;
      for (std::size_t l = 0; l < phi.size(); ++l)
        if (phi[l] > parameters.fit_from && a.K_over_E[l] > 0)
          {
            K_high.push_back(a.K_over_E[l]);
            k1_high.push_back(equation_k1(phi[l], Z[l], a.phi_0, a.Z_0));
            k2_high.push_back(equation_k2(phi[l],
                                          parameters.b,
                                          a.maximum.phi_max,
                                          a.phi_0,
                                          a.Z_0,
                                          parameters.k,
                                          parameters.alpha));
          }
      a.points_above = K_high.size();
      a.R2_k1        = r_squared(K_high, k1_high);
      a.R2_k2        = r_squared(K_high, k2_high);
      return a;
    }
  } // namespace bulk_modulus_models
} // namespace softgrain
