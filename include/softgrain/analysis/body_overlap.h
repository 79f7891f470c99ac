#pragma once

#include <softgrain/contact/boundary_curve.h>

#include <deal.II/base/point.h>

#include <vector>

namespace softgrain
{
  /// The overlap of bodies measured on their curved boundaries: each body's Q_k
  /// boundary curve sampled finely into a polygon, and every pair of polygons whose
  /// boxes meet clipped against each other (Boost.Geometry). This is what the contact
  /// does not see when it keeps only nodes (node to segment) or weighted gaps
  /// (mortar) out of the other body: the curved edges between them.
  struct BodyOverlap
  {
    /// the largest overlap of a pair over the smaller body's area [-]
    double max_pair_fraction = 0;
    /// the sum of the pairs' overlap areas [m^2]
    double total_area = 0;
    /// pairs with a positive overlap
    unsigned int overlapping_pairs = 0;
  };

  /// The boundary curve of one body at the node positions @p x, @p points_per_face
  /// points per face (its first node to just before its last), counter-clockwise.
  std::vector<dealii::Point<2>>
  sampled_outline(const BoundaryCurve                 &curve,
                  const std::vector<dealii::Point<2>> &x,
                  unsigned int                         points_per_face);

  /// The overlap of the bodies with the closed counter-clockwise outlines @p outlines.
  /// An outline that is not a simple polygon (an inverted boundary) throws.
  BodyOverlap
  body_overlap(const std::vector<std::vector<dealii::Point<2>>> &outlines);
} // namespace softgrain
