#include <softgrain/analysis/hertz_pressure.h>

#include <deal.II/base/quadrature_lib.h>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  double
  hertz_half_width(const NeoHookeanPlaneStrain &law, const double P, const double R)
  {
    const double E  = law.youngs_modulus();
    const double nu = (3 * law.bulk_modulus() - 2 * law.shear_modulus()) /
                      (2 * (3 * law.bulk_modulus() + law.shear_modulus()));
    return std::sqrt(4 * P * R * (1 - nu * nu) / (M_PI * E));
  }

  HertzPressure
  hertz_pressure(const BoundaryCurve         &curve,
                 const std::vector<Point<2>> &x,
                 const std::vector<double>   &traction,
                 const double                 centre,
                 const double                 P,
                 const double                 a)
  {
    const double p0    = 2 * P / (M_PI * a);
    const auto   exact = [&](const double x) {
      return p0 * std::sqrt(std::max(0.0, 1 - (x - centre) * (x - centre) / (a * a)));
    };
    double middle = 0; // the body's mid-height: below it, the plate's side
    for (const auto &p : x)
      middle += p[1] / x.size();
    const auto near_plate = [&](const unsigned int n) {
      return traction[n] > 0 ||
             (std::abs(x[n][0] - centre) < 1.5 * a && x[n][1] < middle);
    };
    // the pressure has a square-root edge: many points per face
    const dealii::QGauss<1> gauss(16);
    double                  error = 0, norm = 0, m0 = 0, m1 = 0, m2 = 0, psi[8];
    for (unsigned int face = 0; face < curve.n_faces(); ++face)
      {
        const auto &nodes = curve.face(face);
        if (std::none_of(nodes.begin(), nodes.end(), near_plate))
          continue;
        for (unsigned int q = 0; q < gauss.size(); ++q)
          {
            const double xi = gauss.point(q)[0];
            curve.multiplier(xi, psi);
            double p_h = 0;
            for (unsigned int i = 0; i < nodes.size(); ++i)
              p_h += traction[nodes[i]] * psi[i];
            const Tensor<1, 2> t  = curve.tangent(face, xi, x);
            const double       ds = t.norm() * gauss.weight(q);
            p_h *= curve.reference_metric(face, xi) / t.norm();
            const double x_q = curve.point(face, xi, x)[0];
            const double p   = exact(x_q);
            error += (p_h - p) * (p_h - p) * ds;
            norm += p * p * ds;
            m0 += p_h * ds;
            m1 += p_h * x_q * ds;
            m2 += p_h * x_q * x_q * ds;
          }
      }
    HertzPressure result;
    for (unsigned int n = 0; n < x.size(); ++n)
      if (near_plate(n))
        result.profile.push_back({{x[n][0] - centre, traction[n], exact(x[n][0])}});
    std::sort(result.profile.begin(), result.profile.end());
    // a Hertz pressure has int p x^2 / int p = a^2 / 4 about its centre
    result.half_width = 2 * std::sqrt(std::max(0.0, m2 / m0 - (m1 / m0) * (m1 / m0)));
    result.error      = std::sqrt(error / norm);
    return result;
  }
} // namespace softgrain
