#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <vector>

namespace softgrain
{
  using dealii::Point;
  using dealii::Tensor;

  /// Contact between deformable bodies: node-to-segment, the boundary support points of
  /// one body against the boundary polygon (support points in counter-clockwise order)
  /// of the other; with two passes each body of a pair is candidate and antagonist once.
  namespace BodyContact
  {
    /// subsection "Body contact"
    struct Parameters
    {
      bool   enabled        = false;
      double friction       = 0;
      bool   two_passes     = true;
      bool   spline_surface = false;

      static void
      declare(dealii::ParameterHandler &prm);
      void
      parse(dealii::ParameterHandler &prm);
    };

    /// The closest point of a closed counter-clockwise polygon to a point x.
    struct Projection
    {
      unsigned int segment = 0; ///< from vertex segment to vertex segment + 1 (mod n)
      double       xi      = 0; ///< in [0, 1] along the segment
      Tensor<1, 2> normal;      ///< outward unit normal of the segment
      double       gap = 0;     ///< normal . (x - closest point), negative inside
    };

    /// Closest point of the closed polygon (counter-clockwise) to @p x.
    Projection
    project_on_polygon(const Point<2> &x, const std::vector<Point<2>> &polygon);

    /// Closest point of segment @p s of the polygon to @p x; the gap is measured to
    /// the segment's line (signed, negative inside).
    Projection
    project_on_segment(const Point<2>              &x,
                       const std::vector<Point<2>> &polygon,
                       unsigned int                 s);

    /// Whether vertex @p v of the counter-clockwise polygon is reflex (the body is
    /// concave there): a node in the notch must stay outside both segments' lines,
    /// so one linearised segment lets it slide into the other.
    bool
    is_reflex_vertex(const std::vector<Point<2>> &polygon, unsigned int v);

    /// Closest point on the closed C1 Catmull-Rom spline through the polygon's
    /// vertices: on segment s, p(xi) = sum_k weights[k] vertex[s - 1 + k], k = 0..3.
    /// Its normal is continuous from segment to segment and is the gradient of the gap
    /// (d gap / d x = normal, d gap / d vertex = -weight normal at the closest point),
    /// so frictionless sliding past a vertex neither turns the contact force by the
    /// polygon's vertex angle nor makes it non-conservative.
    struct SplineProjection : Projection
    {
      double weights[4] = {0, 0, 0, 0};
    };

    SplineProjection
    project_on_spline(const Point<2> &x, const std::vector<Point<2>> &polygon);
  } // namespace BodyContact
} // namespace softgrain
