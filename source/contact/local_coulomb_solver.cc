#include <softgrain/contact/friction_contact_problem.h>
#include <softgrain/contact/local_coulomb_solver.h>

#include <cmath>
#include <limits>

namespace softgrain
{
  double
  local_natural_map_residual(const Eigen::Vector2d &r,
                             const Eigen::Vector2d &u,
                             const double           mu)
  {
    Eigen::Vector2d shifted = u;
    shifted(0) += mu * std::abs(u(1));
    return (r - project_on_coulomb_cone(r - shifted, mu)).norm();
  }

  LocalContactSolution
  solve_local_contact(const Eigen::Matrix2d &W,
                      const Eigen::Vector2d &b,
                      const double           mu,
                      const bool             with_residual)
  {
    // tolerance for the admissibility tests, relative to the problem's own scales
    const double scale_u = b.norm();
    const double tol     = 1e-14 * (scale_u > 0 ? scale_u : 1.0);

    LocalContactSolution best;
    best.residual = std::numeric_limits<double>::max();
    auto consider = [&](const Eigen::Vector2d &r, const ContactStatus status) {
      const double residual = local_natural_map_residual(r, W * r + b, mu);
      if (residual < best.residual)
        {
          best.r        = r;
          best.status   = status;
          best.residual = residual;
        }
    };

    // open: separating or grazing
    if (b(0) >= -tol)
      {
        best.r        = Eigen::Vector2d::Zero();
        best.status   = ContactStatus::open;
        best.residual = with_residual ? local_natural_map_residual(best.r, b, mu) : 0.0;
        return best;
      }
    consider(Eigen::Vector2d::Zero(), ContactStatus::open);

    // stick: W r = -b inside the cone
    const double det = W(0, 0) * W(1, 1) - W(0, 1) * W(1, 0);
    if (std::abs(det) > 1e-300)
      {
        const Eigen::Vector2d r(-(W(1, 1) * b(0) - W(0, 1) * b(1)) / det,
                                -(-W(1, 0) * b(0) + W(0, 0) * b(1)) / det);
        if (r(0) >= 0 && std::abs(r(1)) <= mu * r(0) * (1 + 1e-12))
          {
            best.r      = r;
            best.status = ContactStatus::stick;
            best.residual =
                with_residual ? local_natural_map_residual(r, Eigen::Vector2d::Zero(), mu)
                              : 0.0;
            return best;
          }
        consider(project_on_coulomb_cone(r, mu), ContactStatus::stick);
      }

    // slide: r_t = s mu r_n with u_n = 0 and s u_t <= 0
    for (const double s : {-1.0, 1.0})
      {
        const double a = W(0, 0) + s * mu * W(0, 1);
        if (!(a > 0))
          continue;
        const double          rn = -b(0) / a;
        const Eigen::Vector2d r(rn, s * mu * rn);
        const double          ut = W(1, 0) * rn + W(1, 1) * r(1) + b(1);
        const ContactStatus   status =
            s < 0 ? ContactStatus::slide_forward : ContactStatus::slide_backward;
        if (rn >= 0 && s * ut <= tol)
          {
            best.r      = r;
            best.status = status;
            best.residual =
                with_residual ? local_natural_map_residual(r, W * r + b, mu) : 0.0;
            return best;
          }
        consider(r, status);
      }
    return best;
  }
} // namespace softgrain
