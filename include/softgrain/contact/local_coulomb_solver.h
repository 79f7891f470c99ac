#pragma once

#include <Eigen/Dense>

namespace softgrain
{
  /// Which branch of the 2D Signorini-Coulomb law a local solution is on.
  enum class ContactStatus
  {
    open,          ///< r = 0, u_n >= 0
    stick,         ///< u = 0, |r_t| <= mu r_n
    slide_forward, ///< u_n = 0, u_t > 0, r_t = -mu r_n
    slide_backward ///< u_n = 0, u_t < 0, r_t = +mu r_n
  };

  struct LocalContactSolution
  {
    Eigen::Vector2d r      = Eigen::Vector2d::Zero();
    ContactStatus   status = ContactStatus::open;
    /// local natural-map residual |r - P_K(r - (u + mu |u_t| e_n))| of the answer
    double residual = 0;
  };

  /// The exact solution of one contact's problem u = W r + b (W 2x2, entries normal
  /// then tangent) under Signorini-Coulomb with coefficient mu: the four branches are
  /// tried in closed form and the admissible one returned. If round-off or an
  /// indefinite W leaves none admissible, the branch with the smallest local residual
  /// is returned (its residual says so). Without @p with_residual the residual of an
  /// admissible branch is not computed (left 0): the NLGS does not read it, and it was
  /// a third of a sweep's time.
  LocalContactSolution
  solve_local_contact(const Eigen::Matrix2d &W,
                      const Eigen::Vector2d &b,
                      double                 mu,
                      bool                   with_residual = true);

  /// |r - P_K(r - (u + mu |u_t| e_n))| for one contact.
  double
  local_natural_map_residual(const Eigen::Vector2d &r,
                             const Eigen::Vector2d &u,
                             double                 mu);
} // namespace softgrain
