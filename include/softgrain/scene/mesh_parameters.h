#pragma once

#include <deal.II/base/parameter_handler.h>

namespace softgrain
{
  /// subsection "Mesh": the uniform refinement of a scene's coarse mesh, the layer of
  /// refinement at a body's boundary (contact scenes), and the largest system a run
  /// may build.
  struct MeshParameters
  {
    unsigned int refinement           = 2;
    unsigned int boundary_refinements = 0;
    double       max_dofs             = 2e6;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);

    /// DoFs of a Q_k disk (body_meshes::disk, 5 cells) after @p refinements and
    /// @p boundary_layer boundary refinements: an estimate for checking
    /// 'Mesh/Maximum DoFs' before anything is built.
    static double
    disk_dofs(unsigned int k, unsigned int refinements, unsigned int boundary_layer = 0);

    /// Throws InputError, naming the parameters, when a Q_k disk whose coarse mesh has
    /// @p coarse_faces boundary faces (4: the 5-cell disk, 12: the edge-fitted one),
    /// refined @p refinements times and with this boundary layer, has fewer than
    /// 8 boundary faces or 16 boundary nodes, too few for contact.
    void
    check_disk_carries_contact(unsigned int k,
                               unsigned int refinements,
                               unsigned int coarse_faces) const;
  };
} // namespace softgrain
