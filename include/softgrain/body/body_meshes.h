#pragma once

#include <deal.II/grid/tria.h>

namespace softgrain
{
  /// Meshes of single bodies. Boundary ids and manifolds are documented per function;
  /// curved boundaries carry a SphericalManifold so that refinement and the
  /// higher-order mapping follow the exact circle.
  namespace body_meshes
  {
    /// Disk of given centre and radius: deal.II's hyper_ball (5 cells), spherical
    /// manifold (id 0) on the boundary, transfinite interpolation inside; boundary id 0.
    void
    disk(dealii::Triangulation<2> &tria,
         const dealii::Point<2>   &center,
         double                    radius,
         unsigned int              n_refinements);

    /// Disk whose coarse mesh has boundary vertices at the angles omega +- @p edge_angle
    /// [rad] around each axis direction omega = 0, pi/2, pi, 3 pi/2 (and at the
    /// diagonals): a 3 x 3 grid of cells in the middle and a ring of 12 cells. Set to
    /// the reference angle at which the contact with a wall ends, it puts a vertex at
    /// that free boundary on every refinement, so the contact edge's singularity sits
    /// at a vertex of nested meshes instead of wandering between the nodes. Spherical
    /// manifold (id 0) on the ring's faces that touch the circle, transfinite
    /// interpolation (id 1) inside the ring cells, flat in the middle; boundary id 0. 0 <
    /// edge_angle < pi/4 (strictly, with some room).
    void
    disk_with_edges(dealii::Triangulation<2> &tria,
                    const dealii::Point<2>   &center,
                    double                    radius,
                    double                    edge_angle,
                    unsigned int              n_refinements);

    /// @p m times, every cell with a face on the boundary is refined: the boundary
    /// faces become 2^m times shorter, and the hanging nodes stay inside (the
    /// triangulation keeps one level between neighbours).
    void
    refine_boundary_layer(dealii::Triangulation<2> &tria, unsigned int m);

    /// Quarter of the annulus A <= |X| <= B in the first quadrant (3 cells per
    /// coarse layer, radial refinement follows the manifold). Boundary ids: 0 inner
    /// circle, 1 outer circle, 2 the edge on the y axis (x = 0), 3 the edge on the x
    /// axis (y = 0).
    void
    quarter_annulus(dealii::Triangulation<2> &tria,
                    double                    inner_radius,
                    double                    outer_radius,
                    unsigned int              n_refinements);

    /// Cook's membrane: the trapezoid (0,0), (48,44), (48,60), (0,44) with
    /// 2^n_refinements cells along each edge. Boundary ids: 1 left edge (x = 0),
    /// 2 right edge (x = 48), 0 elsewhere.
    void
    cook_membrane(dealii::Triangulation<2> &tria, unsigned int n_refinements);
  } // namespace body_meshes
} // namespace softgrain
