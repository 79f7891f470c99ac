#pragma once

#include <softgrain/contact/friction_contact_problem.h>

#include <Eigen/Dense>

namespace softgrain
{
  /// Active set methods for a frictionless problem (all mu = 0), i.e. the LCP
  /// u_n = N r_n + q_n >= 0, r_n >= 0, u_n r_n = 0 with N the normal rows and columns of
  /// W and its rank-one wall terms (N symmetric positive definite: the LCP is the
  /// minimisation of 1/2 r.N r + q.r over r >= 0).
  ///
  /// First the primal-dual active set method (Hintermueller, Ito, Kunisch): guess the
  /// contacts that carry an impulse (r_n - u_n / N_ii > 0), solve N_AA r_A = -q_A, repeat
  /// until the set does not change or the iterate meets the tolerance. A set is solved
  /// (ActiveSetFactorisation) from a sparse Cholesky factorisation of a base set's block
  /// (CHOLMOD's supernodal LL^T from 1500 contacts on, Eigen's simplicial LDL^T below)
  /// and a small dense capacitance system on the contacts in which the two sets differ; a
  /// set far from the base is factorised and becomes the base. Exact where it settles, in
  /// a few iterations from a warm start, independently of the conditioning that slows
  /// Gauss-Seidel (many nodes of one body pair share its rigid-body compliance). N is not
  /// an M-matrix, so the set can cycle: in a frictionless N_p = 64 compression it did 300
  /// times in the first 19 pressure levels (from the first on), and each time the NLGS
  /// had to take over (some of these may have been the round-off flip of a degenerate
  /// contact, r_n = u_n = 0 in the solution, in and out of the set: the tolerance test
  /// now ends those).
  ///
  /// Where its set comes back (a cycle) or it has not settled after @p max_iterations,
  /// a primal feasible active set method (Lawson-Hanson) starts from its best iterate:
  /// every iterate is >= 0 and minimises the energy on its set, the energy falls from set
  /// to set, so it ends in finitely many steps.
  class ActiveSetSolver
  {
  public:
    struct Result
    {
      bool         converged         = false;
      unsigned int iterations        = 0; ///< sets solved, both methods
      unsigned int factorisations    = 0; ///< of which by a new factorisation
      unsigned int primal_iterations = 0; ///< of the primal method (0: not needed)
      double       error             = 0; ///< natural-map error of the answer
    };

    /// @p r: warm start on entry (any size), impulses on return; @p u = W r + q.
    /// Not converged (r then holds the best iterate, r_n >= 0) if some N_AA is not
    /// numerically positive definite, if the primal method stalls on round-off above
    /// @p tolerance, or if some contact has friction. @p max_iterations bounds the
    /// primal-dual method (0: the primal method alone); the primal one gets
    /// @p max_iterations + 4 n_contacts.
    static Result
    solve(const FrictionContactProblem &problem,
          Eigen::VectorXd              &r,
          Eigen::VectorXd              &u,
          double                        tolerance,
          unsigned int                  max_iterations = 30);
  };
} // namespace softgrain
