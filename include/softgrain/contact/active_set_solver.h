#pragma once

#include <softgrain/contact/friction_contact_problem.h>

#include <Eigen/Dense>

namespace softgrain
{
  /// Primal-dual active set method (Hintermueller, Ito, Kunisch) for a frictionless
  /// problem (all mu = 0), i.e. the LCP u_n = N r_n + q_n >= 0, r_n >= 0, u_n r_n = 0
  /// with N the normal rows and columns of W and its rank-one wall terms: guess the
  /// contacts that carry an impulse (r_n - u_n / N_ii > 0), solve N_AA r_A = -q_A by a
  /// sparse Cholesky factorisation, repeat until the set does not change. Exact where it
  /// converges, in a few iterations from a warm start, independently of the conditioning
  /// that slows Gauss-Seidel (many nodes of one body pair share its rigid-body
  /// compliance).
  class ActiveSetSolver
  {
  public:
    struct Result
    {
      bool         converged  = false;
      unsigned int iterations = 0;
      double       error      = 0; ///< natural-map error of the answer
    };

    /// @p r: warm start on entry (any size), impulses on return; @p u = W r + q.
    /// Not converged (r then holds the last iterate, clipped to r_n >= 0) if the set
    /// cycles for @p max_iterations, if N_AA is not positive definite, or if some
    /// contact has friction.
    static Result
    solve(const FrictionContactProblem &problem,
          Eigen::VectorXd              &r,
          Eigen::VectorXd              &u,
          double                        tolerance,
          unsigned int                  max_iterations = 30);
  };
} // namespace softgrain
