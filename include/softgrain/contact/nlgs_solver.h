#pragma once

#include <softgrain/contact/friction_contact_problem.h>

namespace softgrain
{
  /// Non-linear Gauss-Seidel over the contacts of a FrictionContactProblem (Moreau,
  /// Jean): each contact's 2x2 Signorini-Coulomb problem is solved exactly with the
  /// others frozen, sweeps repeat until the natural-map error (doc/contact.md) is below
  /// the tolerance. One sweep costs O(nnz(W)). A solve whose error has stopped falling
  /// is stopped early (progress_window).
  class NlgsSolver
  {
  public:
    /// set by ContactSolver::Parameters (subsection "Contact solver") or the caller
    struct Parameters
    {
      double       tolerance      = 1e-8; ///< natural-map error [-]
      unsigned int max_iterations = 10000;
      double       relaxation     = 1.0;
      unsigned int check_interval = 1; ///< sweeps between two error evaluations
      /// sweeps without a new lowest error after which the solve stops unconverged
      /// (not within 3x of the tolerance); 0: never
      unsigned int progress_window = 0;
    };

    struct Result
    {
      unsigned int iterations = 0; ///< sweeps done
      double       error      = 0; ///< natural-map error of the answer
      double       seconds    = 0;
      bool         converged  = false;
      /// stopped before max_iterations: no new lowest error in progress_window sweeps
      bool given_up = false;
    };

    explicit NlgsSolver(const Parameters &parameters);

    /// Solves @p problem starting from @p r (warm start; resized to zero if its size
    /// does not match). On return @p r holds the impulses and @p u = W r + q.
    Result
    solve(const FrictionContactProblem &problem,
          Eigen::VectorXd              &r,
          Eigen::VectorXd              &u) const;

  private:
    Parameters settings;
  };
} // namespace softgrain
