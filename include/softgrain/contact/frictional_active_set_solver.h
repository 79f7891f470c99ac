#pragma once

#include <softgrain/contact/friction_contact_problem.h>

#include <Eigen/Dense>

namespace softgrain
{
  /// A Newton-type solver for the frictional problem: the semismooth Newton method on
  /// Alart and Curnier's complementarity functions (Comput. Methods Appl. Mech. Eng. 92,
  /// 1991), which with full steps is the primal-dual active set method with four states
  /// per contact (Hueber, Stadler, Wohlmuth, SIAM J. Sci. Comput. 30, 2008):
  ///
  ///   sigma_n = r_n - rho_n u_n,  sigma_t = r_t - rho_t u_t  (rho = 1 / W's diagonal)
  ///   open   (sigma_n <= 0):                         r_n = 0, r_t = 0
  ///   stick  (|sigma_t| < mu sigma_n):               u_n = 0, u_t = 0
  ///   slip   (otherwise, s = sign sigma_t):          u_n = 0, r_t = s mu r_n
  ///
  /// Each set of states gives one sparse linear system in the closed contacts' r_n, the
  /// sticking ones' r_t and one unknown per rank-one wall term (lambda_w = c e.r_n, which
  /// keeps the wall's coupling of all its contacts out of the matrix), non-symmetric
  /// where contacts slip, factorised by UMFPACK. Exact once the states repeat; from a
  /// warm start a few systems per solve. Where the system is singular up to round-off
  /// (hyperstatic rigid contacts: W of rank below its size) and its solution is not
  /// admissible, the solution moves along the system's near-null direction to the least
  /// violation of r_n >= 0 and the cone (doc/contact.md, "Contact solvers"); where
  /// UMFPACK finds it singular, it is solved with a compliance of 1e-12 of W's mean
  /// diagonal on the contacts' own unknowns, the error still measured on the problem
  /// as given. The states can cycle: the solver stops where a set of states comes back
  /// or after @p max_iterations systems and returns the best iterate (by natural-map
  /// error), which the caller hands on (ContactSolver: to the NLGS).
  class FrictionalActiveSetSolver
  {
  public:
    struct Result
    {
      bool         converged   = false;
      unsigned int iterations  = 0; ///< linear systems solved
      unsigned int regularised = 0; ///< of which with the compliance (singular)
      double       error       = 0; ///< natural-map error of the answer
    };

    /// @p r: warm start on entry (zero if its size is not the problem's), the best
    /// iterate on return; @p u = W r + q.
    static Result
    solve(const FrictionContactProblem &problem,
          Eigen::VectorXd              &r,
          Eigen::VectorXd              &u,
          double                        tolerance,
          unsigned int                  max_iterations = 100);
  };
} // namespace softgrain
