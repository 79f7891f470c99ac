#pragma once

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>
#include <deal.II/base/polynomial.h>

#include <utility>
#include <vector>

namespace softgrain
{
  using dealii::Point;
  using dealii::Tensor;

  /// The boundary of a Q_k body as the closed chain of its faces. Face f runs
  /// counter-clockwise through the boundary nodes face(f)[0..k] (vertices first and
  /// last, the face's Gauss-Lobatto support points between), and its points are
  ///   x(xi) = sum_a N_a(xi) x_a,  xi in [0, 1],
  /// with the degree-k Lagrange basis on those points: the body's own isoparametric
  /// (curved) boundary, of which the polygon through the nodes is only the chord.
  /// The mortar integrals are taken per reference length dS, so that their weights
  /// are constants of the mesh and the multiplier is a nominal traction.
  class BoundaryCurve
  {
  public:
    BoundaryCurve() = default;

    /// @p reference: the reference positions of the boundary nodes, counter-clockwise;
    /// @p vertex_nodes: which of them are mesh vertices (consecutive vertices must be
    /// @p degree nodes apart). Throws if they are not. @p linear_multipliers: the
    /// multiplier of a node is the hat over the polygon segments next to it
    /// (piecewise linear between the faces' support points) instead of N_a.
    BoundaryCurve(unsigned int                     degree,
                  const std::vector<Point<2>>     &reference,
                  const std::vector<unsigned int> &vertex_nodes,
                  bool                             linear_multipliers = false);

    unsigned int
    degree() const
    {
      return k;
    }
    unsigned int
    n_faces() const
    {
      return faces.size();
    }
    unsigned int
    n_nodes() const
    {
      return reference_positions.size();
    }
    /// the reference position of node @p a
    const Point<2> &
    reference_position(unsigned int a) const
    {
      return reference_positions[a];
    }

    /// the k + 1 nodes of face @p f, counter-clockwise
    const std::vector<unsigned int> &
    face(unsigned int f) const
    {
      return faces[f];
    }
    /// the faces of node @p a with its index in each: one for a face-interior
    /// node, two for a vertex
    const std::vector<std::pair<unsigned int, unsigned int>> &
    faces_of(unsigned int a) const
    {
      return node_faces[a];
    }
    /// the face that holds the polygon segment from node @p s to node s + 1
    unsigned int
    face_of_segment(unsigned int s) const
    {
      return segment_face[s];
    }

    /// N_0..N_k and their first and second derivatives at @p xi
    void
    shape(double xi, double *N, double *dN, double *d2N = nullptr) const;
    /// psi_0..psi_k at @p xi: the multipliers of the face's nodes (N_i, or the hats)
    void
    multiplier(double xi, double *psi) const;
    /// where the multipliers have kinks on [0, 1] (the ends; for hats, every support
    /// point): the mortar integrals are split there
    const std::vector<double> &
    multiplier_breaks() const
    {
      return breaks;
    }
    /// x(xi) on face @p f with the node positions @p x
    Point<2>
    point(unsigned int f, double xi, const std::vector<Point<2>> &x) const;
    /// dx/dxi on face @p f
    Tensor<1, 2>
    tangent(unsigned int f, double xi, const std::vector<Point<2>> &x) const;
    /// the outward unit normal on face @p f (the tangent turned clockwise)
    Tensor<1, 2>
    normal(unsigned int f, double xi, const std::vector<Point<2>> &x) const;
    /// |dX/dxi| of the reference boundary
    double
    reference_metric(unsigned int f, double xi) const;

    /// The box of face @p f's curve with the node positions @p x: the box of its
    /// Bernstein control points, whose convex hull holds the curve. The nodes' box
    /// does not: a face bulges beyond its chord (by 0.012 d on a face of the
    /// N_p = 256 packing at P/E = 0.5, more than the alert distance).
    dealii::BoundingBox<2>
    face_box(unsigned int f, const std::vector<Point<2>> &x) const;
    /// how far face @p f's curve may stray from its chord: the largest distance of a
    /// control point from the chord (the convex hull's) [m]
    double
    face_bulge(unsigned int f, const std::vector<Point<2>> &x) const;

    /// The closest point of face @p f to @p p: its parameter (Newton on
    /// (x(xi) - p) . x'(xi) = 0 from the chord's closest point, kept in [0, 1]) and
    /// the squared distance.
    std::pair<double, double>
    closest_point(unsigned int                 f,
                  const Point<2>              &p,
                  const std::vector<Point<2>> &x) const;

    /// w_a = int psi_a dS over the faces of node a (> 0: the Gauss-Lobatto basis
    /// integrates to the Gauss-Lobatto weights, a hat to half its base)
    double
    weight(unsigned int a) const
    {
      return weights[a];
    }
    /// sum_a w_a / n_faces: the mean reference face length (the multipliers sum to
    /// 1, so the weights sum to the boundary's length) [m]
    double
    mean_face_length() const
    {
      return mean_face;
    }
    /// D^f_ij = int_f psi_i N_j dS, row-major (k + 1) x (k + 1), and w^f_i = int_f psi_i
    /// dS: the pieces of the rows of the faces that face a wall
    const std::vector<double> &
    face_mass(unsigned int f) const
    {
      return face_masses[f];
    }
    const std::vector<double> &
    face_weights(unsigned int f) const
    {
      return face_weight[f];
    }
    /// Gauss points and weights on [0, 1] for the mortar integrals of this degree
    /// (exact for the degree-2k products of a straight face)
    const std::vector<double> &
    quadrature_points() const
    {
      return q_points;
    }
    const std::vector<double> &
    quadrature_weights() const
    {
      return q_weights;
    }

  private:
    unsigned int        k      = 1;
    bool                linear = false;
    std::vector<double> support_points, breaks;
    /// (k + 1) x (k + 1), row-major: control point j = sum_a to_control[j][a] x_a
    std::vector<double>                                             to_control;
    double                                                          mean_face = 0;
    std::vector<dealii::Polynomials::Polynomial<double>>            basis;
    std::vector<Point<2>>                                           reference_positions;
    std::vector<std::vector<unsigned int>>                          faces;
    std::vector<std::vector<std::pair<unsigned int, unsigned int>>> node_faces;
    std::vector<unsigned int>                                       segment_face;
    std::vector<double>                                             weights;
    std::vector<std::vector<std::pair<unsigned int, double>>>       rows;
    std::vector<double>                                             q_points, q_weights;
    std::vector<std::vector<double>> face_masses, face_weight;
  };
} // namespace softgrain
