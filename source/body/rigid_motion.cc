#include <softgrain/body/rigid_motion.h>

#include <deal.II/dofs/dof_tools.h>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  RigidMotion::RigidMotion(const DeformableBody<2> &body,
                           const Vector<double>    &lumped_mass)
      : weights(lumped_mass)
  {
    const auto &dof_handler = body.dof_handler();
    const auto &fe          = dof_handler.get_fe();
    dof_component.resize(dof_handler.n_dofs());
    dof_partner.resize(dof_handler.n_dofs());
    dof_reference.resize(dof_handler.n_dofs());
    dealii::DoFTools::map_dofs_to_support_points(
        body.mapping(), dof_handler, dof_reference);
    std::vector<dealii::types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        cell->get_dof_indices(indices);
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          {
            const auto [component, base] = fe.system_to_component_index(i);
            dof_component[indices[i]]    = component;
            dof_partner[indices[i]] =
                indices[fe.component_to_system_index(1 - component, base)];
          }
      }
  }

  RigidMotion::Fit
  RigidMotion::best_fit(const Vector<double> &u, const Vector<double> &reference) const
  {
    // the rigid motion between: x - c = R (x_f - c_f) + the deformation
    double centre[2] = {0, 0}, centre_f[2] = {0, 0}, weight = 0;
    for (unsigned int i = 0; i < u.size(); ++i)
      {
        const unsigned int d = dof_component[i];
        const double       x = dof_reference[i][d];
        centre[d] += weights(i) * (x + u(i));
        centre_f[d] += weights(i) * (x + reference(i));
        if (d == 0)
          weight += weights(i);
      }
    for (unsigned int d = 0; d < 2; ++d)
      {
        centre[d] /= weight;
        centre_f[d] /= weight;
      }
    const auto relative =
        [&](const unsigned int i, const Vector<double> &w, const double *c) {
          const unsigned int j = dof_partner[i];
          return Tensor<1, 2>(
              {dof_reference[i][0] + w(i) - c[0], dof_reference[j][1] + w(j) - c[1]});
        };
    double dot = 0, cross = 0;
    for (unsigned int i = 0; i < u.size(); ++i)
      if (dof_component[i] == 0)
        {
          const Tensor<1, 2> p = relative(i, u, centre),
                             q = relative(i, reference, centre_f);
          dot += weights(i) * (q * p);
          cross += weights(i) * (q[0] * p[1] - q[1] * p[0]);
        }
    const double angle = std::atan2(cross, dot);
    Fit          fit;
    fit.cos = std::cos(angle);
    fit.sin = std::sin(angle);
    for (unsigned int i = 0; i < u.size(); ++i)
      if (dof_component[i] == 0)
        {
          const Tensor<1, 2> p = relative(i, u, centre),
                             q = relative(i, reference, centre_f);
          fit.deviation        = std::max(fit.deviation,
                                   (p - Tensor<1, 2>({fit.cos * q[0] - fit.sin * q[1],
                                                             fit.sin * q[0] + fit.cos * q[1]}))
                                       .norm());
        }
    return fit;
  }

  double
  RigidMotion::rotation(const Vector<double> &u,
                        const Vector<double> &f,
                        Vector<double>       &r) const
  {
    const std::size_t n = u.size();
    Vector<double>    x(n);
    double            centre[2] = {0, 0}, weight[2] = {0, 0};
    for (std::size_t i = 0; i < n; ++i)
      {
        x(i) = dof_reference[i][dof_component[i]] + u(i);
        centre[dof_component[i]] += weights(i) * x(i);
        weight[dof_component[i]] += weights(i);
      }
    r.reinit(n);
    double virial = 0;
    for (std::size_t i = 0; i < n; ++i)
      {
        const unsigned int d = dof_component[i];
        const double       other =
            x(dof_partner[i]) - centre[1 - d] / weight[1 - d]; // the other coordinate
        r(i) = d == 0 ? -other : other;
        virial -= f(i) * (x(i) - centre[d] / weight[d]);
      }
    return virial;
  }

  void
  RigidMotion::turn_pairs(Eigen::MatrixXd &y, const double c, const double sn) const
  {
    for (long j = 0; j < y.cols(); ++j)
      for (std::size_t i = 0; i < dof_component.size(); ++i)
        if (dof_component[i] == 0)
          {
            const double a = y(i, j), b = y(dof_partner[i], j);
            y(i, j)              = c * a - sn * b;
            y(dof_partner[i], j) = sn * a + c * b;
          }
  }
} // namespace softgrain
