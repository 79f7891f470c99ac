#include <softgrain/base/exceptions.h>
#include <softgrain/scene/mesh_parameters.h>

#include <cmath>

namespace softgrain
{
  void
  MeshParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Mesh");
    prm.declare_entry("Global refinement",
                      "2",
                      Patterns::Integer(0, 10),
                      "Uniform refinements of the scene's coarse mesh [-].");
    prm.declare_entry(
        "Boundary refinements",
        "0",
        Patterns::Integer(0, 6),
        "Contact scenes: extra refinements, after all others, of every cell of a body "
        "with a face on its boundary: a graded layer whose boundary faces are 2^m times "
        "shorter. The contact edges then lie on a fine boundary mesh wherever they "
        "travel during a compression (the single particle's P(phi) converges without "
        "the level-to-level alternation of a coarse boundary), and the curved faces "
        "between contact nodes bulge less past the polygon node-to-segment sees. The "
        "verification scenes refuse it [-].");
    prm.declare_entry("Maximum DoFs",
                      "2000000",
                      Patterns::Double(1, 1e9),
                      "Largest displacement system a run may build (all bodies "
                      "together) [-]; larger requests are refused before anything is "
                      "written.");
    prm.leave_subsection();
  }

  void
  MeshParameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    refinement           = prm.get_integer("Global refinement");
    boundary_refinements = prm.get_integer("Boundary refinements");
    max_dofs             = prm.get_double("Maximum DoFs");
    prm.leave_subsection();
  }

  double
  MeshParameters::disk_dofs(const unsigned int k,
                            const unsigned int refinements,
                            const unsigned int boundary_layer)
  {
    // each layer splits the ~4 2^(r + i) boundary cells (and their smoothing
    // neighbours) in four: ~12 2^(r + i) new cells of ~2.5 k^2 DoFs
    const double layer_cells =
        12.0 * std::pow(2.0, refinements) * (std::pow(2.0, boundary_layer) - 1);
    return 2.0 * std::pow(k * std::sqrt(5.0 * std::pow(4.0, refinements)) + 1, 2) +
           2.5 * k * k * layer_cells;
  }

  void
  MeshParameters::check_disk_carries_contact(const unsigned int k,
                                             const unsigned int refinements,
                                             const unsigned int coarse_faces) const
  {
    // the contact sees the polygon through the boundary nodes: 8 nodes hold 90 % of
    // the disk's area, 16 hold 97.4 %. On the 5-cell disk of refinement 0 (4 faces)
    // the single-particle run passed through the walls: phi_p = 1.17, 1.38 and 1.04
    // at P/E = 0.5 for Q2, Q3 and Q4, and no fit of the law; Q1 at refinement 1 (8
    // nodes) reached phi_p = 1.00 with b = 0.088 (the converged curve: 0.127)
    const unsigned int faces = coarse_faces << (refinements + boundary_refinements);
    if (faces < 8 || faces * k < 16)
      throw InputError(
          "parameter 'Mesh/Global refinement' = " + std::to_string(refinements) +
          " (with 'Mesh/Boundary refinements' = " + std::to_string(boundary_refinements) +
          " and 'Finite element/Polynomial degree' = " + std::to_string(k) +
          ") gives a disk of " + std::to_string(faces) + " boundary faces and " +
          std::to_string(faces * k) +
          " boundary nodes; contact needs at least 8 faces and 16 nodes");
  }
} // namespace softgrain
