#include <softgrain/contact/boundary_curve.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace softgrain
{
  BoundaryCurve::BoundaryCurve(const unsigned int               degree,
                               const std::vector<Point<2>>     &reference,
                               const std::vector<unsigned int> &vertex_nodes,
                               const bool                       linear_multipliers)
      : k(degree)
      , linear(linear_multipliers)
      , reference_positions(reference)
  {
    const unsigned int n = reference.size();
    if (k < 1 || k > 7 || vertex_nodes.size() < 2 || n != vertex_nodes.size() * k)
      throw std::runtime_error(
          "boundary curve: " + std::to_string(n) + " boundary nodes and " +
          std::to_string(vertex_nodes.size()) + " vertices do not make faces of degree " +
          std::to_string(k) + " (a boundary with hanging nodes?)");
    // the face nodes sit at the Gauss-Lobatto points of the face (deal.II's FE_Q)
    const dealii::QGaussLobatto<1> support(k + 1);
    std::vector<dealii::Point<1>>  points = support.get_points();
    basis = dealii::Polynomials::generate_complete_Lagrange_basis(points);
    for (const auto &p : points)
      support_points.push_back(p[0]);
    breaks = linear ? support_points : std::vector<double>{0.0, 1.0};
    // the Bernstein control points from the nodes: the inverse of B_aj = b_j(s_a),
    // b_j = binom(k, j) s^j (1 - s)^(k - j)
    {
      dealii::FullMatrix<double> bernstein(k + 1, k + 1);
      for (unsigned int a = 0; a <= k; ++a)
        for (unsigned int j = 0; j <= k; ++j)
          {
            double binomial = 1;
            for (unsigned int i = 1; i <= j; ++i)
              binomial = binomial * (k - j + i) / i;
            bernstein(a, j) = binomial * std::pow(support_points[a], j) *
                              std::pow(1 - support_points[a], k - j);
          }
      bernstein.gauss_jordan();
      for (unsigned int j = 0; j <= k; ++j)
        for (unsigned int a = 0; a <= k; ++a)
          to_control.push_back(bernstein(j, a));
    }

    std::vector<unsigned int> vertices = vertex_nodes;
    std::sort(vertices.begin(), vertices.end());
    node_faces.resize(n);
    segment_face.resize(n);
    for (unsigned int f = 0; f < vertices.size(); ++f)
      {
        const unsigned int first = vertices[f];
        const unsigned int last  = vertices[(f + 1) % vertices.size()];
        if ((last + n - first) % n != k)
          throw std::runtime_error("boundary curve: vertices " + std::to_string(first) +
                                   " and " + std::to_string(last) + " are not " +
                                   std::to_string(k) + " nodes apart");
        std::vector<unsigned int> nodes(k + 1);
        for (unsigned int i = 0; i <= k; ++i)
          {
            nodes[i] = (first + i) % n;
            node_faces[nodes[i]].emplace_back(f, i);
            if (i < k)
              segment_face[nodes[i]] = f;
          }
        faces.push_back(nodes);
      }

    // Gauss points: 2k + 1 is the degree of N_a N_b x (straight face)
    const dealii::QGauss<1> gauss(k + 2);
    for (unsigned int q = 0; q < gauss.size(); ++q)
      {
        q_points.push_back(gauss.point(q)[0]);
        q_weights.push_back(gauss.weight(q));
      }

    // D^f and w^f per face, w_a = int psi_a dS, on the reference boundary, piece by
    // piece between the multiplier's kinks
    weights.assign(n, 0);
    double N[8], dN[8], psi[8];
    face_masses.assign(faces.size(), std::vector<double>((k + 1) * (k + 1), 0));
    face_weight.assign(faces.size(), std::vector<double>(k + 1, 0));
    for (unsigned int f = 0; f < faces.size(); ++f)
      for (unsigned int piece = 0; piece + 1 < breaks.size(); ++piece)
        for (unsigned int q = 0; q < q_points.size(); ++q)
          {
            const double length = breaks[piece + 1] - breaks[piece];
            const double xi     = breaks[piece] + length * q_points[q];
            shape(xi, N, dN);
            multiplier(xi, psi);
            const double dS = length * q_weights[q] * reference_metric(f, xi);
            for (unsigned int i = 0; i <= k; ++i)
              {
                weights[faces[f][i]] += psi[i] * dS;
                face_weight[f][i] += psi[i] * dS;
                for (unsigned int j = 0; j <= k; ++j)
                  face_masses[f][i * (k + 1) + j] += psi[i] * N[j] * dS;
              }
          }
    for (unsigned int a = 0; a < n; ++a)
      mean_face = mean_face + weights[a] / faces.size();
    for (unsigned int a = 0; a < n; ++a)
      if (!(weights[a] > 0))
        throw std::runtime_error("boundary curve: node " + std::to_string(a) +
                                 " has the weight " + std::to_string(weights[a]));
  }

  void
  BoundaryCurve::shape(const double xi, double *N, double *dN, double *d2N) const
  {
    // no allocation: this runs for every quadrature point and closest-point iterate
    double values[3];
    for (unsigned int i = 0; i <= k; ++i)
      {
        basis[i].value(xi, 2, values);
        N[i] = values[0];
        if (dN)
          dN[i] = values[1];
        if (d2N)
          d2N[i] = values[2];
      }
  }

  void
  BoundaryCurve::multiplier(const double xi, double *psi) const
  {
    if (!linear)
      {
        shape(xi, psi, nullptr);
        return;
      }
    // the hats of the face's support points
    for (unsigned int i = 0; i <= k; ++i)
      psi[i] = 0;
    unsigned int i = 0;
    while (i + 1 < k && xi > support_points[i + 1])
      ++i;
    const double t =
        (xi - support_points[i]) / (support_points[i + 1] - support_points[i]);
    psi[i]     = 1 - t;
    psi[i + 1] = t;
  }

  Point<2>
  BoundaryCurve::point(const unsigned int           f,
                       const double                 xi,
                       const std::vector<Point<2>> &x) const
  {
    double N[8];
    shape(xi, N, nullptr);
    Point<2> p;
    for (unsigned int i = 0; i <= k; ++i)
      p += N[i] * x[faces[f][i]];
    return p;
  }

  Tensor<1, 2>
  BoundaryCurve::tangent(const unsigned int           f,
                         const double                 xi,
                         const std::vector<Point<2>> &x) const
  {
    double N[8], dN[8];
    shape(xi, N, dN);
    Tensor<1, 2> t;
    for (unsigned int i = 0; i <= k; ++i)
      t += dN[i] * x[faces[f][i]];
    return t;
  }

  Tensor<1, 2>
  BoundaryCurve::normal(const unsigned int           f,
                        const double                 xi,
                        const std::vector<Point<2>> &x) const
  {
    const Tensor<1, 2> t = tangent(f, xi, x);
    return Tensor<1, 2>({t[1], -t[0]}) / t.norm();
  }

  double
  BoundaryCurve::reference_metric(const unsigned int f, const double xi) const
  {
    return tangent(f, xi, reference_positions).norm();
  }

  dealii::BoundingBox<2>
  BoundaryCurve::face_box(const unsigned int f, const std::vector<Point<2>> &x) const
  {
    // the ends are control points
    dealii::BoundingBox<2> b(std::make_pair(x[faces[f][0]], x[faces[f][0]]));
    b.merge_with(dealii::BoundingBox<2>(std::make_pair(x[faces[f][k]], x[faces[f][k]])));
    for (unsigned int j = 1; j < k; ++j)
      {
        Point<2> c;
        for (unsigned int a = 0; a <= k; ++a)
          c += to_control[j * (k + 1) + a] * x[faces[f][a]];
        b.merge_with(dealii::BoundingBox<2>(std::make_pair(c, c)));
      }
    return b;
  }

  double
  BoundaryCurve::face_bulge(const unsigned int f, const std::vector<Point<2>> &x) const
  {
    const Point<2>    &a = x[faces[f][0]], &b = x[faces[f][k]];
    const Tensor<1, 2> chord = b - a;
    double             bulge = 0;
    for (unsigned int j = 1; j < k; ++j)
      {
        Point<2> c;
        for (unsigned int i = 0; i <= k; ++i)
          c += to_control[j * (k + 1) + i] * x[faces[f][i]];
        const double t =
            std::clamp((c - a) * chord / std::max(chord.norm_square(), 1e-300), 0.0, 1.0);
        bulge = std::max(bulge, (c - (a + t * chord)).norm());
      }
    return bulge;
  }

  std::pair<double, double>
  BoundaryCurve::closest_point(const unsigned int           f,
                               const Point<2>              &p,
                               const std::vector<Point<2>> &x) const
  {
    const Point<2>    &a = x[faces[f][0]], &b = x[faces[f][k]];
    const Tensor<1, 2> chord = b - a;
    double             xi =
        std::clamp((p - a) * chord / std::max(chord.norm_square(), 1e-300), 0.0, 1.0);
    double N[8], dN[8], d2N[8];
    for (unsigned int it = 0; it < 30; ++it)
      {
        shape(xi, N, dN, d2N);
        Point<2>     c;
        Tensor<1, 2> t, dt;
        for (unsigned int i = 0; i <= k; ++i)
          {
            c += N[i] * x[faces[f][i]];
            t += dN[i] * x[faces[f][i]];
            dt += d2N[i] * x[faces[f][i]];
          }
        const double r    = (c - p) * t;
        const double dr   = t * t + (c - p) * dt;
        double       next = dr > 0 ? xi - r / dr : xi - r / (t * t);
        next              = std::clamp(next, 0.0, 1.0);
        const bool done   = std::abs(next - xi) < 1e-15;
        xi                = next;
        if (done)
          break;
      }
    return {xi, (point(f, xi, x) - p).norm_square()};
  }
} // namespace softgrain
