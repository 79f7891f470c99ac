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
      mortar
    };
    Method method = Method::node_to_segment;
    /// mortar, k >= 2: hats over the segments between a node and its neighbours
    /// instead of the node's shape function (local rows, positive D)
    bool linear_multipliers = false;

    bool
    mortar() const
    {
      return method == Method::mortar;
    }

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };
} // namespace softgrain
