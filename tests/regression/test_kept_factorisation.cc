// A kept factorisation (Time integration/Tangent reuse tolerance) of a body that
// rotates: frame invariance makes the tangent of the rotated body the rotated tangent,
// so the integrator solves with the kept matrix turned by the body's rigid rotation since
// its assembly. A free, nearly incompressible disk spinning with a shear vibration must
// then follow the same path as with a fresh factorisation at every step, keep its area,
// and keep its factorisation while it spins (without the turn, a rotation of only
// 2e-3 rad since the assembly let the stale volumetric stiffness kick the spin of
// bodies in a packing several-fold in one step).
#include <softgrain/body/body_meshes.h>
#include <softgrain/body/deformable_body.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace softgrain;

namespace
{
  /// omega e_z x X (a spin about the disk's centre, the origin) plus the isochoric
  /// shear rate rate (X, -Y)
  class SpinAndShear : public Function<2>
  {
  public:
    SpinAndShear(const double omega, const double rate)
        : Function<2>(2)
        , omega(omega)
        , rate(rate)
    {
    }
    double
    value(const Point<2> &X, const unsigned int c) const override
    {
      return c == 0 ? -omega * X[1] + rate * X[0] : omega * X[0] - rate * X[1];
    }

  private:
    double omega, rate;
  };

  struct History
  {
    std::vector<double> omega, area_change;
    unsigned int        factorisations = 0;
  };

  History
  spin(const double omega, const double reuse, const unsigned int steps)
  {
    FiniteElementParameters fe;
    fe.formulation = Formulation::three_field;
    fe.degree      = 2;
    DeformableBody<2> body(fe, NeoHookeanPlaneStrain::from_young_poisson(1.0, 0.4999));
    body_meshes::disk(body.triangulation(), Point<2>(0, 0), 0.5, 1);
    body.setup();
    std::vector<RigidWall>           walls;
    const double                     h = 4, density = 1;
    MoreauJeanIntegrator::Parameters parameters;
    parameters.theta             = 1;
    parameters.linearly_implicit = true;
    parameters.max_mass_shift    = 1e4;
    parameters.tangent_reuse     = reuse;
    MoreauJeanIntegrator integrator(
        body, walls, density, parameters, ContactSolver::Parameters(), 1.0);
    VectorTools::interpolate(body.mapping(),
                             body.dof_handler(),
                             SpinAndShear(omega, 0.02 * omega),
                             integrator.velocity());
    const double area_0 = body.current_volume(body.displacement());

    // the angular velocity L / I about the mass centre with the consistent mass
    Vector<double> ones(body.n_dofs()), lumped(body.n_dofs());
    ones = 1.0;
    SparseMatrix<double> mass(body.sparsity_pattern());
    body.assemble_mass_matrix(1.0, mass);
    mass.vmult(lumped, ones);
    std::vector<Point<2>> support(body.n_dofs());
    DoFTools::map_dofs_to_support_points(body.mapping(), body.dof_handler(), support);
    std::vector<unsigned int> component(body.n_dofs());
    for (const auto &cell : body.dof_handler().active_cell_iterators())
      {
        std::vector<types::global_dof_index> dofs(cell->get_fe().n_dofs_per_cell());
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < dofs.size(); ++i)
          component[dofs[i]] = cell->get_fe().system_to_component_index(i).first;
      }
    const auto angular_velocity = [&]() {
      const Vector<double> &u    = body.displacement();
      double                c[2] = {0, 0}, w[2] = {0, 0};
      for (unsigned int i = 0; i < u.size(); ++i)
        {
          c[component[i]] += lumped(i) * (support[i][component[i]] + u(i));
          w[component[i]] += lumped(i);
        }
      // r = e_z x (x - c) by DoF: x-DoFs get -(y - c_y), y-DoFs x - c_x; the support
      // points of a node's two DoFs coincide
      Vector<double>      r(u.size()), Mr(u.size());
      std::vector<double> x_of(u.size());
      for (unsigned int i = 0; i < u.size(); ++i)
        x_of[i] = support[i][component[i]] + u(i) - c[component[i]] / w[component[i]];
      for (const auto &cell : body.dof_handler().active_cell_iterators())
        {
          std::vector<types::global_dof_index> dofs(cell->get_fe().n_dofs_per_cell());
          cell->get_dof_indices(dofs);
          const auto &fe_cell = cell->get_fe();
          for (unsigned int i = 0; i < dofs.size(); ++i)
            {
              const auto [d, base] = fe_cell.system_to_component_index(i);
              const auto partner   = dofs[fe_cell.component_to_system_index(1 - d, base)];
              r(dofs[i])           = d == 0 ? -x_of[partner] : x_of[partner];
            }
        }
      mass.vmult(Mr, r);
      return (Mr * integrator.velocity()) / (Mr * r);
    };

    History history;
    for (unsigned int n = 0; n < steps; ++n)
      {
        const auto report = integrator.step(h);
        EXPECT_TRUE(report.converged) << report.failure;
        history.factorisations += report.work.body_factorisations;
        history.omega.push_back(angular_velocity());
        history.area_change.push_back(body.current_volume(body.displacement()) / area_0 -
                                      1);
      }
    return history;
  }
} // namespace

TEST(KeptFactorisation, TurnsWithASpinningDisk)
{
  const unsigned int steps = 60;
  // 4e-3 and 1e-3 rad per step: beyond and within the displacement test's 1e-3 d
  for (const double omega : {1e-3, 2.5e-4})
    {
      SCOPED_TRACE("omega " + std::to_string(omega));
      const History fresh = spin(omega, 0, steps), kept = spin(omega, 1e-3, steps);
      EXPECT_EQ(fresh.factorisations, steps);
      // the spin is kept: the factorisation lasts while the shear vibration is small
      EXPECT_LT(kept.factorisations, steps / 4);
      double omega_difference = 0, area_difference = 0, area_change = 0;
      for (unsigned int n = 0; n < steps; ++n)
        {
          omega_difference =
              std::max(omega_difference, std::abs(kept.omega[n] - fresh.omega[n]));
          area_difference = std::max(
              area_difference, std::abs(kept.area_change[n] - fresh.area_change[n]));
          area_change = std::max(area_change, std::abs(kept.area_change[n]));
        }
      std::cout << "omega " << omega << ": factorisations " << kept.factorisations
                << " of " << steps << ", max |omega kept - fresh| / omega "
                << omega_difference / omega << ", max area change kept " << area_change
                << ", max |kept - fresh| " << area_difference
                << ", final omega / omega_0 fresh " << fresh.omega.back() / omega
                << std::endl;
      EXPECT_LT(omega_difference, 1e-3 * omega);
      EXPECT_LT(area_difference, 1e-7);
    }
}
