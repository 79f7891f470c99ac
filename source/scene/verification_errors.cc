#include <softgrain/scene/verification_errors.h>

#include <deal.II/base/function_lib.h>
#include <deal.II/numerics/vector_tools.h>

namespace softgrain
{
  DisplacementErrors
  displacement_errors(const DeformableBody<2> &body, const Function<2> &exact)
  {
    // two more points than the element's rule so the error integral is accurate
    const QGauss<2>      quadrature(body.parameters().degree + 3);
    Vector<float>        per_cell(body.triangulation().n_active_cells());
    const Vector<double> zero_state(body.n_dofs());
    auto norm = [&](const Vector<double> &state, const VectorTools::NormType type) {
      VectorTools::integrate_difference(
          body.mapping(), body.dof_handler(), state, exact, per_cell, quadrature, type);
      return VectorTools::compute_global_error(body.triangulation(), per_cell, type);
    };
    DisplacementErrors errors;
    errors.L2             = norm(body.displacement(), VectorTools::L2_norm);
    errors.H1             = norm(body.displacement(), VectorTools::H1_seminorm);
    const double exact_L2 = norm(zero_state, VectorTools::L2_norm);
    const double exact_H1 = norm(zero_state, VectorTools::H1_seminorm);
    errors.relative_L2    = errors.L2 / exact_L2;
    errors.relative_H1    = errors.H1 / exact_H1;
    return errors;
  }
} // namespace softgrain
