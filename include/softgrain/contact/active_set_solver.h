#pragma once

#include <softgrain/contact/friction_contact_problem.h>

#include <Eigen/Dense>

namespace softgrain
{
  /// Active set methods for a frictionless problem (all mu = 0), i.e. the LCP
  /// u_n = N r_n + q_n >= 0, r_n >= 0, u_n r_n = 0 with N the normal rows and columns of
  /// W and its rank-one wall terms (N symmetric positive semidefinite: the LCP is the
  /// minimisation of 1/2 r.N r + q.r over r >= 0).
  ///
  /// 1. The primal-dual active set method (Hintermueller, Ito, Kunisch): guess the
  /// contacts that carry an impulse (r_n - u_n / N_ii > 0), solve N_AA r_A = -q_A,
  /// repeat until the set does not change or the iterate meets the tolerance. Exact in
  /// a few iterations from a warm start where N is definite (node to segment: ~4 sets
  /// per solve).
  ///
  /// 1'. With @p proximal, for rows that are redundant (points to curve: several rows
  /// per degree of freedom of an interface, so N is only semidefinite and the plain
  /// method, whose singular N_AA throws null-space components into r_A, wandered for
  /// its 30 sets and left the problem to the primal method, ~650 sets per solve at
  /// N_p = 64): each set is solved with N_AA + eps D_AA (D the diagonal of N, eps =
  /// 1e-3) and the right-hand side -q_A + eps D_AA r_A of the last iterate, which gives
  /// the answer nearest the last one; on a set that stays, preconditioned conjugate
  /// gradients on N_AA r_A = -q_A. It aims at 1e-2 of the tolerance and gives up where
  /// its best error has not halved in 15 sets or a set comes back without a better
  /// iterate.
  ///
  /// The sets are solved (ActiveSetFactorisation) from a sparse Cholesky factorisation
  /// of a base set's block (of N, or of N + eps D; CHOLMOD's supernodal LL^T from 1500
  /// contacts on, Eigen's simplicial LDL^T below) and a small dense capacitance system
  /// on the contacts in which the two sets differ; a set far from the base is
  /// factorised and becomes the base.
  ///
  /// 2. N is not an M-matrix, so the set can cycle: where it comes back, or after
  /// @p max_iterations, a primal feasible active set method (Lawson-Hanson) starts
  /// from the best iterate: every iterate is >= 0 and minimises the energy on its set,
  /// the energy falls from set to set, so it ends in finitely many steps where N is
  /// definite.
  class ActiveSetSolver
  {
  public:
    struct Result
    {
      bool         converged                = false;
      unsigned int iterations               = 0; ///< sets solved, both methods
      unsigned int factorisations           = 0; ///< of which by a new factorisation
      unsigned int primal_iterations        = 0; ///< of the primal method (0: not needed)
      unsigned int conjugate_gradient_steps = 0; ///< on sets that stayed
      double       error                    = 0; ///< natural-map error of the answer
    };

    /// @p r: warm start on entry (any size), impulses on return; @p u = W r + q.
    /// Not converged (r then holds the best iterate, r_n >= 0) if some N_AA is not
    /// numerically positive definite, if the primal method stalls on round-off above
    /// @p tolerance, or if some contact has friction. @p max_iterations bounds the
    /// primal-dual method (0: the primal method alone); the primal one gets
    /// @p max_iterations + 4 n_contacts. @p proximal: method 1' instead of 1.
    static Result
    solve(const FrictionContactProblem &problem,
          Eigen::VectorXd              &r,
          Eigen::VectorXd              &u,
          double                        tolerance,
          unsigned int                  max_iterations = 30,
          bool                          proximal       = false);
  };
} // namespace softgrain
