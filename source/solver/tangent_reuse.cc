#include <softgrain/solver/tangent_reuse.h>

#include <cmath>

namespace softgrain
{
  TangentReuse::TangentReuse(const DeformableBody<2> &body)
  {
    if (body.cell_fields().size() > 0)
      for (const auto &cell : body.dof_handler().active_cell_iterators())
        cell_scale.push_back(1.0 / std::sqrt(cell->measure()));
  }

  bool
  TangentReuse::may_keep(const double          h,
                         const Vector<double> &u,
                         const Vector<double> &cells,
                         const RigidMotion    &rigid,
                         const double          length_tolerance,
                         const double          pressure_tolerance,
                         RigidMotion::Fit     &fit) const
  {
    if (!valid || factor_h != h)
      return false;
    fit = rigid.best_fit(u, factor_u);
    if (!(fit.deviation <= length_tolerance))
      return false;
    // three-field: and the pressure, whose geometric stiffness p J (F^-T x F^-T - ...)
    // is part of the tangent; in a nearly incompressible body a change of p by mu
    // takes a dilatation of only mu / kappa, far below the displacement test (a stale
    // tangent there made collisions at P/E = 1e-4 end in 'iteration matrix not
    // positive definite' and nodes 0.15 d deep)
    const std::size_t  n_cells = cell_scale.size();
    const unsigned int n_p     = n_cells > 0 ? cells.size() / (2 * n_cells) : 0;
    for (std::size_t c = 0; c < n_cells; ++c)
      {
        double change = 0;
        for (unsigned int a = 0; a < n_p; ++a)
          {
            const std::size_t k = (2 * c + 1) * n_p + a;
            change += std::pow(cells(k) - factor_cells(k), 2);
          }
        if (!(std::sqrt(change) * cell_scale[c] <= pressure_tolerance))
          return false;
      }
    return true;
  }

  void
  TangentReuse::record(const double          h,
                       const Vector<double> &u,
                       const Vector<double> &cells)
  {
    valid        = true;
    factor_h     = h;
    factor_u     = u;
    factor_cells = cells;
  }
} // namespace softgrain
