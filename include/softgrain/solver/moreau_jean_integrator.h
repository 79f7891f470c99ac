#pragma once

#include <softgrain/body/deformable_body.h>
#include <softgrain/contact/body_contact.h>
#include <softgrain/contact/nlgs_solver.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/solver/linear_solver.h>

#include <deal.II/base/parameter_handler.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace softgrain
{
  /// Non-smooth contact dynamics of deformable bodies among rigid walls (Moreau-Jean).
  /// Per time step h and body, the theta-scheme
  ///   M (v+ - v) = h [theta f(u+) + (1 - theta) f(u)] - h C v+ + H r,
  ///   u+ = u + h [theta v+ + (1 - theta) v]
  /// is solved by one Newton loop over all bodies on v+, with iteration matrix
  /// A = M + h C + (theta h)^2 K_t per body (C = alpha M + beta K_t, Rayleigh). Inside
  /// every Newton iteration the contact problem u_c = W r + q_c is built from each
  /// body's factorised A condensed onto its contact nodes (W = sum_b H_b^T A_b^-1 H_b,
  /// plus the compliance of pressure-controlled walls) and solved with warm start by
  /// Lemke (small sets) or the NLGS: Signorini on the gap predicted at the end of the
  /// step (g+ >= 0, r_n >= 0, g+ r_n = 0), Coulomb on the tangential velocity.
  /// Contacts are detected at the start of each step with an alert distance:
  /// node-to-wall, and node-to-segment between bodies (BodyContact). The per-body work
  /// (assembly, factorisation, condensation, update) runs in parallel over bodies;
  /// everything that sums over bodies is done in body order, so results do not depend on
  /// the number of threads.
  class MoreauJeanIntegrator
  {
  public:
    struct Parameters
    {
      double       time_step         = 2;
      double       min_time_step     = 1e-6;
      double       max_time_step     = 100;
      double       theta             = 1.0;
      double       density           = 1.0;
      double       mass_damping      = 0;
      double       stiffness_damping = 0;
      unsigned int max_newton        = 25;
      bool         linearly_implicit = false; ///< one Newton iteration per step
      double       max_mass_shift    = 0;     ///< s of A + s M where A is indefinite
      bool         rotation_load_stiffness =
          true; ///< neutral rigid rotation of compressed bodies
      double newton_tolerance = 1e-10;
      double alert_distance   = 0.05;
      /// fraction of the body size: the deepest node at the end of an accepted step
      double maximum_penetration = 5e-3;
      /// fraction of the body size: a body keeps its factorised iteration matrix while
      /// its displacement, less its rigid motion (the best-fit translation and
      /// rotation), is this close to the state it was assembled at (same h), and solves
      /// with it turned by that rotation; 0: every step assembles and factorises it
      double tangent_reuse = 0;

      /// subsection "Time integration"
      static void
      declare(dealii::ParameterHandler &prm);
      void
      parse(dealii::ParameterHandler &prm);
    };

    /// One contact: boundary node @p node of body @p body against wall @p wall, or
    /// (wall < 0) against the segment (segment, segment + 1) of body @p other at the
    /// parameter @p xi along it. @p normal points from the antagonist to the node.
    struct Contact
    {
      unsigned int    body = 0, node = 0;
      int             wall  = -1;
      unsigned int    other = 0, segment = 0;
      double          xi = 0;
      Tensor<1, 2>    normal;
      Eigen::Vector2d r = Eigen::Vector2d::Zero(); ///< impulse (normal, tangent) [N s/m]
      /// r / h of the step that produced it (normal, tangent) [N/m]: the force to use in
      /// stresses (the caller's next h may differ from the last step's)
      Eigen::Vector2d force = Eigen::Vector2d::Zero();
      double          gap   = 0; ///< at the end of the step [m]
    };

    struct StepReport
    {
      bool         converged = false;
      std::string  failure;
      unsigned int newton_iterations = 0;
      unsigned int nlgs_iterations   = 0;
      double       nlgs_error        = 0;
      unsigned int candidates        = 0;
      unsigned int active_contacts   = 0;
      double       max_penetration   = 0; ///< max(-gap) over the contacts [m]
      unsigned int deepest_body      = 0; ///< the body of that node
      double       min_J             = 1;
      double       max_J             = 1;
      double       kinetic_energy    = 0;
      /// the largest kinetic energy of one body and that body (a rattler or a
      /// chattering contact shows here; the sum hides it)
      double       max_body_kinetic_energy = 0;
      unsigned int most_kinetic_body       = 0;
      unsigned int contact_solves          = 0;
      unsigned int mass_shifts             = 0; ///< shifted factorisations (all bodies)
      /// bodies whose iteration matrix was assembled and factorised (the others kept
      /// an earlier step's: Tangent reuse tolerance)
      unsigned int body_factorisations = 0;
      /// sets solved by the frictionless active set methods, those of them by its
      /// primal (Lawson-Hanson) fallback, and the factorisations they took (the others
      /// were updates of a factorisation)
      unsigned int active_set_iterations = 0, primal_iterations = 0,
                   active_set_factorisations = 0;
      /// repetitions of the step with nodes that were not candidates at its start but
      /// penetrated by its end (a wall or a body moving further than detection foresaw)
      unsigned int repeats = 0;
      /// wall time of the phases of the step [s]; the per-body phases are summed over
      /// bodies (they run in parallel, so the sum may exceed the step's wall time)
      double assembly_seconds = 0, factorization_seconds = 0, condensation_seconds = 0,
             detection_seconds = 0, contact_seconds = 0;

      /// adds the phase times, the NLGS sweeps and the contact solves' counts of @p other
      void
      add_work(const StepReport &other)
      {
        assembly_seconds += other.assembly_seconds;
        factorization_seconds += other.factorization_seconds;
        condensation_seconds += other.condensation_seconds;
        detection_seconds += other.detection_seconds;
        contact_seconds += other.contact_seconds;
        nlgs_iterations += other.nlgs_iterations;
        contact_solves += other.contact_solves;
        active_set_iterations += other.active_set_iterations;
        primal_iterations += other.primal_iterations;
        active_set_factorisations += other.active_set_factorisations;
        body_factorisations += other.body_factorisations;
      }
    };

    MoreauJeanIntegrator(std::vector<DeformableBody<2> *> bodies,
                         std::vector<RigidWall>          &walls,
                         const Parameters                &parameters,
                         const NlgsSolver::Parameters    &contact_parameters,
                         const LinearSolver::Parameters  &linear_parameters,
                         const BodyContact::Parameters   &body_contact_parameters,
                         double                           length_scale);
    /// One body among walls (no body-body detection is built).
    MoreauJeanIntegrator(DeformableBody<2>              &body,
                         std::vector<RigidWall>         &walls,
                         const Parameters               &parameters,
                         const NlgsSolver::Parameters   &contact_parameters,
                         const LinearSolver::Parameters &linear_parameters,
                         double                          length_scale);
    ~MoreauJeanIntegrator();

    /// One step of length @p h. On failure (J <= 0, Newton or NLGS not converging) the
    /// state is left as it was and the report says why; the caller cuts h.
    StepReport
    step(double h);

    /// Normal force on wall @p w from the contacts of the last step (sum r_n / h) [N/m].
    double
    wall_contact_force(unsigned int w) const;

    /// The contacts of the last step that carry an impulse.
    const std::vector<Contact> &
    contacts() const
    {
      return active;
    }
    unsigned int
    n_bodies() const
    {
      return states.size();
    }
    const std::vector<DeformableBody<2>::BoundaryNode> &
    nodes(unsigned int body = 0) const;
    /// Current position of boundary node @p a of body @p b.
    Point<2>
    node_position(unsigned int a, unsigned int b = 0) const;

    /// Velocity of body @p b, one entry per DoF of its displacement [m/s]: set it for
    /// initial conditions.
    Vector<double> &
    velocity(unsigned int b = 0);

    const Parameters &
    parameters() const
    {
      return settings;
    }

  private:
    struct BodyState;
    /// one term of a contact's H: velocity of node (body, node) times coefficient
    struct Term
    {
      unsigned int body, node;
      double       coefficient;
    };
    struct Candidate
    {
      Contact  contact;
      double   gap0; ///< g + h (1 - theta) dg/dt at the start: the gap offset
      double   mu;
      unsigned n_terms;
      Term     terms[5]; ///< the node, then up to four master nodes
    };
    using WarmStartKey = std::tuple<unsigned int, unsigned int, int, unsigned int>;
    /// (body, node, wall) or (body, node, -1 - other body): a node made a candidate
    using ForcedKey = std::tuple<unsigned int, unsigned int, int>;

    /// Candidates at the current state: pairs within reach of a step h, and the
    /// @p forced ones whatever their gap. Nodes deeper inside another body than
    /// max(alert distance, a tenth of the body size) are no candidates (their closest
    /// segment may be on the far side); @p too_deep, if given, gets the deepest.
    std::vector<Candidate>
    detect(double                     h,
           const std::set<ForcedKey> &forced   = {},
           double                    *too_deep = nullptr) const;
    /// The step proper; step() repeats it with missed nodes forced into detection and
    /// with the node-to-segment contacts @p relinearised at the end state of the
    /// previous attempt (added to, or replacing those of the same key in, the
    /// detection at the start). @p repeat: the step was attempted at this h from this
    /// state before (the bodies' linearisation at the start iterate is reused).
    StepReport
    attempt(double                        h,
            const std::set<ForcedKey>    &forced,
            const std::vector<Candidate> &relinearised,
            bool                          repeat);
    static WarmStartKey
    key(const Contact &c);
    /// Each candidate of @p from replaces the one of the same key in @p into, or is
    /// appended.
    static void
    merge_by_key(std::vector<Candidate> &into, const std::vector<Candidate> &from);

    std::vector<std::unique_ptr<BodyState>> states;
    std::vector<RigidWall>                 &walls;
    Parameters                              settings;
    NlgsSolver                              nlgs;
    NlgsSolver::Parameters                  contact_settings;
    BodyContact::Parameters                 body_contact_settings;
    double                                  length_scale;
    std::vector<Contact>                    active;
    std::vector<Contact>                    last_candidates; ///< of the last attempt
    std::vector<double>                     wall_force;
    std::map<WarmStartKey, Eigen::Vector2d> warm_start;
  };
} // namespace softgrain
