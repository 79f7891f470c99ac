#include <softgrain/analysis/manufactured_solution.h>

#include <deal.II/lac/vector.h>

#include <cmath>

namespace softgrain
{
  ManufacturedDisplacement::ManufacturedDisplacement(const Field  field_,
                                                     const double amplitude)
      : Function<2>(2)
      , field(field_)
      , alpha(amplitude)
  {
  }

  double
  ManufacturedDisplacement::value(const Point<2> &p, const unsigned int component) const
  {
    const double X = p[0], Y = p[1];
    if (field == Field::general)
      return component == 0 ? alpha * std::sin(1.3 * X) * std::cos(0.7 * Y)
                            : alpha * std::cos(0.9 * X) * std::sin(1.1 * Y);
    return component == 0 ? alpha * std::sin(Y)
                          : alpha * std::sin(X + alpha * std::sin(Y));
  }

  Tensor<1, 2>
  ManufacturedDisplacement::gradient(const Point<2>    &p,
                                     const unsigned int component) const
  {
    const double X = p[0], Y = p[1];
    Tensor<1, 2> g;
    if (field == Field::general)
      {
        if (component == 0)
          {
            g[0] = alpha * 1.3 * std::cos(1.3 * X) * std::cos(0.7 * Y);
            g[1] = -alpha * 0.7 * std::sin(1.3 * X) * std::sin(0.7 * Y);
          }
        else
          {
            g[0] = -alpha * 0.9 * std::sin(0.9 * X) * std::sin(1.1 * Y);
            g[1] = alpha * 1.1 * std::cos(0.9 * X) * std::cos(1.1 * Y);
          }
        return g;
      }
    if (component == 0)
      {
        g[0] = 0;
        g[1] = alpha * std::cos(Y);
      }
    else
      {
        const double s = X + alpha * std::sin(Y);
        g[0]           = alpha * std::cos(s);
        g[1]           = alpha * std::cos(s) * alpha * std::cos(Y);
      }
    return g;
  }

  Tensor<2, 2>
  ManufacturedDisplacement::second_derivatives(const Point<2>    &p,
                                               const unsigned int component) const
  {
    const double X = p[0], Y = p[1];
    Tensor<2, 2> h;
    if (field == Field::general)
      {
        if (component == 0)
          {
            h[0][0] = -alpha * 1.69 * std::sin(1.3 * X) * std::cos(0.7 * Y);
            h[0][1] = h[1][0] =
                -alpha * 1.3 * 0.7 * std::cos(1.3 * X) * std::sin(0.7 * Y);
            h[1][1] = -alpha * 0.49 * std::sin(1.3 * X) * std::cos(0.7 * Y);
          }
        else
          {
            h[0][0] = -alpha * 0.81 * std::cos(0.9 * X) * std::sin(1.1 * Y);
            h[0][1] = h[1][0] =
                -alpha * 0.9 * 1.1 * std::sin(0.9 * X) * std::cos(1.1 * Y);
            h[1][1] = -alpha * 1.21 * std::cos(0.9 * X) * std::sin(1.1 * Y);
          }
        return h;
      }
    if (component == 0)
      h[1][1] = -alpha * std::sin(Y);
    else
      {
        const double s  = X + alpha * std::sin(Y);
        const double ds = alpha * std::cos(Y); // ds/dY
        h[0][0]         = -alpha * std::sin(s);
        h[0][1] = h[1][0] = -alpha * std::sin(s) * ds;
        h[1][1] =
            -alpha * std::sin(s) * ds * ds + alpha * std::cos(s) * (-alpha * std::sin(Y));
      }
    return h;
  }

  Tensor<2, 2>
  ManufacturedDisplacement::displacement_gradient(const Point<2> &p) const
  {
    Tensor<2, 2> G;
    for (unsigned int c = 0; c < 2; ++c)
      G[c] = gradient(p, c);
    return G;
  }

  ManufacturedBodyForce::ManufacturedBodyForce(
      const ManufacturedDisplacement &displacement, const NeoHookeanPlaneStrain &material)
      : Function<2>(2)
      , u(displacement)
      , law(material)
  {
  }

  void
  ManufacturedBodyForce::vector_value(const Point<2> &p, Vector<double> &values) const
  {
    Tensor<2, 2> F = u.displacement_gradient(p);
    F[0][0] += 1.0;
    F[1][1] += 1.0;
    Tensor<2, 2> P;
    Tensor<4, 2> A;
    law.stress_and_tangent(F, P, A);
    const std::array<Tensor<2, 2>, 2> h = {
        {u.second_derivatives(p, 0), u.second_derivatives(p, 1)}};
    // (Div P)_i = A_iJkL dF_kL/dX_J = A_iJkL u_k,LJ
    for (unsigned int i = 0; i < 2; ++i)
      {
        double div = 0;
        for (unsigned int J = 0; J < 2; ++J)
          for (unsigned int k = 0; k < 2; ++k)
            for (unsigned int L = 0; L < 2; ++L)
              div += A[i][J][k][L] * h[k][L][J];
        values(i) = -div;
      }
  }

  double
  ManufacturedBodyForce::value(const Point<2> &p, const unsigned int component) const
  {
    Vector<double> v(2);
    vector_value(p, v);
    return v(component);
  }
} // namespace softgrain
