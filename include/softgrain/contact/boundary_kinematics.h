#pragma once

#include <softgrain/contact/boundary_curve.h>
#include <softgrain/contact/contact_candidate.h>

#include <set>
#include <vector>

namespace softgrain
{
  /// Where the boundary nodes of one body are and how fast they move (the detection's
  /// view of a body: its boundary polygon, counter-clockwise).
  struct BoundaryKinematics
  {
    std::vector<Point<2>>     position;
    std::vector<Tensor<1, 2>> velocity;
    /// its faces (for mortar and points to curve)
    const BoundaryCurve *curve = nullptr;
  };

  /// What the pair searches of one detection share: the bodies, the step, the
  /// reach of the broad phase, the forced pairs, and where the results go.
  struct PairSearch
  {
    const std::vector<BoundaryKinematics> &bodies;
    double                                 h, reach;
    const std::set<NodeAntagonist>        &forced;
    const std::set<NodeAntagonist>        &held;
    double                                *too_deep;
    std::vector<ContactCandidate>         &candidates;
    /// the curved methods: the box of every face of every body
    /// (BoundaryCurve::face_box), computed once per detection; empty otherwise
    const std::vector<std::vector<dealii::BoundingBox<2>>> &face_boxes;
  };
} // namespace softgrain
