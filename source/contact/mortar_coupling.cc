#include <softgrain/contact/mortar_coupling.h>

#include <algorithm>
#include <limits>

namespace softgrain
{
  namespace
  {
    using Terms       = std::vector<std::pair<unsigned int, double>>;
    using VectorTerms = std::vector<std::pair<unsigned int, Tensor<1, 2>>>;

    /// adds @p value to the entry of @p node (a row has a few dozen at most: a short
    /// list, not a map, on the detection's path)
    template <typename Value>
    void
    add_to(std::vector<std::pair<unsigned int, Value>> &terms,
           const unsigned int                           node,
           const Value                                 &value)
    {
      for (auto &term : terms)
        if (term.first == node)
          {
            term.second += value;
            return;
          }
      terms.emplace_back(node, value);
    }

    /// the entries by node, as the rows list them
    template <typename Value>
    void
    sort_by_node(std::vector<std::pair<unsigned int, Value>> &terms)
    {
      std::sort(terms.begin(), terms.end(), [](const auto &a, const auto &b) {
        return a.first < b.first;
      });
    }
  } // namespace

  MortarRow
  mortar_wall_row(const BoundaryCurve         &curve,
                  const std::vector<Point<2>> &x,
                  const unsigned int           a,
                  const Tensor<1, 2>          &wall_normal)
  {
    const unsigned int k = curve.degree();
    Terms              D;
    double             w = 0;
    for (const auto &[f, local] : curve.faces_of(a))
      {
        const Tensor<1, 2> chord = x[curve.face(f)[k]] - x[curve.face(f)[0]];
        if (Tensor<1, 2>({chord[1], -chord[0]}) * wall_normal >
            -MortarRow::facing_cosine * chord.norm())
          continue;
        w += curve.face_weights(f)[local];
        for (unsigned int j = 0; j <= k; ++j)
          add_to(D, curve.face(f)[j], curve.face_mass(f)[local * (k + 1) + j]);
      }
    sort_by_node(D);
    MortarRow row;
    row.weight = w;
    if (w > 0)
      for (const auto &[b, value] : D)
        row.slave.emplace_back(b, value / w);
    return row;
  }

  MortarRow
  mortar_row(const BoundaryCurve             &slave,
             const std::vector<Point<2>>     &xs,
             const unsigned int               a,
             const BoundaryCurve             &master,
             const std::vector<Point<2>>     &xm,
             const std::vector<unsigned int> &master_faces)
  {
    const unsigned int ks = slave.degree(), km = master.degree();
    VectorTerms        D, M;
    Tensor<1, 2>       normal_sum;
    double             w = 0;
    double             N[8], dN[8], Nm[8], psi_s[8];
    for (const auto &[f, local] : slave.faces_of(a))
      {
        // the pieces of [0, 1] on which the closest master face does not change
        std::vector<double> breaks = slave.multiplier_breaks();
        for (const unsigned int g : master_faces)
          for (const unsigned int end : {0u, km})
            {
              const double xi = slave.closest_point(f, xm[master.face(g)[end]], xs).first;
              if (xi > 1e-12 && xi < 1 - 1e-12)
                breaks.push_back(xi);
            }
        std::sort(breaks.begin(), breaks.end());
        for (unsigned int piece = 0; piece + 1 < breaks.size(); ++piece)
          {
            const double length = breaks[piece + 1] - breaks[piece];
            if (length < 1e-14)
              continue;
            for (unsigned int q = 0; q < slave.quadrature_points().size(); ++q)
              {
                const double xi = breaks[piece] + length * slave.quadrature_points()[q];
                slave.shape(xi, N, dN);
                slave.multiplier(xi, psi_s);
                const double dS = length * slave.quadrature_weights()[q] *
                                  slave.reference_metric(f, xi);
                Point<2> x;
                for (unsigned int i = 0; i <= ks; ++i)
                  x += N[i] * xs[slave.face(f)[i]];
                // the closest master point over the candidate faces
                double       best = std::numeric_limits<double>::max(), eta = 0;
                unsigned int face = master_faces.front();
                for (const unsigned int g : master_faces)
                  {
                    const auto [e, d2] = master.closest_point(g, x, xm);
                    if (d2 < best)
                      best = d2, eta = e, face = g;
                  }
                // only where the two surfaces face each other: a slave point beside a
                // master corner (the side of a block, the far side of a disk) is no
                // part of the contact surface
                const Tensor<1, 2> n_m = master.normal(face, eta, xm);
                if (slave.normal(f, xi, xs) * n_m > -MortarRow::facing_cosine)
                  continue;
                master.shape(eta, Nm, nullptr);
                const double       psi   = psi_s[local] * dS;
                const Tensor<1, 2> psi_n = psi * n_m;
                for (unsigned int i = 0; i <= ks; ++i)
                  add_to(D, slave.face(f)[i], Tensor<1, 2>(N[i] * psi_n));
                for (unsigned int i = 0; i <= km; ++i)
                  add_to(M, master.face(face)[i], Tensor<1, 2>(Nm[i] * psi_n));
                normal_sum += psi_n;
                w += psi;
              }
          }
      }
    sort_by_node(D);
    sort_by_node(M);
    MortarRow    row;
    const double s = normal_sum.norm();
    if (!(w > 0) || s == 0)
      return row; // no facing point: no row
    row.normal = normal_sum / s;
    row.weight = s;
    for (const auto &[b, value] : D)
      {
        row.slave_normals.emplace_back(b, value / s);
        row.gap += (value / s) * xs[b];
      }
    for (const auto &[c, value] : M)
      if (value.norm_square() != 0)
        {
          row.master_normals.emplace_back(c, value / s);
          row.gap -= (value / s) * xm[c];
        }
    return row;
  }
} // namespace softgrain
