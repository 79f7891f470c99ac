#pragma once

#include <softgrain/body/deformable_body.h>
#include <softgrain/contact/nlgs_solver.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/solver/linear_solver.h>

#include <deal.II/base/parameter_handler.h>

#include <map>
#include <string>
#include <vector>

namespace softgrain
{
  /// Non-smooth contact dynamics of one deformable body among rigid walls (Moreau-Jean).
  /// Per time step h, the theta-scheme
  ///   M (v+ - v) = h [theta f(u+) + (1 - theta) f(u)] - h C v+ + H r,
  ///   u+ = u + h [theta v+ + (1 - theta) v]
  /// is solved by Newton on v+ with iteration matrix A = M + h C + (theta h)^2 K_t
  /// (C = alpha M + beta K_t, Rayleigh). Inside every Newton iteration the contact
  /// problem u_c = W r + q_c is built from the factorised A (W = H^T A^-1 H, plus the
  /// compliance of pressure-controlled walls) and solved by the NLGS with warm start:
  /// Signorini on the gap predicted at the end of the step (g+ >= 0, r_n >= 0,
  /// g+ r_n = 0; exact for node-to-plane gaps), Coulomb on the tangential velocity.
  /// Contacts are node-to-wall between the body's boundary support points and the walls,
  /// detected with an alert distance at the start of each step.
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
      double       newton_tolerance  = 1e-10;
      double       alert_distance    = 0.05;

      /// subsection "Time integration"
      static void
      declare(dealii::ParameterHandler &prm);
      void
      parse(dealii::ParameterHandler &prm);
    };

    /// One contact between boundary node @p node of the body and wall @p wall.
    struct Contact
    {
      unsigned int    node = 0;
      unsigned int    wall = 0;
      Eigen::Vector2d r = Eigen::Vector2d::Zero(); ///< impulse (normal, tangent) [N s/m]
      double          gap = 0;                     ///< at the end of the step [m]
    };

    struct StepReport
    {
      bool         converged = false;
      std::string  failure;
      unsigned int newton_iterations = 0;
      unsigned int nlgs_iterations   = 0;
      double       nlgs_error        = 0;
      unsigned int active_contacts   = 0;
      double       max_penetration   = 0; ///< max(-gap) over boundary nodes [m]
      double       min_J             = 1;
      double       max_J             = 1;
      double       kinetic_energy    = 0;
      double       contact_seconds   = 0; ///< building W and solving the contact problem
      unsigned int contact_solves    = 0;
    };

    MoreauJeanIntegrator(DeformableBody<2>              &body,
                         std::vector<RigidWall>         &walls,
                         const Parameters               &parameters,
                         const NlgsSolver::Parameters   &contact_parameters,
                         const LinearSolver::Parameters &linear_parameters,
                         double                          length_scale);

    /// One step of length @p h. On failure (J <= 0, Newton or NLGS not converging) the
    /// state is left as it was and the report says why; the caller cuts h.
    StepReport
    step(double h);

    /// Normal force on wall @p w from the contacts of the last step (sum r_n / h) [N/m].
    double
    wall_contact_force(unsigned int w) const;

    const std::vector<Contact> &
    contacts() const
    {
      return active;
    }
    const std::vector<DeformableBody<2>::BoundaryNode> &
    nodes() const
    {
      return boundary;
    }
    /// Current position of boundary node @p a.
    Point<2>
    node_position(unsigned int a) const;

    const Parameters &
    parameters() const
    {
      return settings;
    }

  private:
    DeformableBody<2>                           &body;
    std::vector<RigidWall>                      &walls;
    Parameters                                   settings;
    NlgsSolver                                   nlgs;
    NlgsSolver::Parameters                       contact_settings;
    LinearSolver                                 linear_solver;
    double                                       length_scale;
    std::vector<DeformableBody<2>::BoundaryNode> boundary;
    TrilinosWrappers::SparseMatrix               mass, iteration_matrix;
    Vector<double>                               velocity, previous_force;
    std::vector<Contact>                         active;
    std::vector<double>                          wall_force;
    /// warm start: impulse of the last step per (node, wall)
    std::map<std::pair<unsigned int, unsigned int>, Eigen::Vector2d> warm_start;
  };
} // namespace softgrain
