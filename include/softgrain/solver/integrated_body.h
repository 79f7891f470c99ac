#pragma once

#include <softgrain/body/rigid_motion.h>
#include <softgrain/contact/contact_detection.h>
#include <softgrain/solver/body_iteration_matrix.h>
#include <softgrain/solver/compliance_cache.h>
#include <softgrain/solver/moreau_jean_parameters.h>
#include <softgrain/solver/tangent_reuse.h>

#include <string>
#include <utility>
#include <vector>

namespace softgrain
{
  /// One body inside the Moreau-Jean integrator: its mass, its velocity, its iteration
  /// matrix with the compliance of its contact nodes, and the scratch of the current
  /// step. Per time step h and Newton iterate v+ (theta scheme)
  ///   R = M (v - v+) + h theta (-f_int(u+)) + h (1 - theta) (-f_int(u)) - h C v+,
  ///   u+ = u + h [theta v+ + (1 - theta) v],
  /// linearise() gives the free correction dv_free = A^-1 R and the compliance columns
  /// A^-1 e of the contact nodes, A = (1 + h alpha) M + (h beta + (theta h)^2) K_t;
  /// apply_impulses() adds A^-1 H^T r. Everything here depends on this body alone, so
  /// bodies are linearised in parallel.
  class IntegratedBody
  {
  public:
    /// @p linear_multipliers: the mortar multipliers of its boundary curve
    IntegratedBody(DeformableBody<2> &body,
                   double             density,
                   bool               linear_multipliers = false);

    DeformableBody<2> &
    body()
    {
      return *deformable;
    }
    /// the boundary nodes, counter-clockwise
    const std::vector<DeformableBody<2>::BoundaryNode> &
    boundary() const
    {
      return boundary_nodes;
    }
    /// current position and velocity of boundary node @p a
    Point<2>
    position(unsigned int a) const;
    Tensor<1, 2>
    node_velocity(unsigned int a) const;
    /// every boundary node's position and velocity
    BoundaryKinematics
    kinematics() const;
    /// the boundary as its chain of Q_k faces; throws if it is not one closed chain
    const BoundaryCurve &
    boundary_curve() const;

    /// the velocity of the last accepted step, one entry per DoF [m/s]
    Vector<double> &
    velocity()
    {
      return accepted_velocity;
    }
    /// 1/2 v . M v at the accepted state
    double
    kinetic_energy() const;

    /// What a Newton iteration needs to know of the step.
    struct Step
    {
      double                      h            = 0;
      double                      length_scale = 1;
      bool                        repeat = false; ///< same start, same h as last attempt
      const MoreauJeanParameters *settings = nullptr;
    };

    /// Starts an attempt of a step from the accepted state; @p n_contact_nodes sizes
    /// the compliance columns.
    void
    begin_attempt(const Step &step, unsigned int n_contact_nodes);

    /// Newton iteration @p it: assembles the residual and (unless a kept factorisation
    /// serves) the iteration matrix at the iterate, factorises, and computes dv_free
    /// and the columns of @p contact_nodes. A repeat of the step (same start, same h)
    /// keeps the first attempt's start iterate and computes only the columns of nodes
    /// new to the contacts. Sets ok() / failure().
    void
    linearise(const Step                      &step,
              unsigned int                     it,
              const std::vector<unsigned int> &contact_nodes);

    /// v+ <- v+ + dv_free + A^-1 H^T r (@p impulses: per boundary node; @p slot maps
    /// a node to its pair of columns), with the cell fields following the displacement
    /// update; returns the largest displacement update over @p length_scale.
    template <typename SlotOf>
    double
    apply_impulses(const std::vector<std::pair<unsigned int, Tensor<1, 2>>> &impulses,
                   const SlotOf                                             &slot,
                   double                                                    step_scale,
                   double length_scale);

    /// The smallest det F at the end state of the current iterate (a linearly implicit
    /// step was assembled at its start, not its end).
    double
    end_state_min_jacobian(const Step &step) const;
    /// The largest displacement of a DoF in the step [m].
    double
    largest_step_displacement(const Step &step) const;

    /// Makes the iterate the accepted state (u+, v+; f_int(u+) for theta < 1).
    void
    accept(const Step &step);
    /// Back to the state at the start of the attempt.
    void
    restore();

    /// The state between two steps (checkpoints): displacement, cell fields,
    /// velocity, f_int for theta < 1, and the state a kept factorisation was assembled
    /// at. After loading, rebuild_kept_factorisation() must follow.
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar & deformable->displacement() & deformable->cell_fields() &
          accepted_velocity &previous_force &reuse;
    }
    /// After a restart: the kept factorisation assembled and factorised again at the
    /// state it was made at (the same numbers as before the restart, so that the
    /// steps that keep it go on as they would have), and an empty compliance cache.
    /// Throws SolverFailure if it cannot be rebuilt.
    void
    rebuild_kept_factorisation(const MoreauJeanParameters &settings, double length_scale);

    bool
    ok() const
    {
      return admissible;
    }
    const std::string &
    failure() const
    {
      return why;
    }
    const Vector<double> &
    velocity_iterate() const
    {
      return v;
    }
    const Vector<double> &
    free_correction() const
    {
      return dv_free;
    }
    const Eigen::MatrixXd &
    columns() const
    {
      return compliance_columns;
    }

    /// det F range of the last assembly
    double min_J = 1, max_J = 1;
    /// the work of the current attempt
    double assembly_seconds = 0, factorisation_seconds = 0, condensation_seconds = 0;
    unsigned int factorisations = 0;
    /// shifted factorisations of the current step (a repeat keeps the first attempt's)
    unsigned int shifts = 0;

  private:
    /// rhs = -f_int(u+) and the residual R; the tangent into @p K unless @p keep
    bool
    assemble(const Step &step, bool keep, Vector<double> &residual);
    /// the iteration matrix (with the rotation term) from the tangent, factorised
    bool
    factorise(const Step &step);
    /// M v of the accepted velocity (formed again where that velocity changed)
    const Vector<double> &
    accepted_momentum() const;

    DeformableBody<2>                           *deformable;
    std::vector<DeformableBody<2>::BoundaryNode> boundary_nodes;
    /// the faces through boundary_nodes (empty if the boundary is not one closed
    /// chain of faces: then the mortar discretisation says so)
    BoundaryCurve        curve;
    std::string          no_curve;
    SparseMatrix<double> tangent;
    SparsityPattern      mass_pattern; ///< the mass matrix's nonzero entries
    SparseMatrix<double> mass;
    Vector<double>       lumped_mass;
    RigidMotion          rigid;
    BodyIterationMatrix  iteration_matrix;
    TangentReuse         reuse;
    ComplianceCache      compliance;
    Vector<double>       accepted_velocity, previous_force;
    /// M v of the accepted velocity, and the velocity it was formed from
    mutable Vector<double> momentum, momentum_of;
    Vector<double>         internal_force; ///< raw f_int at the iterate (rotation term)
    // the current attempt
    Vector<double>  u0, v0, cells0, f0, v, dv_free;
    Eigen::MatrixXd compliance_columns; ///< A^-1 e for both DoFs of each contact node
    /// dv_free, the factorisation, min/max J and the shifts are those of the current
    /// step's start iterate (Newton iteration 1), which a repeat of the step reuses
    bool        start_linearised = false;
    bool        admissible       = true;
    std::string why;
  };

  template <typename SlotOf>
  double
  IntegratedBody::apply_impulses(
      const std::vector<std::pair<unsigned int, Tensor<1, 2>>> &impulses,
      const SlotOf                                             &slot,
      const double                                              step_scale,
      const double                                              length_scale)
  {
    Vector<double> dv = dv_free;
    for (const auto &[node, f] : impulses)
      {
        const unsigned int s = slot(node);
        for (unsigned int i = 0; i < dv.size(); ++i)
          dv(i) += f[0] * compliance_columns(i, 2 * s) +
                   f[1] * compliance_columns(i, 2 * s + 1);
      }
    // three-field cell fields follow the displacement update h theta dv
    dv *= step_scale;
    deformable->cell_fields().add(1.0, deformable->cell_field_increment(dv));
    v.add(1.0 / step_scale, dv);
    return dv.linfty_norm() / length_scale;
  }
} // namespace softgrain
