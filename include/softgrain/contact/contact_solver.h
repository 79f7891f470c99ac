#pragma once

#include <softgrain/contact/friction_contact_problem.h>
#include <softgrain/contact/nlgs_solver.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace softgrain
{
  /// The contact problem of a time step, handed to the solver that suits it.
  /// Method auto: a frictionless problem goes to the primal-dual active set method
  /// first (sparse, exact), then to Lemke where that fails and the LCP is small; a
  /// frictional one up to 'Newton maximum contacts' to the semismooth Newton method
  /// (FrictionalActiveSetSolver), then to Lemke up to 'Lemke maximum contacts' LCP
  /// unknowns (one per frictionless contact, four per frictional one); the NLGS takes
  /// what is left and is the fallback. The direct methods solve W + eps I
  /// (Regularisation); a better iterate than the warm start that misses the tolerance is
  /// kept as the NLGS's start.
  class ContactSolver
  {
  public:
    enum class Method
    {
      automatic,
      nlgs,
      lemke
    };

    /// The active set method for frictionless problems: plain (N_AA r_A = -q_A per
    /// set), proximal (N_AA + eps D_AA, for redundant rows: points to curve)
    enum class ActiveSet
    {
      plain,
      proximal
    };

    /// subsection "Contact solver"
    struct Parameters
    {
      Method       method             = Method::automatic;
      ActiveSet    active_set         = ActiveSet::plain;
      double       tolerance          = 1e-8;
      unsigned int lemke_max_contacts = 300;
      /// frictional problems up to this many contacts go to the Newton method first
      unsigned int           newton_max_contacts = 75;
      double                 regularisation      = 1e-10;
      NlgsSolver::Parameters nlgs; ///< sweeps and relaxation; its tolerance is the above

      static void
      declare(dealii::ParameterHandler &prm);
      void
      parse(dealii::ParameterHandler &prm);
    };

    struct Result
    {
      bool         converged   = false;
      double       error       = 0; ///< natural-map error (of the method that answered)
      unsigned int nlgs_sweeps = 0;
      /// sets the active set methods solved, those of the primal fallback, and their
      /// factorisations
      unsigned int active_set_iterations = 0, primal_iterations = 0,
                   active_set_factorisations = 0;
    };

    explicit ContactSolver(const Parameters &parameters);

    /// Solves @p problem; @p r: warm start on entry (of the problem's size),
    /// impulses on return.
    Result
    solve(const FrictionContactProblem &problem, Eigen::VectorXd &r) const;

    const Parameters &
    parameters() const
    {
      return settings;
    }

  private:
    /// the semismooth Newton method (FrictionalActiveSetSolver) from @p r; true if it
    /// met the tolerance (r then its answer; otherwise r unchanged)
    bool
    solve_by_newton(const FrictionContactProblem &p,
                    Eigen::VectorXd              &r,
                    Result                       &result) const;

    /// the direct methods on @p p (W, or W regularised), the error measured on p;
    /// true if one met the tolerance (r is then its answer)
    bool
    solve_directly(const FrictionContactProblem &p,
                   Eigen::VectorXd              &r,
                   Result                       &result) const;

    Parameters settings;
  };
} // namespace softgrain
