// The contact patch tests: two blocks with a non-matching interface, all contacts
// frictionless, must end in a homogeneous state that the Q_k space holds exactly.
// The interface then has to pass the uniform pressure as the consistent nodal forces
// of each side.
// - Straight: the blocks are stacked between a fixed bottom plate and a
//   pressure-driven top plate: uniaxial stress sigma_yy = -P.
// - Curved: the interface is the parabola y = 1 + c (x - 1)^2, which Q_k (k >= 2)
//   holds exactly, and the blocks sit in a box of two fixed and two pressure-driven
//   walls: hydrostatic stress, whose traction -P n is normal on any curve (uniaxial
//   stress would need friction there).
// The mortar rows do this to solver precision: uniform multipliers and affine
// displacements. Node-to-segment does not: its nodal forces are not those of a
// uniform traction on the other side's faces, with one pass or two.
#include <softgrain/body/deformable_body.h>
#include <softgrain/contact/contact_discretisation.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold.h>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <map>
#include <memory>

using namespace softgrain;

namespace
{
  struct PatchResult
  {
    double multiplier_spread = 0; ///< (max - min) / mean of the interface tractions
    double affine_residual   = 0; ///< the largest distance of a node from x = F X + c
    double stretch           = 0; ///< F_xx of the upper block
    bool   converged         = true;
  };

  /// The largest distance of the body's support points from the affine map fitted to
  /// them (least squares), and the fitted F_xx.
  std::pair<double, double>
  affine_fit(const DeformableBody<2> &body)
  {
    std::map<types::global_dof_index, Point<2>> support;
    DoFTools::map_dofs_to_support_points(body.mapping(), body.dof_handler(), support);
    // pair the two DoFs of each support point (x DoFs are even in FESystem order per
    // vertex; pair by position instead, which holds for any numbering)
    std::map<std::pair<long, long>, std::array<types::global_dof_index, 2>> nodes;
    std::vector<unsigned int>            component(body.n_dofs());
    std::vector<types::global_dof_index> local(body.finite_element().n_dofs_per_cell());
    for (const auto &cell : body.dof_handler().active_cell_iterators())
      {
        cell->get_dof_indices(local);
        for (unsigned int i = 0; i < local.size(); ++i)
          component[local[i]] = body.finite_element().system_to_component_index(i).first;
      }
    for (const auto &[dof, X] : support)
      nodes[{std::lround(X[0] * 1e9), std::lround(X[1] * 1e9)}][component[dof]] = dof;
    Eigen::MatrixXd A(nodes.size(), 3);
    Eigen::MatrixXd b(nodes.size(), 2);
    unsigned int    row = 0;
    for (const auto &[key, dofs] : nodes)
      {
        const Point<2> X = support.at(dofs[0]);
        A.row(row) << X[0], X[1], 1;
        for (unsigned int d = 0; d < 2; ++d)
          b(row, d) = X[d] + body.displacement()(dofs[d]);
        ++row;
      }
    const Eigen::MatrixXd coefficients = A.colPivHouseholderQr().solve(b);
    const Eigen::MatrixXd residual     = A * coefficients - b;
    return {residual.rowwise().norm().maxCoeff(), coefficients(0, 0)};
  }

  /// A block of [0, 2] x [bottom, top] whose edge at y = 1 is raised to the parabola
  /// 1 + c (x - 1)^2, the other edge kept: (X, Y) -> (X, Y + f(X) (Y - far) / (1 -
  /// far)), f(X) = c (X - 1)^2, on every cell and face. In this chart the support
  /// points of a face are spaced affinely in x, so both sides' Q_k curves (k >= 2)
  /// are the parabola itself and their parameters are affine in each other.
  class RaisedEdge : public ChartManifold<2>
  {
  public:
    RaisedEdge(const double c_, const double far_)
        : c(c_)
        , far(far_)
    {
    }
    std::unique_ptr<Manifold<2>>
    clone() const override
    {
      return std::make_unique<RaisedEdge>(c, far);
    }
    Point<2>
    push_forward(const Point<2> &X) const override
    {
      return {X[0], X[1] + f(X[0]) * (X[1] - far) / (1 - far)};
    }
    Point<2>
    pull_back(const Point<2> &x) const override
    {
      // y - far = (Y - far) (1 + f / (1 - far))
      return {x[0], far + (x[1] - far) / (1 + f(x[0]) / (1 - far))};
    }

  private:
    double
    f(const double X) const
    {
      return c * (X - 1) * (X - 1);
    }
    double c, far;
  };

  /// a block whose edge y = 1 is raised by c (x - 1)^2 (c = 0: straight)
  void
  make_block(Triangulation<2>  &triangulation,
             const unsigned int cells_along,
             const double       bottom,
             const double       top,
             const double       c)
  {
    GridGenerator::subdivided_hyper_rectangle(
        triangulation, {cells_along, 2}, Point<2>(0, bottom), Point<2>(2, top));
    if (c == 0)
      return;
    const RaisedEdge chart(c, bottom == 1 ? top : bottom);
    GridTools::transform(
        [&](const Point<2> &X) {
          return chart.push_forward(X);
        },
        triangulation);
    triangulation.set_all_manifold_ids(0);
    triangulation.set_manifold(0, chart);
  }

  /// a frictionless wall of inward normal @p n at @p position, fixed or
  /// pressure-driven
  RigidWall
  patch_wall(const Tensor<1, 2> &n, const double position, const double pressure = 0)
  {
    RigidWall wall;
    wall.normal   = n;
    wall.position = position;
    if (pressure > 0)
      {
        wall.mode     = RigidWall::Mode::pressure;
        wall.pressure = pressure;
        wall.length   = 2;
        wall.mass     = 1;
      }
    return wall;
  }

  /// @p curvature c = 0: the straight interface under uniaxial stress; c > 0: the
  /// parabola under hydrostatic stress
  PatchResult
  run_patch(const unsigned int                  degree,
            const ContactDiscretisation::Method method,
            const bool                          two_passes,
            const bool                          linear_multipliers = false,
            const double                        curvature          = 0)
  {
    FiniteElementParameters fe;
    fe.formulation        = Formulation::displacement;
    fe.degree             = degree;
    const auto        law = NeoHookeanPlaneStrain::from_young_poisson(1.0, 0.3);
    DeformableBody<2> lower(fe, law), upper(fe, law);
    // 3 cells against 4 along the interface: no node of one side faces one of the
    // other but the two ends
    make_block(lower.triangulation(), 3, 0, 1, curvature);
    make_block(upper.triangulation(), 4, 1, 2, curvature);
    lower.setup();
    upper.setup();

    const double           P     = 0.01;
    std::vector<RigidWall> walls = {patch_wall(Tensor<1, 2>({0, 1}), 0),
                                    patch_wall(Tensor<1, 2>({0, -1}), -2, P)};
    if (curvature > 0)
      {
        walls.push_back(patch_wall(Tensor<1, 2>({1, 0}), 0));
        walls.push_back(patch_wall(Tensor<1, 2>({-1, 0}), -2, P));
      }

    MoreauJeanIntegrator::Parameters parameters;
    parameters.theta            = 1;
    parameters.mass_damping     = 1;
    parameters.alert_distance   = 0.05;
    parameters.newton_tolerance = 1e-13;
    BodyContact::Parameters contact;
    contact.enabled    = true;
    contact.two_passes = two_passes;
    // exact (active set) contact solves, without the default's regularisation
    ContactSolver::Parameters solver;
    solver.tolerance      = 1e-14;
    solver.regularisation = 0;
    ContactDiscretisation discretisation;
    discretisation.method             = method;
    discretisation.linear_multipliers = linear_multipliers;
    MoreauJeanIntegrator integrator(
        {&lower, &upper}, walls, 1.0, parameters, solver, contact, 1.0, discretisation);

    PatchResult result;
    // to rest: a failed step is cut, as the scenes do
    double h = 1;
    for (unsigned int step = 0; step < 400; ++step)
      {
        while (!integrator.step(h).converged)
          if ((h /= 2) < 1e-3)
            {
              result.converged = false;
              return result;
            }
        h = std::min(1.0, 2 * h);
      }
    // the tractions the interface passes, per reference length of the side that
    // carries them (the slave: the upper block's finer faces, or the contact's body)
    double       lowest = 1e300, highest = -1e300, sum = 0;
    unsigned int n = 0;
    for (const auto &c : integrator.contacts())
      if (c.wall < 0 && c.force(0) > 0)
        {
          const double traction =
              c.force(0) / (c.weight > 0
                                ? c.weight
                                : integrator.boundary_curve(c.body).weight(c.node));
          lowest  = std::min(lowest, traction);
          highest = std::max(highest, traction);
          sum += traction;
          ++n;
        }
    result.multiplier_spread      = n > 0 ? (highest - lowest) / (sum / n) : 1;
    const auto [r_lower, F_lower] = affine_fit(lower);
    const auto [r_upper, F_upper] = affine_fit(upper);
    result.affine_residual        = std::max(r_lower, r_upper);
    result.stretch                = F_upper;
    return result;
  }

  constexpr double interface_curvature = 0.25; ///< c of y = 1 + c (x - 1)^2 [1/m]
} // namespace

TEST(ContactPatch, MortarPassesUniformPressureAcrossNonMatchingInterface)
{
  for (const bool linear : {false, true})
    for (const unsigned int k : {1u, 2u, 3u})
      {
        if (linear && k == 1)
          continue; // the same multipliers
        const PatchResult r =
            run_patch(k, ContactDiscretisation::Method::mortar, false, linear);
        std::cout << "mortar, " << (linear ? "linear" : "standard") << " multipliers, Q"
                  << k << ": traction spread " << r.multiplier_spread
                  << ", largest distance from an affine map " << r.affine_residual
                  << ", F_xx - 1 = " << r.stretch - 1 << std::endl;
        ASSERT_TRUE(r.converged);
        // round-off amplified by the conditioning of the Delassus matrix (Q1: 1e-13;
        // Q2, Q3: ~1e-8)
        EXPECT_LT(r.multiplier_spread, 1e-7);
        EXPECT_LT(r.affine_residual, 1e-10);
        EXPECT_GT(r.stretch - 1, 1e-3); // the blocks did spread sideways (nu = 0.3)
      }
}

TEST(ContactPatch, NodeToSegmentFailsIt)
{
  for (const bool two_passes : {false, true})
    {
      const PatchResult r =
          run_patch(2, ContactDiscretisation::Method::node_to_segment, two_passes);
      std::cout << "node to segment, " << (two_passes ? "two passes" : "one pass")
                << ", Q2: traction spread " << r.multiplier_spread
                << ", largest distance from an affine map " << r.affine_residual
                << std::endl;
      ASSERT_TRUE(r.converged);
      EXPECT_GT(r.affine_residual, 1e-4);
      EXPECT_GT(r.multiplier_spread, 0.1);
    }
}

// The parabola y = 1 + c (x - 1)^2 with c = 0.25 (slope 0.5 at the walls), 3 against 4
// faces, under hydrostatic pressure: the multipliers act along the master's normal
// under each quadrature point, so the uniform pressure passes the curve itself.
TEST(ContactPatch, MortarPassesUniformPressureAcrossCurvedNonMatchingInterface)
{
  for (const bool linear : {false, true})
    for (const unsigned int k : {2u, 3u, 4u})
      {
        const PatchResult r = run_patch(
            k, ContactDiscretisation::Method::mortar, false, linear, interface_curvature);
        std::cout << "curved interface, mortar, " << (linear ? "linear" : "standard")
                  << " multipliers, Q" << k << ": traction spread " << r.multiplier_spread
                  << ", largest distance from an affine map " << r.affine_residual
                  << ", F_xx - 1 = " << r.stretch - 1 << std::endl;
        ASSERT_TRUE(r.converged);
        EXPECT_LT(r.multiplier_spread, 1e-7);
        EXPECT_LT(r.affine_residual, 1e-10);
        EXPECT_LT(r.stretch - 1, -1e-3); // hydrostatic: the blocks did shrink
      }
}

TEST(ContactPatch, NodeToSegmentFailsItOnTheCurvedInterface)
{
  for (const bool two_passes : {false, true})
    {
      const PatchResult r = run_patch(2,
                                      ContactDiscretisation::Method::node_to_segment,
                                      two_passes,
                                      false,
                                      interface_curvature);
      std::cout << "curved interface, node to segment, "
                << (two_passes ? "two passes" : "one pass") << ", Q2: traction spread "
                << r.multiplier_spread << ", largest distance from an affine map "
                << r.affine_residual << std::endl;
      ASSERT_TRUE(r.converged);
      EXPECT_GT(r.affine_residual, 1e-4);
      EXPECT_GT(r.multiplier_spread, 0.1);
    }
}
