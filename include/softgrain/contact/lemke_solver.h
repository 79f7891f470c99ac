#pragma once

#include <softgrain/contact/friction_contact_problem.h>

#include <Eigen/Dense>

namespace softgrain
{
  /// Lemke's complementary pivoting method for the dense LCP
  ///   w = M z + q,  w >= 0,  z >= 0,  z^T w = 0
  /// (covering vector e = 1, Gauss-Jordan tableau). Returns false on ray termination
  /// or when @p max_pivots is exceeded. Cost O(n^2) per pivot: meant for the small,
  /// strongly coupled contact sets of one body among walls, where Gauss-Seidel crawls.
  bool
  solve_lcp_lemke(const Eigen::MatrixXd &M,
                  const Eigen::VectorXd &q,
                  Eigen::VectorXd       &z,
                  unsigned int           max_pivots,
                  unsigned int          *pivots = nullptr);

  /// A 2D frictional contact problem as an LCP (Stewart-Trinkle: r_t = b+ - b-, a slack
  /// lambda per frictional contact; frictionless contacts keep r_n only) solved by
  /// Lemke. @p r gets the impulses, @p u = W r + q. Returns false if Lemke fails.
  bool
  solve_contact_lemke(const FrictionContactProblem &problem,
                      Eigen::VectorXd              &r,
                      Eigen::VectorXd              &u,
                      unsigned int                 *pivots = nullptr);
} // namespace softgrain
