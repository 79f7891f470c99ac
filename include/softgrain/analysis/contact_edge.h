#pragma once

#include <softgrain/contact/boundary_curve.h>
#include <softgrain/contact/rigid_wall.h>

#include <deal.II/base/point.h>

#include <vector>

namespace softgrain
{
  /// The reference angle, from each wall's touching point, at which a disk's contact
  /// with the walls ends: between the farthest loaded node and the first free one,
  /// where the gaps of the next two free nodes extrapolate to zero with the 3/2 power
  /// of a Signorini edge (g ~ (s - s*)^(3/2)); the mean over the edges found [rad], 0
  /// if none. Angles are taken about the reference origin (the disk's centre), within
  /// pi/4 of each wall's touching direction. @p x: the nodes' current positions;
  /// @p loaded_walls: per node, bit w set if it carries a compressive force on wall w.
  double
  contact_edge_angle(const BoundaryCurve                 &curve,
                     const std::vector<dealii::Point<2>> &x,
                     const std::vector<RigidWall>        &walls,
                     const std::vector<unsigned int>     &loaded_walls);
} // namespace softgrain
