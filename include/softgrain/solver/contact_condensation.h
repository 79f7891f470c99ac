#pragma once

#include <softgrain/body/deformable_body.h>
#include <softgrain/contact/contact_candidate.h>
#include <softgrain/contact/friction_contact_problem.h>
#include <softgrain/contact/rigid_wall.h>

#include <utility>
#include <vector>

namespace softgrain
{
  /// The contact problem of one time step condensed onto the contact unknowns:
  /// u_c = W r + q in local (normal, tangent) coordinates, W = sum_b H_b^T A_b^-1 H_b
  /// plus the compliance 1 / m of every pressure wall on its contacts (rank-one terms),
  /// q the contacts' free relative velocity and gap offset. Built once per step from
  /// the candidates (which nodes of which body are in contact, the fixed pattern of W),
  /// filled at every Newton iteration from the bodies' compliance columns and free
  /// velocities, and turned back into nodal impulses and wall velocities.
  class ContactCondensation
  {
  public:
    /// What a body contributes at one Newton iteration: its boundary, the velocity
    /// iterate v and free correction dv_free (v + dv_free without contact), and the
    /// compliance columns A^-1 e of its contact nodes in slot order.
    struct BodyIterate
    {
      const std::vector<DeformableBody<2>::BoundaryNode> *boundary        = nullptr;
      const Vector<double>                               *velocity        = nullptr;
      const Vector<double>                               *free_correction = nullptr;
      const Eigen::MatrixXd                              *columns         = nullptr;
    };

    /// @p n_boundary_nodes: per body. @p walls and @p h set the walls' free velocities.
    ContactCondensation(const std::vector<ContactCandidate> &candidates,
                        const std::vector<unsigned int>     &n_boundary_nodes,
                        const std::vector<RigidWall>        &walls,
                        double                               h);

    /// The boundary nodes of body @p b that appear in some contact's H, in slot order.
    const std::vector<unsigned int> &
    contact_nodes(unsigned int b) const
    {
      return nodes[b];
    }

    /// The problem at the current iterate; @p step_scale = theta h turns the gap
    /// offsets into velocities.
    FrictionContactProblem
    problem(const std::vector<BodyIterate> &bodies, double step_scale) const;

    /// The impulses @p r as nodal impulses per body (boundary node, impulse vector),
    /// and the walls' velocities at the end of the step.
    void
    distribute(const Eigen::VectorXd                                           &r,
               std::vector<std::vector<std::pair<unsigned int, Tensor<1, 2>>>> &impulses,
               std::vector<double> &wall_velocity) const;

    /// The compliance column pair of boundary node @p node of body @p b.
    int
    slot(unsigned int b, unsigned int node) const
    {
      return slots[b][node];
    }

  private:
    /// the sparsity of W: row contact c couples to every contact that shares a body
    void
    build_pattern();
    /// adds body @p b's blocks c_k c_l F_a^T C F_b into the values of W
    void
    add_body_blocks(unsigned int         b,
                    const BodyIterate   &body,
                    std::vector<double> &W_values) const;

    const std::vector<ContactCandidate>   &candidates;
    std::vector<std::vector<int>>          slots; ///< per body: boundary node -> slot
    std::vector<std::vector<unsigned int>> nodes; ///< per body: slot -> boundary node
    /// per body: the (contact, term) entries, the contacts among them (unique, by first
    /// term), each entry's index among those, and the place of (local a, local b) in
    /// row a's columns
    std::vector<std::vector<std::pair<unsigned int, unsigned int>>> entries;
    std::vector<std::vector<unsigned int>>                          body_contacts;
    std::vector<std::vector<unsigned int>>                          entry_local;
    std::vector<std::vector<unsigned int>>                          block_position;
    /// CSR of W (2 nc rows; rows 2c and 2c + 1 share the columns 2c', 2c' + 1)
    std::vector<int> W_outer, W_inner;
    /// per wall: its contacts, its velocity without contact and its compliance 1 / m
    std::vector<std::vector<unsigned int>> on_wall;
    std::vector<double>                    wall_free, wall_compliance;
  };
} // namespace softgrain
