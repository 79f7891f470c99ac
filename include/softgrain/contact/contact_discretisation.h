#pragma once

#include <deal.II/base/parameter_handler.h>

namespace softgrain
{
  /// subsection "Contact discretisation": how the non-penetration and Coulomb
  /// conditions are imposed on the bodies' boundaries, against walls and between
  /// bodies (doc/contact.md).
  struct ContactDiscretisation
  {
    enum class Method
    {
      /// a constraint per boundary node against the wall or the other body's polygon
      node_to_segment,
      /// a weighted constraint per slave node, integrated over its faces on the
      /// curved Q_k boundary against the curved master (mortar)
      mortar,
      /// a constraint per sample point of each face of the curved Q_k boundary
      /// against a wall or the curved boundary of the other body, both ways
      /// (Gauss-point-to-segment on the curves)
      points_to_curve
    };
    Method method = Method::node_to_segment;
    /// mortar, k >= 2: hats over the segments between a node and its neighbours
    /// instead of the node's shape function (local rows, positive D)
    bool linear_multipliers = false;
    /// points to curve: the sample points of a face, xi_q = the Gauss-Lobatto points
    /// of points_per_face + 1 points on [0, 1] without xi = 1 (each vertex once)
    unsigned int points_per_face = 6;
    /// points to curve: a row at the middle of two neighbouring sample points where
    /// the gap between them dips below both (doc/contact.md)
    bool midpoint_rows = true;

    bool
    mortar() const
    {
      return method == Method::mortar;
    }
    bool
    points_to_curve() const
    {
      return method == Method::points_to_curve;
    }
    /// whether rows come and go with the dips between sample points, so that the
    /// detection needs the contacts that carry force
    bool
    rows_follow_dips() const
    {
      return points_to_curve() && midpoint_rows;
    }
    /// whether the contact needs the bodies' curved faces
    bool
    on_curve() const
    {
      return method != Method::node_to_segment;
    }

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };
} // namespace softgrain
