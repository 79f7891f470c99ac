// The pieces of the Moreau-Jean integrator, each against an independent answer: the
// contact detection against geometry done by hand, the warm-start keys, the rigid
// motions of a body against exact rigid motions interpolated on its DoFs, the kept
// factorisation's test, the iteration matrix, its compliance columns and the condensed
// contact problem against dense linear algebra, the contact solver's dispatch, and the
// scenes' time step controller and equilibrium test against sequences worked out by
// hand.
#include <softgrain/body/body_meshes.h>
#include <softgrain/body/deformable_body.h>
#include <softgrain/body/rigid_motion.h>
#include <softgrain/contact/contact_candidate.h>
#include <softgrain/contact/contact_detection.h>
#include <softgrain/contact/contact_solver.h>
#include <softgrain/scene/box_walls.h>
#include <softgrain/scene/equilibrium_criterion.h>
#include <softgrain/scene/time_step_controller.h>
#include <softgrain/solver/body_iteration_matrix.h>
#include <softgrain/solver/compliance_cache.h>
#include <softgrain/solver/contact_condensation.h>
#include <softgrain/solver/step_report.h>
#include <softgrain/solver/tangent_reuse.h>

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <tuple>

using namespace softgrain;

namespace
{
  // ---------------------------------------------------------------- detection helpers

  BoundaryKinematics
  at_rest(const std::vector<Point<2>> &polygon)
  {
    BoundaryKinematics k;
    k.position = polygon;
    k.velocity.assign(polygon.size(), Tensor<1, 2>());
    return k;
  }

  ContactDetection::Settings
  detection_settings(const double alert, const bool bodies, const bool two_passes)
  {
    ContactDetection::Settings s;
    s.theta                   = 1;
    s.alert_distance          = alert;
    s.length_scale            = 1;
    s.body_contact.enabled    = bodies;
    s.body_contact.two_passes = two_passes;
    s.body_contact.friction   = 0.25;
    return s;
  }

  /// the 2 n_faces nodes of a Q2 unit circle's boundary around @p centre, the first
  /// (a vertex) at the angle @p start, counter-clockwise
  std::vector<Point<2>>
  q2_circle_nodes(const Point<2> &centre, const double start, const unsigned int n_faces)
  {
    const double          pi = std::acos(-1.0);
    std::vector<Point<2>> x;
    for (unsigned int a = 0; a < 2 * n_faces; ++a)
      {
        const double angle = start + a * pi / n_faces;
        x.emplace_back(centre[0] + std::cos(angle), centre[1] + std::sin(angle));
      }
    return x;
  }
  /// its vertices: every other node
  std::vector<unsigned int>
  q2_circle_vertices(const unsigned int n_faces)
  {
    std::vector<unsigned int> vertices;
    for (unsigned int a = 0; a < 2 * n_faces; a += 2)
      vertices.push_back(a);
    return vertices;
  }

  RigidWall
  fixed_wall(const double nx, const double ny, const double position, const double mu)
  {
    RigidWall w;
    w.normal[0] = nx;
    w.normal[1] = ny;
    w.position  = position;
    w.mode      = RigidWall::Mode::fixed;
    w.friction  = mu;
    return w;
  }

  /// (body, node, wall) of the wall candidates; (body, node, -1 - other, segment) of
  /// the segment ones
  std::set<std::tuple<unsigned int, unsigned int, int, unsigned int>>
  pairs_of(const std::vector<ContactCandidate> &candidates)
  {
    std::set<std::tuple<unsigned int, unsigned int, int, unsigned int>> pairs;
    for (const auto &c : candidates)
      pairs.emplace(c.contact.body,
                    c.contact.node,
                    c.contact.wall >= 0 ? c.contact.wall
                                        : -1 - static_cast<int>(c.contact.other),
                    c.contact.wall >= 0 ? 0u : c.contact.segment);
    return pairs;
  }

  const ContactCandidate *
  find_candidate(const std::vector<ContactCandidate> &candidates,
                 const unsigned int                   body,
                 const unsigned int                   node,
                 const int                            wall,
                 const unsigned int                   segment = 0)
  {
    for (const auto &c : candidates)
      if (c.contact.body == body && c.contact.node == node && c.contact.wall == wall &&
          (wall >= 0 || c.contact.segment == segment))
        return &c;
    return nullptr;
  }

  // ------------------------------------------------------------------- body helpers

  /// A vector field given by a function of the reference position.
  class Field : public Function<2>
  {
  public:
    explicit Field(std::function<Tensor<1, 2>(const Point<2> &)> f)
        : Function<2>(2)
        , f(std::move(f))
    {
    }
    double
    value(const Point<2> &X, const unsigned int c) const override
    {
      return f(X)[c];
    }

  private:
    std::function<Tensor<1, 2>(const Point<2> &)> f;
  };

  Tensor<1, 2>
  rotate(const double angle, const Tensor<1, 2> &v)
  {
    return Tensor<1, 2>({std::cos(angle) * v[0] - std::sin(angle) * v[1],
                         std::sin(angle) * v[0] + std::cos(angle) * v[1]});
  }

  /// a smooth non-affine deformation (that of test_rotation_stiffness.cc)
  Tensor<1, 2>
  deformation(const Point<2> &X)
  {
    return Tensor<1, 2>(
        {-0.12 * X[0] + 0.03 * X[0] * X[1], 0.04 * X[1] - 0.02 * X[0] * X[0]});
  }

  /// the displacement that takes X + u_ref(X) rigidly to p + R(a) (X + u_ref - p) + t
  std::function<Tensor<1, 2>(const Point<2> &)>
  rigid_image(const double                                  angle,
              const Point<2>                               &p,
              const Tensor<1, 2>                           &t,
              std::function<Tensor<1, 2>(const Point<2> &)> u_ref)
  {
    return [=](const Point<2> &X) {
      const Tensor<1, 2> x = X + u_ref(X);
      return Tensor<1, 2>(p + rotate(angle, x - p) + t - X);
    };
  }

  FiniteElementParameters
  fe_parameters(const Formulation formulation)
  {
    FiniteElementParameters fe;
    fe.degree      = 2;
    fe.formulation = formulation;
    return fe;
  }

  /// A Q2 disk of radius 0.5 (hyper_ball refined once, 16 boundary nodes) with its
  /// mass matrix (density 1), lumped mass M 1, tangent at u = 0 and rigid motions; and,
  /// found here independently of RigidMotion, each DoF's support point, component and
  /// the DoF of the other component at the same point.
  struct Disk
  {
    explicit Disk(const Formulation formulation = Formulation::displacement,
                  const Point<2>   &centre      = Point<2>(0, 0))
        : body(fe_parameters(formulation),
               NeoHookeanPlaneStrain::from_young_poisson(1.0, 0.3))
    {
      body_meshes::disk(body.triangulation(), centre, 0.5, 1);
      body.setup();
      n = body.n_dofs();
      body.assemble_mass_matrix(1.0, M);
      Vector<double> ones(n);
      ones = 1.0;
      lumped.reinit(n);
      M.vmult(lumped, ones);
      rigid = std::make_unique<RigidMotion>(body, lumped);
      K.reinit(body.sparsity_pattern());
      tangent(Vector<double>(n));

      support.resize(n);
      DoFTools::map_dofs_to_support_points(body.mapping(), body.dof_handler(), support);
      component.resize(n);
      const auto                          &fe = body.finite_element();
      std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
      for (const auto &cell : body.dof_handler().active_cell_iterators())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < indices.size(); ++i)
            component[indices[i]] = fe.system_to_component_index(i).first;
        }
      std::map<std::pair<long, long>, std::array<unsigned int, 2>> at;
      for (unsigned int i = 0; i < n; ++i)
        at[{std::lround(support[i][0] * 1e9), std::lround(support[i][1] * 1e9)}]
          [component[i]] = i;
      partner.resize(n);
      for (const auto &[key, dofs] : at)
        {
          partner[dofs[0]] = dofs[1];
          partner[dofs[1]] = dofs[0];
        }
    }

    /// K <- the tangent at @p u
    void
    tangent(const Vector<double> &u)
    {
      Vector<double> rhs(n), f_int(n);
      body.assemble_serial(
          u, DeadLoad<2>(), 0.0, body.hanging_node_constraints(), &K, &rhs, &f_int);
    }

    Vector<double>
    interpolate(const std::function<Tensor<1, 2>(const Point<2> &)> &f) const
    {
      Vector<double> u(n);
      VectorTools::interpolate(body.mapping(), body.dof_handler(), Field(f), u);
      return u;
    }

    DeformableBody<2>            body;
    unsigned int                 n = 0;
    SparseMatrix<double>         M, K;
    Vector<double>               lumped;
    std::unique_ptr<RigidMotion> rigid;
    std::vector<Point<2>>        support;
    std::vector<unsigned int>    component, partner;
  };

  Eigen::MatrixXd
  dense(const SparseMatrix<double> &A)
  {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(A.m(), A.n());
    for (unsigned int row = 0; row < A.m(); ++row)
      for (auto e = A.begin(row); e != A.end(row); ++e)
        D(row, e->column()) = e->value();
    return D;
  }

  Eigen::VectorXd
  to_eigen(const Vector<double> &v)
  {
    return Eigen::Map<const Eigen::VectorXd>(v.begin(), v.size());
  }

  Eigen::MatrixXd
  random_matrix(std::mt19937 &generator, const long rows, const long cols)
  {
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    Eigen::MatrixXd                        B(rows, cols);
    for (long i = 0; i < B.size(); ++i)
      B.data()[i] = uniform(generator);
    return B;
  }

  double
  relative_difference(const Eigen::MatrixXd &a, const Eigen::MatrixXd &b)
  {
    return (a - b).norm() / b.norm();
  }

  /// Q as a dense matrix: RigidMotion::turn_pairs of the identity
  Eigen::MatrixXd
  turn_matrix(const RigidMotion &rigid, const unsigned int n, double c, double s)
  {
    Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    rigid.turn_pairs(Q, c, s);
    return Q;
  }

  /// the 4-contact problem u = W r + q of the dispatch tests: W = B B^T / 8 + I / 2
  /// (symmetric positive definite), three contacts pressed (q_n < 0), one open
  FrictionContactProblem
  small_problem(const double mu)
  {
    std::mt19937          generator(11);
    const Eigen::MatrixXd B = random_matrix(generator, 8, 8);
    const Eigen::MatrixXd W =
        B * B.transpose() / 8 + 0.5 * Eigen::MatrixXd::Identity(8, 8);
    FrictionContactProblem problem;
    problem.n_contacts = 4;
    problem.W          = W.sparseView();
    problem.q.resize(8);
    problem.q << -1, 0.2, 0.5, -0.4, -0.3, 0.1, -0.8, 0.3;
    problem.mu = Eigen::VectorXd::Constant(4, mu);
    return problem;
  }
} // namespace

// =================================================================== contact detection

// Node-to-wall: at rest, exactly the nodes closer to a wall than the alert distance are
// candidates, with the wall's normal, its friction, the gap g itself as offset (theta =
// 1) and the node as the only term; a node beyond the alert distance becomes one when it
// approaches fast enough to cover the difference twice in the step (g < alert + 2 h
// max(-rate, 0)), with the offset g + h (1 - theta) rate at theta = 1/2; a forced pair
// is a candidate at any gap.
TEST(ContactDetection, NodeToWallCandidatesAreTheNodesWithinReach)
{
  // a square-ish polygon above the floor y = 0, right of the wall x = -0.02
  const std::vector<Point<2>>  polygon = {Point<2>(0, 0.01),
                                          Point<2>(0.5, 0.03),
                                          Point<2>(1, 0.07),
                                          Point<2>(1, 1),
                                          Point<2>(0, 1)};
  const std::vector<RigidWall> walls   = {fixed_wall(0, 1, 0, 0.3),
                                          fixed_wall(1, 0, -0.02, 0.1)};
  const std::vector<double>    no_force(2, 0.0);
  const double                 h = 0.1, alert = 0.05;
  const ContactDetection       detection(detection_settings(alert, false, false));

  BoundaryKinematics body       = at_rest(polygon);
  auto               candidates = detection.detect({body}, walls, no_force, h);
  using Pair = std::tuple<unsigned int, unsigned int, int, unsigned int>;
  EXPECT_EQ(pairs_of(candidates),
            (std::set<Pair>{{0, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 4, 1, 0}}));
  for (const auto &c : candidates)
    {
      const RigidWall &wall = walls[c.contact.wall];
      EXPECT_EQ(c.gap0, wall.gap(polygon[c.contact.node]));
      EXPECT_LT(c.gap0, alert);
      EXPECT_EQ(c.contact.normal, wall.normal);
      EXPECT_EQ(c.mu, wall.friction);
      ASSERT_EQ(c.n_terms, 1u);
      EXPECT_EQ(c.terms[0].body, 0u);
      EXPECT_EQ(c.terms[0].node, c.contact.node);
      EXPECT_EQ(c.terms[0].coefficient, 1.0);
    }
  EXPECT_NEAR(find_candidate(candidates, 0, 1, 0)->gap0, 0.03, 1e-16);

  // node 2 at g = 0.07: the step's reach is 0.05 + 2 h v = 0.072 at v = 0.11, 0.068 at
  // v = 0.09; a tangential velocity does not count
  body.velocity[2] = Tensor<1, 2>({0.0, -0.11});
  candidates       = detection.detect({body}, walls, no_force, h);
  ASSERT_NE(find_candidate(candidates, 0, 2, 0), nullptr);
  EXPECT_EQ(find_candidate(candidates, 0, 2, 0)->gap0, 0.07);
  EXPECT_EQ(candidates.size(), 5u);
  body.velocity[2] = Tensor<1, 2>({0.0, -0.09});
  EXPECT_EQ(find_candidate(detection.detect({body}, walls, no_force, h), 0, 2, 0),
            nullptr);
  body.velocity[2] = Tensor<1, 2>({5.0, 0.0});
  EXPECT_EQ(find_candidate(detection.detect({body}, walls, no_force, h), 0, 2, 0),
            nullptr);

  // theta = 1/2: the offset is the gap half a step on, g + h (1 - theta) rate
  auto half             = detection_settings(alert, false, false);
  half.theta            = 0.5;
  body.velocity[2]      = Tensor<1, 2>({0.0, -0.11});
  const auto theta_half = ContactDetection(half).detect({body}, walls, no_force, h);
  ASSERT_NE(find_candidate(theta_half, 0, 2, 0), nullptr);
  EXPECT_NEAR(find_candidate(theta_half, 0, 2, 0)->gap0, 0.07 - 0.1 * 0.5 * 0.11, 1e-16);

  // forced: node 3 (g = 1 from the floor) against the floor only
  body.velocity[2] = Tensor<1, 2>();
  candidates       = detection.detect({body}, walls, no_force, h, {{0, 3, 0}});
  ASSERT_NE(find_candidate(candidates, 0, 3, 0), nullptr);
  EXPECT_EQ(find_candidate(candidates, 0, 3, 0)->gap0, 1.0);
  EXPECT_EQ(find_candidate(candidates, 0, 3, 1), nullptr);
  EXPECT_EQ(candidates.size(), 5u);
}

// A pressure wall that the last step's contacts did not hold (their force below half the
// applied P L) may fly freely by h^2 P L / m in the step: its reach is alert + h (h P L
// / m) = 0.05 + 0.1 (0.1 x 2 / 0.5) = 0.09; held, it is the alert distance. A velocity
// wall's reach grows by h times its prescribed speed (0.05 + 0.1 x 0.3 = 0.08).
TEST(ContactDetection, FreeWallsWidenTheirReachByTheirFlight)
{
  const std::vector<Point<2>> polygon = {
      Point<2>(0, 0.07), Point<2>(0.5, 0.085), Point<2>(1, 0.095), Point<2>(0.5, 1)};
  const BoundaryKinematics body = at_rest(polygon);
  const ContactDetection   detection(detection_settings(0.05, false, false));
  RigidWall                wall = fixed_wall(0, 1, 0, 0);
  wall.mode                     = RigidWall::Mode::pressure;
  wall.pressure                 = 2;
  wall.length                   = 1;
  wall.mass                     = 0.5;
  using Pair = std::tuple<unsigned int, unsigned int, int, unsigned int>;
  EXPECT_EQ(pairs_of(detection.detect({body}, {wall}, {0.0}, 0.1)),
            (std::set<Pair>{{0, 0, 0, 0}, {0, 1, 0, 0}}));
  EXPECT_EQ(pairs_of(detection.detect({body}, {wall}, {0.99}, 0.1)),
            (std::set<Pair>{{0, 0, 0, 0}, {0, 1, 0, 0}}));
  EXPECT_TRUE(detection.detect({body}, {wall}, {1.0}, 0.1).empty()); // held: 0.5 P L
  wall.mode   = RigidWall::Mode::velocity;
  wall.speed  = 0.3;
  wall.target = 10;
  EXPECT_EQ(pairs_of(detection.detect({body}, {wall}, {0.0}, 0.1)),
            (std::set<Pair>{{0, 0, 0, 0}}));
}

// Node-to-segment: body 0 (a trapezoid) sits 0.02 above the top of body 1 (a square with
// a node in the middle of its top edge). Its two bottom nodes are candidates against
// the top segments of body 1, with H's terms {node: +1, segment ends: -(1 - xi), -xi},
// the gap the distance to the segment's line and its outward normal +y; with two
// passes the mid node of body 1 is a candidate against body 0's bottom (normal -y) too,
// without only body 0's nodes are.
TEST(ContactDetection, NodeToSegmentBetweenTwoBodies)
{
  const std::vector<Point<2>> upper = {
      Point<2>(0.3, 1.02), Point<2>(0.6, 1.02), Point<2>(0.9, 1.5), Point<2>(0, 1.5)};
  const std::vector<Point<2>> lower = {
      Point<2>(0, 0), Point<2>(1, 0), Point<2>(1, 1), Point<2>(0.5, 1), Point<2>(0, 1)};
  const std::vector<BoundaryKinematics> bodies = {at_rest(upper), at_rest(lower)};
  using Pair = std::tuple<unsigned int, unsigned int, int, unsigned int>;

  const auto check = [](const ContactCandidate *c,
                        const unsigned int      body,
                        const unsigned int      other,
                        const unsigned int      first_end,
                        const unsigned int      second_end,
                        const double            xi,
                        const double            normal_y) {
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->contact.wall, -1);
    EXPECT_EQ(c->contact.other, other);
    EXPECT_NEAR(c->contact.xi, xi, 1e-14);
    EXPECT_NEAR(c->gap0, 0.02, 1e-14);
    EXPECT_NEAR(c->contact.normal[0], 0, 1e-15);
    EXPECT_NEAR(c->contact.normal[1], normal_y, 1e-15);
    EXPECT_EQ(c->mu, 0.25);
    ASSERT_EQ(c->n_terms, 3u);
    EXPECT_EQ(c->terms[0].body, body);
    EXPECT_EQ(c->terms[0].node, c->contact.node);
    EXPECT_EQ(c->terms[0].coefficient, 1.0);
    EXPECT_EQ(c->terms[1].body, other);
    EXPECT_EQ(c->terms[1].node, first_end);
    EXPECT_NEAR(c->terms[1].coefficient, -(1 - xi), 1e-14);
    EXPECT_EQ(c->terms[2].body, other);
    EXPECT_EQ(c->terms[2].node, second_end);
    EXPECT_NEAR(c->terms[2].coefficient, -xi, 1e-14);
  };

  const auto one_pass =
      ContactDetection(detection_settings(0.05, true, false)).detect(bodies, {}, {}, 0.1);
  EXPECT_EQ(pairs_of(one_pass), (std::set<Pair>{{0, 0, -2, 3}, {0, 1, -2, 2}}));
  // (0.3, 1.02) on the segment (0.5, 1) - (0, 1) at xi = 0.4; (0.6, 1.02) on (1, 1) -
  // (0.5, 1) at xi = 0.8
  check(find_candidate(one_pass, 0, 0, -1, 3), 0, 1, 3, 4, 0.4, 1);
  check(find_candidate(one_pass, 0, 1, -1, 2), 0, 1, 2, 3, 0.8, 1);

  const auto two_passes =
      ContactDetection(detection_settings(0.05, true, true)).detect(bodies, {}, {}, 0.1);
  EXPECT_EQ(pairs_of(two_passes),
            (std::set<Pair>{{0, 0, -2, 3}, {0, 1, -2, 2}, {1, 3, -1, 0}}));
  // (0.5, 1) under the segment (0.3, 1.02) - (0.6, 1.02) at xi = 2/3
  check(find_candidate(two_passes, 1, 3, -1, 0), 1, 0, 0, 1, 2.0 / 3, -1);

  // apart (gap 0.08 > alert): none, unless the pair is forced or approaches in time
  std::vector<BoundaryKinematics> apart = bodies;
  for (auto &x : apart[0].position)
    x[1] += 0.06;
  EXPECT_TRUE(ContactDetection(detection_settings(0.05, true, true))
                  .detect(apart, {}, {}, 0.1)
                  .empty());
  const auto forced = ContactDetection(detection_settings(0.05, true, false))
                          .detect(apart, {}, {}, 0.1, {{0, 0, -2}});
  EXPECT_EQ(pairs_of(forced), (std::set<Pair>{{0, 0, -2, 3}}));
  EXPECT_NEAR(forced[0].gap0, 0.08, 1e-14);
  // node 1 at gap 0.08 closing at 0.3 (relative): 0.05 + 2 x 0.1 x 0.3 = 0.11 > 0.08;
  // node 0's masters close at 0.6 x 0.1: 0.062 < 0.08
  apart[0].velocity[1] = Tensor<1, 2>({0.0, -0.2});
  apart[1].velocity[2] = Tensor<1, 2>({0.0, 0.1});
  apart[1].velocity[3] = Tensor<1, 2>({0.0, 0.1});
  EXPECT_EQ(pairs_of(ContactDetection(detection_settings(0.05, true, false))
                         .detect(apart, {}, {}, 0.1)),
            (std::set<Pair>{{0, 1, -2, 2}}));
}

// A node in the notch of the master polygon (the reflex vertex (0.5, 0.8) of body 1)
// must stay outside both segments' lines: it gets a candidate on each, the nearer one
// (segment 2, from (1, 1)) at xi = 0.274 / 0.29 and the other (segment 3) clamped at its
// start, each with its own normal and the distance to its line as gap.
TEST(ContactDetection, NodeAtAReflexVertexGetsBothSegments)
{
  const std::vector<Point<2>> notched = {
      Point<2>(0, 0), Point<2>(1, 0), Point<2>(1, 1), Point<2>(0.5, 0.8), Point<2>(0, 1)};
  const std::vector<Point<2>> node = {
      Point<2>(0.52, 0.83), Point<2>(0.7, 1.3), Point<2>(0.3, 1.3)};
  ASSERT_TRUE(BodyContact::is_reflex_vertex(notched, 3));
  const auto candidates = ContactDetection(detection_settings(0.05, true, false))
                              .detect({at_rest(node), at_rest(notched)}, {}, {}, 0.1);
  ASSERT_EQ(candidates.size(), 2u);
  const ContactCandidate *near = find_candidate(candidates, 0, 0, -1, 2);
  const ContactCandidate *far  = find_candidate(candidates, 0, 0, -1, 3);
  ASSERT_NE(near, nullptr);
  ASSERT_NE(far, nullptr);
  const double l = std::sqrt(0.29); // both segments' length
  // segment 2: (1, 1) -> (0.5, 0.8), outward normal (-0.2, 0.5) / l
  EXPECT_NEAR(near->contact.normal[0], -0.2 / l, 1e-15);
  EXPECT_NEAR(near->contact.normal[1], 0.5 / l, 1e-15);
  EXPECT_NEAR(near->gap0, 0.011 / l, 1e-15);
  EXPECT_NEAR(near->contact.xi, 0.274 / 0.29, 1e-14);
  EXPECT_EQ(near->terms[1].node, 2u);
  EXPECT_EQ(near->terms[2].node, 3u);
  EXPECT_NEAR(near->terms[2].coefficient, -0.274 / 0.29, 1e-14);
  // segment 3: (0.5, 0.8) -> (0, 1), outward normal (0.2, 0.5) / l, clamped at xi = 0
  EXPECT_NEAR(far->contact.normal[0], 0.2 / l, 1e-15);
  EXPECT_NEAR(far->contact.normal[1], 0.5 / l, 1e-15);
  EXPECT_NEAR(far->gap0, 0.019 / l, 1e-15);
  EXPECT_EQ(far->contact.xi, 0.0);
  EXPECT_EQ(far->terms[1].node, 3u);
  EXPECT_EQ(far->terms[1].coefficient, -1.0);
  EXPECT_EQ(far->terms[2].node, 4u);
}

// A node 0.2 d inside the other body's polygon (beyond the trusted 0.1 d: its closest
// segment may be on the far side) is no candidate, and too_deep reports its depth; a
// node 0.05 d inside is a candidate with gap -0.05.
TEST(ContactDetection, TooDeepNodeIsNoCandidateAndReportsItsDepth)
{
  const std::vector<Point<2>> square = {
      Point<2>(0, 0), Point<2>(1, 0), Point<2>(1, 1), Point<2>(0, 1)};
  const std::vector<Point<2>> pressed = {
      Point<2>(0.5, 0.8), Point<2>(0.8, 0.95), Point<2>(0.8, 1.5), Point<2>(0.2, 1.5)};
  const ContactDetection detection(detection_settings(0.05, true, false));
  double                 too_deep = -1;
  const auto             candidates =
      detection.detect({at_rest(pressed), at_rest(square)}, {}, {}, 0.1, {}, &too_deep);
  EXPECT_NEAR(too_deep, 0.2, 1e-15);
  ASSERT_EQ(candidates.size(), 1u);
  EXPECT_EQ(candidates[0].contact.node, 1u);
  EXPECT_EQ(candidates[0].contact.segment, 2u);
  EXPECT_NEAR(candidates[0].gap0, -0.05, 1e-15);
  // nothing too deep: 0
  std::vector<Point<2>> shallow = pressed;
  shallow[0][1]                 = 0.95;
  detection.detect({at_rest(shallow), at_rest(square)}, {}, {}, 0.1, {}, &too_deep);
  EXPECT_EQ(too_deep, 0.0);
}

// A forced pair (a node that penetrated another body by the end of the last attempt) is
// a candidate "whatever its gap" (ContactDetection::detect), also where the two bodies'
// boxes are further apart than the broad phase's reach (here the gap is 0.3 at the
// start of the repeated attempt); before, the forced set was consulted only for the
// pairs the broad phase returned, and such a pair was dropped silently.
TEST(ContactDetection, ForcedPairBeyondTheBroadPhaseIsACandidate)
{
  const std::vector<Point<2>> upper = {
      Point<2>(0.3, 1.3), Point<2>(0.6, 1.3), Point<2>(0.9, 1.8), Point<2>(0, 1.8)};
  const std::vector<Point<2>> lower = {
      Point<2>(0, 0), Point<2>(1, 0), Point<2>(1, 1), Point<2>(0.5, 1), Point<2>(0, 1)};
  const auto forced =
      ContactDetection(detection_settings(0.05, true, false))
          .detect({at_rest(upper), at_rest(lower)}, {}, {}, 0.1, {{0, 0, -2}});
  ASSERT_EQ(forced.size(), 1u);
  EXPECT_EQ(forced[0].contact.segment, 3u);
  EXPECT_NEAR(forced[0].gap0, 0.3, 1e-14);
}

// Points to curve between two sample points. Two Q2 disks of radius 1 (8 faces, nodes
// on the circles), their centres 2 - delta apart, turned so that the closest points
// (angle 0 of the left one, 180 degrees of the right one) sit a third of the way into a
// face: between the samples xi = 0.173 and 0.5 of 4 points per face. The disks overlap
// in a lens of depth delta = 0.01 whose ends lie beyond those samples (gap +0.006 there):
// without midpoint rows no row sees it. With them each disk gets one row at the middle
// of that interval (row 32 + 4 f + q of the 32 sample rows), gap -delta up to the Q2
// curves' departure from the circles (and its own position on the face), against the
// other's curve; none for a dip shallower than half the maximum penetration, unless the
// row is held (it carried force in the last step) and the dip is within that depth.
// Against a wall: a disk 0.005 into the plane y = -1 between the same samples.
TEST(ContactDetection, MidpointRowsCatchTheLensBetweenTwoSamplePoints)
{
  const double       delta = 0.01, pi = std::acos(-1.0);
  const unsigned int n_faces = 8, n_q = 4, n_samples = n_faces * n_q;
  // the dip row r (0: a quarter, 1: the middle, 2: three quarters) of the interval
  // from sample q of face f
  const auto dip_row = [&](const unsigned int f,
                           const unsigned int q,
                           const unsigned int r) {
    return n_samples + (f * n_q + q) * PointsToCurveDetection::dip_rows_per_interval + r;
  };
  const auto disk = [&](const Point<2> &centre, const double start) {
    return q2_circle_nodes(centre, start, n_faces);
  };
  const std::vector<unsigned int> vertices = q2_circle_vertices(n_faces);
  // the closest points at xi = 1/3 of face 0 (left) and of face 3 (right)
  const double          face_angle = 2 * pi / n_faces;
  std::vector<Point<2>> left       = disk(Point<2>(0, 0), -face_angle / 3),
                        right      = disk(Point<2>(2 - delta, 0),
                                     pi - face_angle / 3 - 3 * face_angle);
  const BoundaryCurve left_curve(2, left, vertices), right_curve(2, right, vertices);
  std::vector<BoundaryKinematics> bodies = {at_rest(left), at_rest(right)};
  bodies[0].curve                        = &left_curve;
  bodies[1].curve                        = &right_curve;

  const auto settings = [&](const bool midpoint_rows) {
    ContactDetection::Settings s     = detection_settings(0.05, true, true);
    s.discretisation.method          = ContactDiscretisation::Method::points_to_curve;
    s.discretisation.points_per_face = n_q;
    s.discretisation.midpoint_rows   = midpoint_rows;
    s.maximum_penetration            = 1e-4;
    return s;
  };
  const auto lowest_gap = [](const std::vector<ContactCandidate> &candidates) {
    double g = 1;
    for (const auto &c : candidates)
      g = std::min(g, c.gap0);
    return g;
  };
  const auto without = ContactDetection(settings(false)).detect(bodies, {}, {}, 0.1);
  ASSERT_FALSE(without.empty());
  EXPECT_GT(lowest_gap(without), 0.004);

  const auto with = ContactDetection(settings(true)).detect(bodies, {}, {}, 0.1);
  std::vector<const ContactCandidate *> midpoint;
  for (const auto &c : with)
    if (c.contact.node >= n_samples)
      midpoint.push_back(&c);
  ASSERT_EQ(midpoint.size(), 2u);
  EXPECT_EQ(with.size(), without.size() + 2);
  const double xi_mid = 0.5 * (0.5 + 0.5 * (1 - std::sqrt(3.0 / 7)));
  for (const ContactCandidate *c : midpoint)
    {
      const bool         on_left = c->contact.body == 0;
      const unsigned int f       = on_left ? 0 : 3;
      EXPECT_EQ(c->contact.node, dip_row(f, 1, 1));
      EXPECT_EQ(c->contact.other, on_left ? 1u : 0u);
      EXPECT_NEAR(c->gap0, -delta, 1.5e-3);
      // the row's point: sum_b N_b(xi_mid) x_b of the slave face
      const BoundaryCurve &curve    = on_left ? left_curve : right_curve;
      const Point<2>       expected = curve.point(f, xi_mid, on_left ? left : right);
      Point<2>             point;
      for (unsigned int k = 0; k < c->n_terms; ++k)
        if (c->terms[k].body == c->contact.body)
          point += c->terms[k].coefficient * (on_left ? left : right)[c->terms[k].node];
      EXPECT_LT(point.distance(expected), 1e-14);
    }
  EXPECT_NEAR(lowest_gap(with), -delta, 1.5e-3);

  // a dip (0.016 below the samples) shallower than half the maximum penetration (0.04):
  // no row, unless it is held
  const auto tolerant = [&]() {
    ContactDetection::Settings s = settings(true);
    s.maximum_penetration        = 0.04;
    return ContactDetection(s);
  }();
  EXPECT_EQ(tolerant.detect(bodies, {}, {}, 0.1).size(), without.size());
  const auto held =
      tolerant.detect(bodies, {}, {}, 0.1, {}, nullptr, {{0, dip_row(0, 1, 1), -2}});
  ASSERT_EQ(held.size(), without.size() + 1);
  EXPECT_NE(find_candidate(held, 0, dip_row(0, 1, 1), -1, 3), nullptr);
  EXPECT_EQ(find_candidate(held, 0, dip_row(0, 1, 1), -1, 3)->contact.other, 1u);

  // against the wall y = -1 (normal +y): the disk centred at (0, -0.005), turned so
  // that its lowest point is a third into face 5; the samples' gaps +0.003
  const double          into = 0.005;
  std::vector<Point<2>> low =
      disk(Point<2>(0, -into), -pi / 2 - face_angle / 3 - 5 * face_angle);
  const BoundaryCurve             low_curve(2, low, vertices);
  std::vector<BoundaryKinematics> one = {at_rest(low)};
  one[0].curve                        = &low_curve;
  const std::vector<RigidWall> floor  = {fixed_wall(0, 1, -1, 0)};
  const auto                   on_wall_without =
      ContactDetection(settings(false)).detect(one, floor, {0.0}, 0.1);
  const auto on_wall = ContactDetection(settings(true)).detect(one, floor, {0.0}, 0.1);
  EXPECT_GT(lowest_gap(on_wall_without), 0.002);
  ASSERT_EQ(on_wall.size(), on_wall_without.size() + 1);
  const ContactCandidate *row = find_candidate(on_wall, 0, dip_row(5, 1, 1), 0);
  ASSERT_NE(row, nullptr);
  // the middle of the interval, by the wall's exact gap of that point
  EXPECT_NEAR(row->gap0, low_curve.point(5, xi_mid, low)[1] + 1, 1e-14);
  EXPECT_NEAR(row->gap0, -into, 1.5e-3);

  // a narrow lens near one end of the interval (0.002 deep, at xi = 0.43 of both
  // faces, the interval [0.17, 0.5]): the samples at both ends are outside, and so is
  // the middle (+3.5e-3); the row goes at three quarters of the interval, inside
  const double          narrow = 0.002, xi_low = 0.43;
  std::vector<Point<2>> left_2  = disk(Point<2>(0, 0), -xi_low * face_angle),
                        right_2 = disk(Point<2>(2 - narrow, 0),
                                       pi - xi_low * face_angle - 3 * face_angle);
  const BoundaryCurve left_2_curve(2, left_2, vertices),
      right_2_curve(2, right_2, vertices);
  std::vector<BoundaryKinematics> pair = {at_rest(left_2), at_rest(right_2)};
  pair[0].curve                        = &left_2_curve;
  pair[1].curve                        = &right_2_curve;
  const auto narrow_without = ContactDetection(settings(false)).detect(pair, {}, {}, 0.1);
  const auto narrow_with    = ContactDetection(settings(true)).detect(pair, {}, {}, 0.1);
  EXPECT_GT(lowest_gap(narrow_without), 5e-4);
  const double xi_a = 0.5 * (1 - std::sqrt(3.0 / 7)), xi_b = 0.5;
  for (const unsigned int b : {0u, 1u})
    {
      // the slave's face and the master's
      const unsigned int      f = b == 0 ? 0 : 3, g = b == 0 ? 3 : 0;
      const ContactCandidate *c = find_candidate(narrow_with, b, dip_row(f, 1, 2), -1, g);
      ASSERT_NE(c, nullptr);
      EXPECT_EQ(find_candidate(narrow_with, b, dip_row(f, 1, 1), -1, g), nullptr);
      EXPECT_LT(c->gap0, -0.7 * narrow);
      const BoundaryCurve         &curve = b == 0 ? left_2_curve : right_2_curve;
      const std::vector<Point<2>> &x     = b == 0 ? left_2 : right_2;
      const Point<2> expected            = curve.point(f, xi_a + 0.75 * (xi_b - xi_a), x);
      Point<2>       point;
      for (unsigned int k = 0; k < c->n_terms; ++k)
        if (c->terms[k].body == b)
          point += c->terms[k].coefficient * x[c->terms[k].node];
      EXPECT_LT(point.distance(expected), 1e-14);
    }
  EXPECT_LT(lowest_gap(narrow_with), -0.7 * narrow);
}

// Two Q2 disks (radius 1, 8 faces) whose closest points are a quarter into a face of
// each, where the curve reaches 0.9995 from the centre but the nodes only 0.981: the
// curves overlap by 0.0039 while their nodes' boxes are 0.033 apart, more than twice
// the alert distance (0.01). The broad phase and the face search take the curves'
// boxes (BoundaryCurve::face_box, of the Bernstein control points), so points to curve
// finds the overlap from both sides; with the nodes' boxes (as until 2026-12-24) it did
// not find the pair: at N_p = 256 a lens 0.012 d deep at P/E = 0.5 had no row, 1.4e-3 of
// a disk's area.
TEST(ContactDetection, CurvedContactSearchesTheCurvesBoxesNotTheNodes)
{
  const double                    pi = std::acos(-1.0), delta = 0.005, alert = 0.01;
  const unsigned int              n_faces  = 8;
  const std::vector<unsigned int> vertices = q2_circle_vertices(n_faces);
  // the nodes at +-pi/16 around the closest points (a vertex and a face's middle)
  const std::vector<Point<2>> left  = q2_circle_nodes(Point<2>(0, 0), -pi / 16, n_faces),
                              right = q2_circle_nodes(
                                  Point<2>(2 - delta, 0), pi - pi / 16, n_faces);
  const BoundaryCurve left_curve(2, left, vertices), right_curve(2, right, vertices);
  std::vector<BoundaryKinematics> bodies = {at_rest(left), at_rest(right)};
  bodies[0].curve                        = &left_curve;
  bodies[1].curve                        = &right_curve;

  // the nodes' boxes are apart, the curves' boxes overlap, and hold the curves
  auto left_nodes  = dealii::BoundingBox<2>(left),
       right_nodes = dealii::BoundingBox<2>(right);
  left_nodes.extend(alert);
  right_nodes.extend(alert);
  ASSERT_EQ(left_nodes.get_neighbor_type(right_nodes),
            dealii::NeighborType::not_neighbors);
  const auto curve_box = [](const BoundaryCurve &curve, const std::vector<Point<2>> &x) {
    dealii::BoundingBox<2> box = curve.face_box(0, x);
    for (unsigned int f = 1; f < curve.n_faces(); ++f)
      box.merge_with(curve.face_box(f, x));
    return box;
  };
  const auto left_box  = curve_box(left_curve, left),
             right_box = curve_box(right_curve, right);
  EXPECT_NE(left_box.get_neighbor_type(right_box), dealii::NeighborType::not_neighbors);
  for (unsigned int f = 0; f < n_faces; ++f)
    for (unsigned int i = 0; i <= 100; ++i)
      {
        EXPECT_TRUE(left_curve.face_box(f, left).point_inside(
            left_curve.point(f, i / 100.0, left), 1e-12));
        EXPECT_TRUE(left_box.point_inside(left_curve.point(f, i / 100.0, left), 1e-12));
      }
  const double reach = left_curve.point(0, 0.25, left)[0];
  EXPECT_GT(reach, 0.999);
  // the middle control point of the face: 2 x_1 - (x_0 + x_2) / 2
  EXPECT_NEAR(left_box.get_boundary_points().second[0],
              2 * std::cos(pi / 16) - 0.5 * (std::cos(pi / 16) + std::cos(3 * pi / 16)),
              1e-14);
  // the middle control point's distance from the chord: twice the sagitta of the
  // 45 degree arc, 1 - cos(pi / 8)
  EXPECT_NEAR(left_curve.face_bulge(0, left), 2 * (1 - std::cos(pi / 8)), 1e-12);

  ContactDetection::Settings s     = detection_settings(alert, true, true);
  s.discretisation.method          = ContactDiscretisation::Method::points_to_curve;
  s.discretisation.points_per_face = 6;
  s.maximum_penetration            = 1e-4;
  const auto rows                  = ContactDetection(s).detect(bodies, {}, {}, 0);
  double     lowest[2]             = {1, 1};
  for (const auto &c : rows)
    lowest[c.contact.body] = std::min(lowest[c.contact.body], c.gap0);
  // the overlap: 1 - delta - 2 (1 - 0.99945), to the samples' distance from the
  // closest points
  for (const unsigned int b : {0u, 1u})
    {
      EXPECT_LT(lowest[b], -0.0035) << "body " << b;
      EXPECT_GT(lowest[b], -0.0040) << "body " << b;
    }

  // the left disk against a square of flat Q2 faces whose left side is x = 0.995: the
  // disk's face 0 reaches 0.0045 into it while all its nodes lie 0.014 or more outside
  // (beyond the alert distance); the face is searched by its curve's box, so the
  // disk's samples have rows there (the square's own samples have them either way)
  const double                    square_x = 0.995;
  const std::vector<Point<2>>     square   = {{square_x, -1},
                                              {square_x + 1, -1},
                                              {square_x + 2, -1},
                                              {square_x + 2, 0},
                                              {square_x + 2, 1},
                                              {square_x + 1, 1},
                                              {square_x, 1},
                                              {square_x, 0}};
  const BoundaryCurve             square_curve(2, square, {0, 2, 4, 6});
  std::vector<BoundaryKinematics> disk_and_square = {at_rest(left), at_rest(square)};
  disk_and_square[0].curve                        = &left_curve;
  disk_and_square[1].curve                        = &square_curve;
  for (const unsigned int a : left_curve.face(0))
    ASSERT_LT(left[a][0], square_x - 1.4 * alert);
  double lowest_on_disk = 1;
  for (const auto &c : ContactDetection(s).detect(disk_and_square, {}, {}, 0))
    if (c.contact.body == 0)
      lowest_on_disk = std::min(lowest_on_disk, c.gap0);
  EXPECT_LT(lowest_on_disk, -0.0040);
  EXPECT_GT(lowest_on_disk, -0.0046);
}

// ========================================================================= warm start

// The key of a contact: a wall contact by (body, node, wall) whatever its segment
// fields, a segment contact by (body, node, other, segment); a node's wall and segment
// contacts differ even with wall 0 / other 0 / segment 0. merge_by_key replaces a
// candidate of the same key in place and appends the new ones in their order.
TEST(ContactKey, MergeReplacesTheSameKeyAndAppendsNewOnes)
{
  const auto make = [](unsigned int node, int wall, unsigned int other, unsigned int s) {
    ContactCandidate c;
    c.contact.body    = 1;
    c.contact.node    = node;
    c.contact.wall    = wall;
    c.contact.other   = other;
    c.contact.segment = s;
    return c;
  };
  const ContactCandidate on_wall = make(3, 0, 0, 0), on_segment = make(3, -1, 0, 0);
  EXPECT_NE(contact_key(on_wall.contact), contact_key(on_segment.contact));
  EXPECT_EQ(contact_key(on_wall.contact), contact_key(make(3, 0, 7, 5).contact));
  EXPECT_NE(contact_key(on_segment.contact), contact_key(make(3, -1, 0, 1).contact));
  EXPECT_NE(contact_key(on_segment.contact), contact_key(make(3, -1, 2, 0).contact));
  EXPECT_EQ(node_antagonist(on_wall.contact), NodeAntagonist(1, 3, 0));
  EXPECT_EQ(node_antagonist(make(3, -1, 2, 4).contact), NodeAntagonist(1, 3, -3));

  std::vector<ContactCandidate> into = {on_wall, on_segment};
  into[0].gap0                       = 1;
  into[1].gap0                       = 2;
  std::vector<ContactCandidate> from = {
      make(3, 0, 0, 0), make(3, -1, 0, 1), make(4, 0, 0, 0), make(3, -1, 0, 0)};
  for (unsigned int k = 0; k < from.size(); ++k)
    from[k].gap0 = 10 + k;
  merge_by_key(into, from);
  ASSERT_EQ(into.size(), 4u);
  EXPECT_EQ(into[0].gap0, 10); // replaced in place
  EXPECT_EQ(into[1].gap0, 13);
  EXPECT_EQ(into[2].gap0, 11); // appended in from's order
  EXPECT_EQ(into[3].gap0, 12);
  EXPECT_EQ(into[2].contact.segment, 1u);
  EXPECT_EQ(into[3].contact.node, 4u);
  merge_by_key(into, {});
  EXPECT_EQ(into.size(), 4u);
}

// A repeated step's row blended with the attempt's (blended_row): for any nodal
// velocities the blend's normal and tangential values are (1 - w) times the first row's
// plus w times the second's, for rows of one node against one segment whose
// xi and normal differ (the master turned by 3 degrees between the two states); the
// blend of a row with itself is that row; w = 1 gives the second row itself.
TEST(ContactKey, BlendedRowIsTheWeightedSumOfTheTwoLinearisations)
{
  const auto row = [](const double xi, const double angle, const double gap0) {
    const Tensor<1, 2> normal({std::cos(angle), std::sin(angle)});
    ContactCandidate   c = ContactCandidate::against_body(1, 3, 2, 5, xi, normal, 0);
    c.gap0               = gap0;
    c.n_terms            = 3;
    c.terms[0]           = {1, 3, 1.0, {}};
    c.terms[1]           = {2, 5, -(1 - xi), {}};
    c.terms[2]           = {2, 6, -xi, {}};
    return c;
  };
  const ContactCandidate a = row(0.49, -2.55, -1e-3), b = row(0.62, -2.60, 4e-4);
  const auto             velocity = [](const ContactTerm &t) {
    return Tensor<1, 2>(
        {std::sin(1.0 + t.body + 0.7 * t.node), std::cos(2.0 * t.body - 0.3 * t.node)});
  };
  for (const double w : {0.5, 0.3})
    {
      const ContactCandidate blend = blended_row(a, b, w);
      const auto [an, at]          = a.normal_and_tangent(velocity);
      const auto [bn, bt]          = b.normal_and_tangent(velocity);
      const auto [n, t]            = blend.normal_and_tangent(velocity);
      EXPECT_NEAR(n, (1 - w) * an + w * bn, 1e-15);
      EXPECT_NEAR(t, (1 - w) * at + w * bt, 1e-15);
      EXPECT_NEAR(blend.gap0, (1 - w) * a.gap0 + w * b.gap0, 1e-18);
      EXPECT_EQ(blend.n_terms, 3u);
      EXPECT_NEAR(blend.contact.normal.norm(), 1, 1e-15);
      EXPECT_EQ(contact_key(blend.contact), contact_key(b.contact));
    }
  const auto [an, at] = a.normal_and_tangent(velocity);
  const auto [n, t]   = blended_row(a, a, 0.5).normal_and_tangent(velocity);
  EXPECT_NEAR(n, an, 1e-15);
  EXPECT_NEAR(t, at, 1e-15);
  const ContactCandidate same = blended_row(a, b, 1);
  EXPECT_EQ(same.gap0, b.gap0);
  EXPECT_FALSE(same.pointwise_normals);
  EXPECT_EQ(same.contact.xi, b.contact.xi);
}

// ======================================================================= rigid motion

// Procrustes: the rigid image (rotation by 0.4 about (0.3, -0.2), translation (0.05,
// 0.1)) of a deformed state is fitted exactly; a pure shear of amplitude delta on top of
// a rigid motion of the undeformed disk (orthogonal to the rotations by the disk's
// symmetry) leaves the angle and gives the deviation delta x radius.
TEST(RigidMotion, BestFitRecoversTheRotationAndTheDeformation)
{
  const Disk           disk;
  const double         a = 0.4;
  const Point<2>       p(0.3, -0.2);
  const Tensor<1, 2>   t({0.05, 0.1});
  const Vector<double> reference = disk.interpolate(deformation);
  const Vector<double> u         = disk.interpolate(rigid_image(a, p, t, deformation));
  const auto           fit       = disk.rigid->best_fit(u, reference);
  EXPECT_NEAR(fit.cos, std::cos(a), 1e-12);
  EXPECT_NEAR(fit.sin, std::sin(a), 1e-12);
  EXPECT_LT(fit.deviation, 1e-12);
  // the other way round: the inverse rotation
  const auto back = disk.rigid->best_fit(reference, u);
  EXPECT_NEAR(back.sin, -std::sin(a), 1e-12);

  const double delta = 1e-3;
  const auto   none  = [](const Point<2> &) {
    return Tensor<1, 2>();
  };
  const Vector<double> sheared  = disk.interpolate([&](const Point<2> &X) {
    return rigid_image(a, p, t, none)(X) + delta * rotate(a, Tensor<1, 2>({X[0], -X[1]}));
  });
  const auto           deformed = disk.rigid->best_fit(sheared, Vector<double>(disk.n));
  EXPECT_NEAR(deformed.cos, std::cos(a), 1e-12);
  EXPECT_NEAR(deformed.sin, std::sin(a), 1e-12);
  EXPECT_NEAR(deformed.deviation, delta * 0.5, 1e-12);
}

// The rigid rotation field at a displaced state is e_z x (x - c), c the lumped-mass
// centre of x = X + u (checked DoF by DoF against the support points), carries no
// momentum and is orthogonal to x - c; the virial is -f . (x - c).
TEST(RigidMotion, RotationFieldAndVirial)
{
  const Disk           disk;
  const Vector<double> u = disk.interpolate(
      rigid_image(0.7, Point<2>(0.1, 0.2), Tensor<1, 2>({-0.3, 0.2}), deformation));
  Vector<double> f(disk.n), r;
  for (unsigned int i = 0; i < disk.n; ++i)
    f(i) = std::sin(1.0 + i);
  const double virial = disk.rigid->rotation(u, f, r);
  ASSERT_EQ(r.size(), disk.n);

  double c[2] = {0, 0}, m[2] = {0, 0};
  for (unsigned int i = 0; i < disk.n; ++i)
    {
      c[disk.component[i]] +=
          disk.lumped(i) * (disk.support[i][disk.component[i]] + u(i));
      m[disk.component[i]] += disk.lumped(i);
    }
  c[0] /= m[0];
  c[1] /= m[1];
  double expected_virial = 0, momentum[2] = {0, 0}, radial = 0;
  for (unsigned int i = 0; i < disk.n; ++i)
    {
      const unsigned int d = disk.component[i], j = disk.partner[i];
      const double       arm       = disk.support[i][d] + u(i) - c[d];
      const double       other_arm = disk.support[j][1 - d] + u(j) - c[1 - d];
      EXPECT_NEAR(r(i), d == 0 ? -other_arm : other_arm, 1e-14);
      expected_virial -= f(i) * arm;
      momentum[d] += disk.lumped(i) * r(i);
      radial += disk.lumped(i) * r(i) * arm;
    }
  EXPECT_NEAR(virial, expected_virial, 1e-13);
  EXPECT_NEAR(momentum[0], 0, 1e-15);
  EXPECT_NEAR(momentum[1], 0, 1e-15);
  EXPECT_NEAR(radial, 0, 1e-15);
}

// Q turns every node's DoF pair by the same rotation: Q(cos, -sin) Q(cos, sin) = I, a
// field of unit x vectors becomes one of (cos, sin), and every pair keeps its length.
TEST(RigidMotion, TurnPairsRotatesEveryNode)
{
  const Disk      disk;
  std::mt19937    generator(2);
  Eigen::MatrixXd y = random_matrix(generator, disk.n, 3), turned = y;
  const double    a = 2.1;
  disk.rigid->turn_pairs(turned, std::cos(a), std::sin(a));
  for (unsigned int i = 0; i < disk.n; ++i)
    if (disk.component[i] == 0)
      for (long j = 0; j < 3; ++j)
        {
          const unsigned int k = disk.partner[i];
          EXPECT_NEAR(std::hypot(turned(i, j), turned(k, j)),
                      std::hypot(y(i, j), y(k, j)),
                      1e-15);
          EXPECT_NEAR(turned(i, j), std::cos(a) * y(i, j) - std::sin(a) * y(k, j), 1e-15);
        }
  EXPECT_GT((turned - y).norm(), 1.0);
  disk.rigid->turn_pairs(turned, std::cos(a), -std::sin(a));
  EXPECT_LT((turned - y).norm(), 1e-14 * y.norm());

  Eigen::MatrixXd unit_x = Eigen::MatrixXd::Zero(disk.n, 1);
  for (unsigned int i = 0; i < disk.n; ++i)
    unit_x(i, 0) = disk.component[i] == 0 ? 1.0 : 0.0;
  disk.rigid->turn_pairs(unit_x, std::cos(a), std::sin(a));
  for (unsigned int i = 0; i < disk.n; ++i)
    EXPECT_EQ(unit_x(i, 0), disk.component[i] == 0 ? std::cos(a) : std::sin(a));
}

// ====================================================================== tangent reuse

// The kept factorisation serves the first iterate only if one was recorded, at the same
// h, and the state is the recorded one up to a rigid motion (then with that motion's
// rotation) and a deviation at most the tolerance: a shear of deviation 2x the
// tolerance is refused, one of 0.5x kept.
TEST(TangentReuse, KeepsOnlyTheSameStepAndShapeUpToARigidMotion)
{
  const Disk           disk;
  TangentReuse         reuse(disk.body);
  const Vector<double> cells; // displacement formulation: no cell fields
  const double         h = 0.1, tolerance = 1e-3;
  const Vector<double> u0 = disk.interpolate(deformation);
  RigidMotion::Fit     fit;
  EXPECT_FALSE(reuse.may_keep(h, u0, cells, *disk.rigid, tolerance, 1, fit));
  reuse.record(h, u0, cells);
  ASSERT_TRUE(reuse.may_keep(h, u0, cells, *disk.rigid, tolerance, 1, fit));
  EXPECT_NEAR(fit.cos, 1, 1e-15);
  EXPECT_NEAR(fit.sin, 0, 1e-15);
  EXPECT_FALSE(reuse.may_keep(0.5 * h, u0, cells, *disk.rigid, tolerance, 1, fit));

  const double         a      = -0.9;
  const Vector<double> rolled = disk.interpolate(
      rigid_image(a, Point<2>(0.4, 0), Tensor<1, 2>({0.2, 0}), deformation));
  ASSERT_TRUE(reuse.may_keep(h, rolled, cells, *disk.rigid, tolerance, 1, fit));
  EXPECT_NEAR(fit.cos, std::cos(a), 1e-12);
  EXPECT_NEAR(fit.sin, std::sin(a), 1e-12);

  // a shear about the centre of deviation ~ amplitude x radius on top of the rolled state
  for (const double factor : {2.0, 0.5})
    {
      const double   amplitude = factor * tolerance / 0.5;
      Vector<double> sheared   = rolled;
      sheared += disk.interpolate([&](const Point<2> &X) {
        return amplitude * Tensor<1, 2>({X[0], -X[1]});
      });
      EXPECT_EQ(reuse.may_keep(h, sheared, cells, *disk.rigid, tolerance, 1, fit),
                factor < 1)
          << "shear of " << factor << " x the tolerance, deviation " << fit.deviation;
    }
  reuse.invalidate();
  EXPECT_FALSE(reuse.may_keep(h, u0, cells, *disk.rigid, tolerance, 1, fit));
}

// Three-field: the cell fields are, per cell, n_p coefficients of J~ - 1 then n_p of p
// in an orthonormal basis; a change of one p coefficient by Delta is an RMS change of p
// of Delta / sqrt(cell area) over the cell, refused above the pressure tolerance and
// kept below; a change of J~ alone is the displacement test's business.
TEST(TangentReuse, ThreeFieldRefusesAPressureChangeAboveTheTolerance)
{
  const Disk         disk(Formulation::three_field);
  const auto         n_cells = disk.body.triangulation().n_active_cells();
  const unsigned int n_p     = 3; // P1 in 2D for Q2
  ASSERT_EQ(disk.body.cell_fields().size(), 2 * n_p * n_cells);
  std::vector<double> area;
  for (const auto &cell : disk.body.dof_handler().active_cell_iterators())
    area.push_back(cell->measure());

  TangentReuse         reuse(disk.body);
  const double         h = 0.1, pressure_tolerance = 1e-3;
  const Vector<double> u(disk.n);
  Vector<double>       cells(disk.body.cell_fields().size());
  for (unsigned int k = 0; k < cells.size(); ++k)
    cells(k) = 1e-2 * std::cos(k);
  reuse.record(h, u, cells);
  RigidMotion::Fit fit;
  EXPECT_TRUE(reuse.may_keep(h, u, cells, *disk.rigid, 1e-6, pressure_tolerance, fit));

  const unsigned int cell = 7;
  for (const unsigned int a : {0u, 2u})
    for (const double factor : {1.1, 0.9})
      {
        Vector<double> changed = cells;
        changed((2 * cell + 1) * n_p + a) +=
            factor * pressure_tolerance * std::sqrt(area[cell]);
        EXPECT_EQ(
            reuse.may_keep(h, u, changed, *disk.rigid, 1e-6, pressure_tolerance, fit),
            factor < 1)
            << "p coefficient " << a << " changed by " << factor << " x the tolerance";
      }
  Vector<double> dilated = cells;
  for (unsigned int a = 0; a < n_p; ++a)
    dilated(2 * cell * n_p + a) += 1.0;
  EXPECT_TRUE(reuse.may_keep(h, u, dilated, *disk.rigid, 1e-6, pressure_tolerance, fit));
}

// ============================================================ body iteration matrix

// A = M + c K at u = 0 (symmetric positive definite): its sparse LDL^T solve equals a
// dense Cholesky solve of the same matrix.
TEST(BodyIterationMatrix, SolveEqualsADenseSolve)
{
  const Disk          disk;
  const double        c = 0.01;
  BodyIterationMatrix A(disk.body.sparsity_pattern(), disk.M, *disk.rigid);
  A.assemble(disk.K, c, 1.0);
  unsigned int shifts = 0;
  ASSERT_TRUE(A.factorise(0, shifts));
  EXPECT_EQ(shifts, 0u);
  EXPECT_FALSE(A.rotated());
  std::mt19937          generator(1);
  const Eigen::MatrixXd b        = random_matrix(generator, disk.n, 3);
  const Eigen::MatrixXd A_dense  = dense(disk.M) + c * dense(disk.K);
  const Eigen::MatrixXd expected = A_dense.llt().solve(b);
  EXPECT_LT(relative_difference(A.solve(b), expected), 1e-10);
  EXPECT_LT(relative_difference(A.solve_unturned(b), expected), 1e-10);
}

// Without the measures (the energy and force scale that only the static solver reads),
// a body's assembly gives the same residual, internal force and tangent to the bit, for
// both formulations, and a status without them.
TEST(DeformableBody, AssemblyWithoutMeasuresIsTheSameToTheBit)
{
  for (const Formulation formulation :
       {Formulation::displacement, Formulation::three_field})
    {
      Disk                 disk(formulation);
      const Vector<double> u = disk.interpolate([](const Point<2> &x) {
        return Tensor<1, 2>({0.05 * x[0] * x[1] - 0.02 * x[1], 0.03 * x[0] * x[0]});
      });
      SparseMatrix<double> K_with(disk.body.sparsity_pattern()),
          K_without(disk.body.sparsity_pattern());
      Vector<double> rhs_with(disk.n), rhs_without(disk.n), f_with(disk.n),
          f_without(disk.n);
      const auto          &constraints = disk.body.hanging_node_constraints();
      const AssemblyStatus with        = disk.body.assemble_serial(
          u, DeadLoad<2>(), 0.0, constraints, &K_with, &rhs_with, &f_with, true);
      const AssemblyStatus without = disk.body.assemble_serial(u,
                                                               DeadLoad<2>(),
                                                               0.0,
                                                               constraints,
                                                               &K_without,
                                                               &rhs_without,
                                                               &f_without,
                                                               false);
      ASSERT_TRUE(with.admissible);
      ASSERT_TRUE(without.admissible);
      EXPECT_GT(with.energy, 0.0);
      EXPECT_GT(with.force_scale, 0.0);
      EXPECT_EQ(without.energy, 0.0);
      EXPECT_EQ(without.force_scale, 0.0);
      EXPECT_EQ(without.min_J, with.min_J);
      EXPECT_EQ(without.max_J, with.max_J);
      for (unsigned int i = 0; i < disk.n; ++i)
        {
          ASSERT_EQ(rhs_without(i), rhs_with(i)) << "rhs " << i;
          ASSERT_EQ(f_without(i), f_with(i)) << "f_int " << i;
        }
      for (unsigned int row = 0; row < disk.n; ++row)
        for (auto a = K_with.begin(row), b = K_without.begin(row); a != K_with.end(row);
             ++a, ++b)
          ASSERT_EQ(a->value(), b->value()) << "K(" << row << ", " << a->column() << ")";
    }
}

// The mass matrix on the body's pattern is half zeros (the pattern couples both
// components of every pair of nodes, the mass only equal ones). Its nonzero entries on
// a pattern of their own give the same products and, as the mass of the iteration
// matrix (also shifted by it), the same solves, to the bit.
TEST(BodyIterationMatrix, NonzeroMassEntriesGiveTheSameBits)
{
  const Disk           disk;
  SparsityPattern      pattern;
  SparseMatrix<double> compact;
  copy_nonzero_entries(disk.M, pattern, compact);
  EXPECT_LT(compact.n_nonzero_elements(), 0.6 * disk.M.n_nonzero_elements());
  std::mt19937                           generator(11);
  std::uniform_real_distribution<double> uniform(-1, 1);
  Vector<double> v(disk.n), full_product(disk.n), compact_product(disk.n);
  for (auto &value : v)
    value = uniform(generator);
  disk.M.vmult(full_product, v);
  compact.vmult(compact_product, v);
  for (unsigned int i = 0; i < disk.n; ++i)
    ASSERT_EQ(full_product(i), compact_product(i)) << "row " << i;

  const double          c = 0.01;
  const Eigen::MatrixXd b = random_matrix(generator, disk.n, 2);
  for (const double mass_coefficient : {1.0, -0.5})
    {
      BodyIterationMatrix A_full(disk.body.sparsity_pattern(), disk.M, *disk.rigid);
      BodyIterationMatrix A_compact(disk.body.sparsity_pattern(), compact, *disk.rigid);
      A_full.assemble(disk.K, c, mass_coefficient);
      A_compact.assemble(disk.K, c, mass_coefficient);
      unsigned int shifts_full = 0, shifts_compact = 0;
      ASSERT_TRUE(A_full.factorise(10, shifts_full));
      ASSERT_TRUE(A_compact.factorise(10, shifts_compact));
      EXPECT_EQ(shifts_full, mass_coefficient < 0 ? 1u : 0u);
      EXPECT_EQ(shifts_compact, shifts_full);
      const Eigen::MatrixXd x_full = A_full.solve(b), x_compact = A_compact.solve(b);
      EXPECT_EQ((x_full - x_compact).cwiseAbs().maxCoeff(), 0.0)
          << "mass coefficient " << mass_coefficient;
    }
}

// The rotation term a g g^T, g = M r / (r^T M r), is applied by Sherman-Morrison on the
// factor of A: the solve equals a dense solve of A + a g g^T, and the term stiffens
// exactly the rotation (r^T (A + a g g^T) r = r^T A r + a).
TEST(BodyIterationMatrix, RotationTermIsShermanMorrison)
{
  const Disk     disk;
  const double   c = 0.01, a = 0.7;
  Vector<double> r;
  disk.rigid->rotation(Vector<double>(disk.n), Vector<double>(disk.n), r);
  BodyIterationMatrix A(disk.body.sparsity_pattern(), disk.M, *disk.rigid);
  A.assemble(disk.K, c, 1.0);
  A.set_rotation_term(r, a);
  unsigned int shifts = 0;
  ASSERT_TRUE(A.factorise(0, shifts));
  const Eigen::VectorXd Mr = dense(disk.M) * to_eigen(r);
  const Eigen::VectorXd g  = Mr / to_eigen(r).dot(Mr);
  const Eigen::MatrixXd A_dense =
      dense(disk.M) + c * dense(disk.K) + a * g * g.transpose();
  std::mt19937          generator(4);
  const Eigen::MatrixXd b = random_matrix(generator, disk.n, 2);
  EXPECT_LT(relative_difference(A.solve(b), A_dense.llt().solve(b)), 1e-10);
  // a rigid rotation of the undeformed body is resisted by the mass and the term only
  const Eigen::VectorXd x = A.solve(A_dense * to_eigen(r));
  EXPECT_LT(relative_difference(x, to_eigen(r)), 1e-10);
  EXPECT_NEAR(to_eigen(r).dot(A_dense * to_eigen(r)) - to_eigen(r).dot(Mr), a, 1e-12);
}

// In the frame of a kept factorisation, A = Q A_f Q^T: solve(b) = Q A_f^-1 Q^T b (with
// Q built from turn_pairs as a dense orthogonal matrix), the rotation term included;
// a new factorisation resets the frame.
TEST(BodyIterationMatrix, FrameTurnsTheSolve)
{
  const Disk     disk;
  const double   c = 0.02, a = 0.3, angle = 0.8;
  Vector<double> r;
  disk.rigid->rotation(Vector<double>(disk.n), Vector<double>(disk.n), r);
  const Eigen::MatrixXd Q =
      turn_matrix(*disk.rigid, disk.n, std::cos(angle), std::sin(angle));
  EXPECT_LT((Q.transpose() * Q - Eigen::MatrixXd::Identity(disk.n, disk.n)).norm(),
            1e-14);
  std::mt19937          generator(5);
  const Eigen::MatrixXd b = random_matrix(generator, disk.n, 2);
  for (const double rotation_term : {0.0, a})
    {
      BodyIterationMatrix A(disk.body.sparsity_pattern(), disk.M, *disk.rigid);
      A.assemble(disk.K, c, 1.0);
      A.set_rotation_term(r, rotation_term);
      unsigned int shifts = 0;
      ASSERT_TRUE(A.factorise(0, shifts));
      const Eigen::VectorXd Mr = dense(disk.M) * to_eigen(r);
      const Eigen::VectorXd g  = Mr / to_eigen(r).dot(Mr);
      const Eigen::MatrixXd A_f =
          dense(disk.M) + c * dense(disk.K) + rotation_term * g * g.transpose();
      A.set_frame(std::cos(angle), std::sin(angle));
      EXPECT_TRUE(A.rotated());
      const Eigen::MatrixXd expected = Q * A_f.llt().solve(Q.transpose() * b);
      EXPECT_LT(relative_difference(A.solve(b), expected), 1e-10);
      EXPECT_LT(relative_difference(A.solve_unturned(b), A_f.llt().solve(b)), 1e-10);
      Eigen::MatrixXd y = b;
      A.turn_to_current_frame(y);
      EXPECT_LT(relative_difference(y, Q * b), 1e-15);
      ASSERT_TRUE(A.factorise(0, shifts));
      EXPECT_FALSE(A.rotated());
    }
}

// An indefinite A = c K + m M (m < 0: the rigid modes have negative energy) is shifted by
// s M, s = 1, 4, 16, ...: m = -1/2 needs s = 1 (one shifted factorisation), m = -2
// needs s = 4 (two); the solve is then that of c K + (m + s) M. A bound below the
// needed shift fails, and factorisation_id() counts the successful factorisations only.
TEST(BodyIterationMatrix, IndefiniteMatrixIsShiftedByTheMass)
{
  const Disk            disk;
  const double          c = 0.01;
  std::mt19937          generator(6);
  const Eigen::MatrixXd b = random_matrix(generator, disk.n, 1);
  BodyIterationMatrix   A(disk.body.sparsity_pattern(), disk.M, *disk.rigid);
  EXPECT_EQ(A.factorisation_id(), 0u);
  unsigned int shifts = 0;

  A.assemble(disk.K, c, -0.5);
  ASSERT_TRUE(A.factorise(10, shifts));
  EXPECT_EQ(shifts, 1u);
  EXPECT_EQ(A.factorisation_id(), 1u);
  EXPECT_LT(relative_difference(A.solve(b),
                                (c * dense(disk.K) + 0.5 * dense(disk.M)).llt().solve(b)),
            1e-10);

  shifts = 0;
  A.assemble(disk.K, c, -2);
  ASSERT_TRUE(A.factorise(100, shifts));
  EXPECT_EQ(shifts, 2u);
  EXPECT_EQ(A.factorisation_id(), 2u);
  EXPECT_LT(relative_difference(A.solve(b),
                                (c * dense(disk.K) + 2.0 * dense(disk.M)).llt().solve(b)),
            1e-10);

  // no shift allowed, or not enough: false, the id unchanged
  shifts = 0;
  A.assemble(disk.K, c, -0.5);
  EXPECT_FALSE(A.factorise(0, shifts));
  EXPECT_EQ(shifts, 0u);
  A.assemble(disk.K, c, -2);
  EXPECT_FALSE(A.factorise(2, shifts));
  EXPECT_EQ(shifts, 1u); // s = 1 was tried
  EXPECT_EQ(A.factorisation_id(), 2u);
  A.assemble(disk.K, c, 1);
  EXPECT_TRUE(A.factorise(0, shifts));
  EXPECT_EQ(A.factorisation_id(), 3u);
}

// =================================================================== compliance cache

// The columns are A^-1 e for both DoFs of each contact node, in the order of the nodes.
// Within one factorisation they are computed once: a second call with more nodes
// returns the first nodes' columns bit-identical (even with constraints that would now
// change them, which only the new nodes' columns feel); a new factorisation computes
// them again.
TEST(ComplianceCache, ColumnsAreTheSolvesOfTheContactNodesUnitVectors)
{
  const Disk                disk;
  const auto                boundary = disk.body.boundary_nodes();
  BodyIterationMatrix       A(disk.body.sparsity_pattern(), disk.M, *disk.rigid);
  AffineConstraints<double> none;
  none.close();
  A.assemble(disk.K, 0.01, 1.0);
  unsigned int shifts = 0;
  ASSERT_TRUE(A.factorise(0, shifts));

  const auto unit_solves = [&](const std::vector<unsigned int> &nodes) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(disk.n, 2 * nodes.size());
    for (unsigned int k = 0; k < nodes.size(); ++k)
      for (unsigned int d = 0; d < 2; ++d)
        e(boundary[nodes[k]].dofs[d], 2 * k + d) = 1;
    return Eigen::MatrixXd(A.solve(e));
  };

  ComplianceCache                 cache;
  const std::vector<unsigned int> first = {0, 3, 5};
  Eigen::MatrixXd                 columns(disk.n, 2 * first.size());
  cache.compute(A, boundary, none, first, columns);
  EXPECT_LT(relative_difference(columns, unit_solves(first)), 1e-14);

  // an interior DoF j tied to another, k: x_j = 0.5 x_k after distribute()
  std::set<unsigned int> boundary_dofs;
  for (const auto &node : boundary)
    boundary_dofs.insert({static_cast<unsigned int>(node.dofs[0]),
                          static_cast<unsigned int>(node.dofs[1])});
  unsigned int j = 0;
  while (boundary_dofs.count(j) > 0)
    ++j;
  const unsigned int        k = j + 1;
  AffineConstraints<double> tie;
  tie.add_line(j);
  tie.add_entry(j, k, 0.5);
  tie.close();

  const std::vector<unsigned int> more = {7, 3, 0, 9};
  Eigen::MatrixXd                 again(disk.n, 2 * more.size());
  cache.compute(A, boundary, tie, more, again);
  EXPECT_EQ(Eigen::MatrixXd(again.middleCols(2, 2)),
            Eigen::MatrixXd(columns.middleCols(2, 2)));
  EXPECT_EQ(Eigen::MatrixXd(again.middleCols(4, 2)),
            Eigen::MatrixXd(columns.middleCols(0, 2)));
  EXPECT_NE(again(j, 2), 0.5 * again(k, 2)); // cached: not distributed with the tie
  const Eigen::MatrixXd fresh = unit_solves(more);
  for (const long col : {0L, 1L, 6L, 7L})
    {
      EXPECT_EQ(again(j, col), 0.5 * again(k, col));
      Eigen::VectorXd expected = fresh.col(col);
      expected(j)              = 0.5 * expected(k);
      EXPECT_LT(relative_difference(again.col(col), expected), 1e-14);
    }

  // a new factorisation (another matrix): the columns are computed again
  const Eigen::MatrixXd old = columns;
  A.assemble(disk.K, 0.05, 1.0);
  ASSERT_TRUE(A.factorise(0, shifts));
  cache.compute(A, boundary, none, first, columns);
  EXPECT_LT(relative_difference(columns, unit_solves(first)), 1e-14);
  EXPECT_GT(relative_difference(columns, old), 1e-3);
}

// In the frame of a kept factorisation the columns are Q A_f^-1 Q^T e, from the columns
// cached in the frame of the factorisation.
TEST(ComplianceCache, TurnedColumnsAreTheTurnedSolves)
{
  const Disk                disk;
  const auto                boundary = disk.body.boundary_nodes();
  BodyIterationMatrix       A(disk.body.sparsity_pattern(), disk.M, *disk.rigid);
  AffineConstraints<double> none;
  none.close();
  A.assemble(disk.K, 0.01, 1.0);
  unsigned int shifts = 0;
  ASSERT_TRUE(A.factorise(0, shifts));
  ComplianceCache                 cache;
  const std::vector<unsigned int> nodes = {1, 4, 11};
  Eigen::MatrixXd                 columns(disk.n, 2 * nodes.size());
  cache.compute(A, boundary, none, nodes, columns); // in the frame of the factorisation

  const double angle = -1.3;
  A.set_frame(std::cos(angle), std::sin(angle));
  cache.compute(A, boundary, none, nodes, columns);
  const Eigen::MatrixXd Q =
      turn_matrix(*disk.rigid, disk.n, std::cos(angle), std::sin(angle));
  const Eigen::MatrixXd A_f = dense(disk.M) + 0.01 * dense(disk.K);
  Eigen::MatrixXd       e   = Eigen::MatrixXd::Zero(disk.n, 2 * nodes.size());
  for (unsigned int k = 0; k < nodes.size(); ++k)
    for (unsigned int d = 0; d < 2; ++d)
      e(boundary[nodes[k]].dofs[d], 2 * k + d) = 1;
  EXPECT_LT(relative_difference(columns, Q * A_f.llt().solve(Q.transpose() * e)), 1e-10);
  EXPECT_LT(relative_difference(columns, A.solve(e)), 1e-14);
}

// ================================================================ contact condensation

// Two disks, a pressure wall and a velocity wall, five hand-made contacts (two on the
// pressure wall, one on the velocity wall, two node-to-segment between the disks that
// share nodes): W is H A^-1 H^T with H built explicitly (rows n^T and t^T times the
// coefficient-weighted node DoFs) and A^-1 dense, no block between contacts that share
// no body, plus the pressure wall as one rank-one term of coefficient 1/m; q = H (v +
// dv_free) + gap0 / (theta h) less the walls' free velocities on the normal rows;
// distribute() gives H^T r, the walls' velocities free - r_n / m.
TEST(ContactCondensation, ProblemIsTheDenseCondensedSystem)
{
  const Disk  disk0, disk1(Formulation::displacement, Point<2>(1.1, 0));
  const Disk *disks[2]  = {&disk0, &disk1};
  const auto  boundary0 = disk0.body.boundary_nodes(),
             boundary1  = disk1.body.boundary_nodes();
  const std::vector<DeformableBody<2>::BoundaryNode> *boundaries[2] = {&boundary0,
                                                                       &boundary1};
  ASSERT_EQ(boundary0.size(), 16u); // the nodes below are boundary nodes
  const double c[2] = {0.01, 0.03}, h = 0.05, theta = 1;
  std::vector<std::unique_ptr<BodyIterationMatrix>> A;
  for (unsigned int b = 0; b < 2; ++b)
    {
      A.push_back(std::make_unique<BodyIterationMatrix>(
          disks[b]->body.sparsity_pattern(), disks[b]->M, *disks[b]->rigid));
      A[b]->assemble(disks[b]->K, c[b], 1.0);
      unsigned int shifts = 0;
      ASSERT_TRUE(A[b]->factorise(0, shifts));
    }

  std::vector<RigidWall> walls(2);
  walls[0]                  = fixed_wall(0, 1, -0.6, 0.2);
  walls[0].mode             = RigidWall::Mode::pressure;
  walls[0].velocity         = -0.01;
  walls[0].pressure         = 3;
  walls[0].length           = 2;
  walls[0].mass             = 0.5;
  walls[1]                  = fixed_wall(-1, 0, -1.8, 0.1);
  walls[1].mode             = RigidWall::Mode::velocity;
  walls[1].target           = -1.0;
  walls[1].speed            = 0.2;
  const double wall_free[2] = {-0.01 + h * 3 * 2 / 0.5, 0.2};

  const auto unit = [](const double angle) {
    return Tensor<1, 2>({std::cos(angle), std::sin(angle)});
  };
  const auto make = [](unsigned int             body,
                       unsigned int             node,
                       int                      wall,
                       Tensor<1, 2>             n,
                       double                   gap0,
                       double                   mu,
                       std::vector<ContactTerm> terms) {
    ContactCandidate cc;
    cc.contact.body   = body;
    cc.contact.node   = node;
    cc.contact.wall   = wall;
    cc.contact.normal = n;
    cc.gap0           = gap0;
    cc.mu             = mu;
    cc.n_terms        = terms.size();
    for (unsigned int k = 0; k < terms.size(); ++k)
      cc.terms[k] = terms[k];
    return cc;
  };
  // the fourth is a mortar row against a curved master: each term along its own
  // normal, the master's summing to the slave's (action and reaction)
  const Tensor<1, 2>            n4 = unit(2.5), m5 = 0.4 * unit(2.3), m6 = n4 - m5;
  std::vector<ContactCandidate> candidates = {
      make(0, 2, 0, walls[0].normal, 0.01, 0.2, {{0, 2, 1, {}}}),
      make(0, 5, 0, walls[0].normal, -0.002, 0.2, {{0, 5, 1, {}}}),
      make(0,
           9,
           -1,
           unit(1.1),
           0.004,
           0.4,
           {{0, 9, 1, {}}, {1, 3, -0.7, {}}, {1, 4, -0.3, {}}}),
      make(1,
           4,
           -1,
           unit(2.5),
           -0.001,
           0,
           {{1, 4, 1, n4}, {0, 5, -1, m5}, {0, 6, -1, m6}}),
      make(1, 10, 1, walls[1].normal, 0.02, 0.1, {{1, 10, 1, {}}})};
  candidates[3].pointwise_normals = true;
  const unsigned int nc           = candidates.size();

  const ContactCondensation condensation(candidates,
                                         {static_cast<unsigned int>(boundary0.size()),
                                          static_cast<unsigned int>(boundary1.size())},
                                         walls,
                                         h);
  EXPECT_EQ(condensation.contact_nodes(0), (std::vector<unsigned int>{2, 5, 9, 6}));
  EXPECT_EQ(condensation.contact_nodes(1), (std::vector<unsigned int>{3, 4, 10}));
  EXPECT_EQ(condensation.slot(0, 9), 2);
  EXPECT_EQ(condensation.slot(1, 10), 2);
  EXPECT_EQ(condensation.slot(0, 0), -1);

  std::mt19937              generator(9);
  AffineConstraints<double> none;
  none.close();
  ComplianceCache                               caches[2];
  Eigen::MatrixXd                               columns[2];
  Vector<double>                                v[2], dv[2];
  std::vector<ContactCondensation::BodyIterate> iterates(2);
  Eigen::MatrixXd                               H[2];
  for (unsigned int b = 0; b < 2; ++b)
    {
      const unsigned int n = disks[b]->n;
      columns[b].resize(n, 2 * condensation.contact_nodes(b).size());
      caches[b].compute(
          *A[b], *boundaries[b], none, condensation.contact_nodes(b), columns[b]);
      const Eigen::VectorXd rv = random_matrix(generator, n, 1),
                            rd = random_matrix(generator, n, 1);
      v[b]                     = Vector<double>(rv.data(), rv.data() + n);
      dv[b]                    = Vector<double>(rd.data(), rd.data() + n);
      iterates[b]              = {boundaries[b], &v[b], &dv[b], &columns[b]};
      H[b]                     = Eigen::MatrixXd::Zero(2 * nc, n);
    }
  for (unsigned int i = 0; i < nc; ++i)
    {
      for (unsigned int k = 0; k < candidates[i].n_terms; ++k)
        {
          const ContactTerm &term = candidates[i].terms[k];
          const Tensor<1, 2> n    = candidates[i].pointwise_normals
                                        ? term.normal
                                        : candidates[i].contact.normal;
          const Tensor<1, 2> t({-n[1], n[0]});
          for (unsigned int d = 0; d < 2; ++d)
            {
              const auto dof = (*boundaries[term.body])[term.node].dofs[d];
              H[term.body](2 * i, dof) += term.coefficient * n[d];
              H[term.body](2 * i + 1, dof) += term.coefficient * t[d];
            }
        }
    }

  const FrictionContactProblem problem = condensation.problem(iterates, theta * h);
  ASSERT_EQ(problem.n_contacts, nc);
  Eigen::MatrixXd W_bodies = Eigen::MatrixXd::Zero(2 * nc, 2 * nc);
  Eigen::VectorXd q        = Eigen::VectorXd::Zero(2 * nc);
  for (unsigned int b = 0; b < 2; ++b)
    {
      const Eigen::MatrixXd A_dense = dense(disks[b]->M) + c[b] * dense(disks[b]->K);
      W_bodies += H[b] * A_dense.llt().solve(H[b].transpose());
      q += H[b] * (to_eigen(v[b]) + to_eigen(dv[b]));
    }
  EXPECT_LT(relative_difference(Eigen::MatrixXd(problem.W), W_bodies), 1e-12);
  // no blocks between the two walls' contacts (they share no body)
  EXPECT_EQ(problem.W.nonZeros(), 100 - 16);
  EXPECT_EQ(Eigen::MatrixXd(problem.W).block(0, 8, 4, 2).norm(), 0.0);
  ASSERT_EQ(problem.rank_one.size(), 1u);
  EXPECT_EQ(problem.rank_one[0].coefficient, 1 / 0.5);
  EXPECT_EQ(problem.rank_one[0].contacts, (std::vector<unsigned int>{0, 1}));
  Eigen::MatrixXd W = W_bodies;
  for (const unsigned int i : {0u, 1u})
    for (const unsigned int j : {0u, 1u})
      W(2 * i, 2 * j) += 1 / 0.5;
  EXPECT_LT(relative_difference(problem.dense_delassus(), W), 1e-12);

  const double q_scale = [&] {
    Eigen::VectorXd without_walls = q;
    for (unsigned int i = 0; i < nc; ++i)
      without_walls(2 * i) += candidates[i].gap0 / (theta * h);
    return without_walls.norm();
  }();
  for (unsigned int i = 0; i < nc; ++i)
    {
      q(2 * i) += candidates[i].gap0 / (theta * h);
      if (candidates[i].contact.wall >= 0)
        q(2 * i) -= wall_free[candidates[i].contact.wall];
      EXPECT_EQ(problem.mu(i), candidates[i].mu);
    }
  EXPECT_LT((problem.q - q).norm(), 1e-14 * q.norm());
  EXPECT_NEAR(problem.q_scale, q_scale, 1e-14 * q_scale);

  const Eigen::VectorXd r = random_matrix(generator, 2 * nc, 1);
  std::vector<std::vector<std::pair<unsigned int, Tensor<1, 2>>>> impulses;
  std::vector<double>                                             wall_velocity;
  condensation.distribute(r, impulses, wall_velocity);
  ASSERT_EQ(impulses.size(), 2u);
  Tensor<1, 2> total, on_walls;
  for (unsigned int b = 0; b < 2; ++b)
    {
      Eigen::VectorXd nodal = Eigen::VectorXd::Zero(disks[b]->n);
      for (const auto &[node, f] : impulses[b])
        {
          for (unsigned int d = 0; d < 2; ++d)
            nodal((*boundaries[b])[node].dofs[d]) += f[d];
          total += f;
        }
      EXPECT_LT(relative_difference(nodal, H[b].transpose() * r), 1e-14);
    }
  for (unsigned int i = 0; i < nc; ++i)
    if (candidates[i].contact.wall >= 0)
      {
        const Tensor<1, 2> n = candidates[i].contact.normal, t({-n[1], n[0]});
        on_walls += r(2 * i) * n + r(2 * i + 1) * t;
      }
  // action and reaction between the disks: what is left is the walls' impulse
  EXPECT_LT((total - on_walls).norm(), 1e-15);
  ASSERT_EQ(wall_velocity.size(), 2u);
  EXPECT_NEAR(wall_velocity[0], wall_free[0] - (r(0) + r(2)) / 0.5, 1e-15);
  EXPECT_EQ(wall_velocity[1], wall_free[1]);
}

// ========================================================== contact solver dispatch

// Method auto: a frictionless problem is solved by the active set method (sets solved,
// no NLGS sweep), its answer within the tolerance of the natural map on W itself.
TEST(ContactSolverDispatch, FrictionlessAutoIsSolvedByTheActiveSet)
{
  const FrictionContactProblem problem = small_problem(0);
  const ContactSolver          solver{ContactSolver::Parameters()};
  Eigen::VectorXd              r      = Eigen::VectorXd::Zero(8);
  const auto                   result = solver.solve(problem, r);
  EXPECT_TRUE(result.converged);
  EXPECT_GT(result.active_set_iterations, 0u);
  EXPECT_EQ(result.nlgs_sweeps, 0u);
  EXPECT_LE(result.error, 1e-8);
  EXPECT_LE(natural_map_error(problem, r, problem.velocity(r)), 1e-8);
  EXPECT_GT(r.norm(), 0.1);
}

// Method auto: a frictional problem of 4 contacts (16 LCP unknowns <= 300) is solved by
// the semismooth Newton method (no sweep), method lemke by Lemke (neither), to the same
// answer; with 'Newton maximum contacts' below 4 and 'Lemke maximum contacts' below 16
// auto goes to the NLGS. Method nlgs
// sweeps to the same velocities u = W r + q (1e-6).
TEST(ContactSolverDispatch, FrictionalAutoIsSolvedByNewtonAndLemkeAndNlgsAgree)
{
  const FrictionContactProblem problem = small_problem(0.3);
  ContactSolver::Parameters    parameters;
  Eigen::VectorXd              r_newton = Eigen::VectorXd::Zero(8);
  const auto newton = ContactSolver(parameters).solve(problem, r_newton);
  EXPECT_TRUE(newton.converged);
  EXPECT_GT(newton.active_set_iterations, 0u);
  EXPECT_EQ(newton.nlgs_sweeps, 0u);
  parameters.method       = ContactSolver::Method::lemke;
  Eigen::VectorXd r_lemke = Eigen::VectorXd::Zero(8);
  const auto      lemke   = ContactSolver(parameters).solve(problem, r_lemke);
  EXPECT_LT((r_newton - r_lemke).norm(), 1e-9);
  EXPECT_TRUE(lemke.converged);
  EXPECT_EQ(lemke.active_set_iterations, 0u);
  EXPECT_EQ(lemke.nlgs_sweeps, 0u);
  EXPECT_LE(natural_map_error(problem, r_lemke, problem.velocity(r_lemke)), 1e-8);
  // some contact slides or sticks with friction: the problem is not frictionless
  double largest_tangent = 0;
  for (unsigned int i = 0; i < 4; ++i)
    largest_tangent = std::max(largest_tangent, std::abs(r_lemke(2 * i + 1)));
  EXPECT_GT(largest_tangent, 1e-3);

  for (const auto method :
       {ContactSolver::Method::nlgs, ContactSolver::Method::automatic})
    {
      parameters.method              = method;
      parameters.lemke_max_contacts  = 15;
      parameters.newton_max_contacts = 3;
      Eigen::VectorXd r              = Eigen::VectorXd::Zero(8);
      const auto      nlgs           = ContactSolver(parameters).solve(problem, r);
      EXPECT_TRUE(nlgs.converged);
      EXPECT_GT(nlgs.nlgs_sweeps, 0u);
      EXPECT_EQ(nlgs.active_set_iterations, 0u);
      EXPECT_LE(nlgs.error, 1e-8);
      EXPECT_LT((problem.velocity(r) - problem.velocity(r_lemke)).norm(), 1e-6);
      EXPECT_LT((r - r_lemke).norm(), 1e-6);
    }
}

// The direct methods solve W + eps mean(diag W) I: the default eps = 1e-10 changes the
// answer by about that much relative (here < 1e-8), frictionless and frictional.
TEST(ContactSolverDispatch, RegularisationChangesTheAnswerByItsSize)
{
  for (const double mu : {0.0, 0.3})
    {
      const FrictionContactProblem problem = small_problem(mu);
      ContactSolver::Parameters    parameters;
      Eigen::VectorXd              r_eps = Eigen::VectorXd::Zero(8), r_0 = r_eps;
      EXPECT_TRUE(ContactSolver(parameters).solve(problem, r_eps).converged);
      parameters.regularisation = 0;
      const auto exact          = ContactSolver(parameters).solve(problem, r_0);
      EXPECT_TRUE(exact.converged);
      EXPECT_EQ(exact.nlgs_sweeps, 0u);
      // 1.5e-10 relative on this problem: another problem, of the regularisation's size
      EXPECT_LT((r_eps - r_0).norm(), 1e-8 * r_0.norm()) << "mu = " << mu;
      EXPECT_GT((r_eps - r_0).norm(), 1e-12 * r_0.norm()) << "mu = " << mu;
    }
}

// =================================================================== time step control

// Time step 2, growth 1.5, cut 0.5, cap 0.75, regrowth 20: a cut halves h and lowers the
// cap to 0.75 x 2 = 1.5; h grows back to the cap and stays there; the cut has doubled
// the regrowth interval to 40 (each cut doubles it for the rest of the level, the first
// one too, as before the split), so after the 40th accepted step the cap grows back to
// 1.5 / 0.75 = 2 and h with it. A second cut doubles it to 80; start_level() sets it
// back to 20.
TEST(TimeStepController, CutLowersTheCapAndRegrowthRaisesItBack)
{
  TimeStepController::Parameters parameters;
  parameters.time_step          = 2;
  parameters.growth_factor      = 1.5;
  parameters.cut_factor         = 0.5;
  parameters.cap_factor         = 0.75;
  parameters.cap_regrowth_steps = 20;
  TimeStepController steps(parameters);
  EXPECT_EQ(steps.step(), 2.0);
  EXPECT_EQ(steps.nominal_step(), 2.0);
  steps.accepted();
  EXPECT_EQ(steps.step(), 2.0);

  // accepted steps until h changes: how many, and to what
  const auto accept_until_change = [&]() {
    const double before = steps.step();
    for (unsigned int k = 1; k <= 100000; ++k)
      {
        steps.accepted();
        if (steps.step() != before)
          return std::make_pair(k, steps.step());
      }
    return std::make_pair(0u, before);
  };

  EXPECT_TRUE(steps.cut());
  EXPECT_EQ(steps.step(), 1.0);
  steps.accepted();
  EXPECT_EQ(steps.step(), 1.5); // 1.5 x 1 = the cap
  EXPECT_EQ(accept_until_change(), std::make_pair(39u, 2.0));
  steps.accepted();
  EXPECT_EQ(steps.step(), 2.0); // at Time step: the cap grows no further

  // second cut in the level, at h = 2: interval 80
  EXPECT_TRUE(steps.cut());
  EXPECT_EQ(steps.step(), 1.0);
  steps.accepted();
  EXPECT_EQ(steps.step(), 1.5);
  EXPECT_EQ(accept_until_change(), std::make_pair(79u, 2.0));

  // cut at h = 1 after one at 2: the cap falls to 0.75, h = 0.5 grows to it
  EXPECT_TRUE(steps.cut());
  EXPECT_TRUE(steps.cut()); // at h = 1: cap 0.75, h 0.5
  EXPECT_EQ(steps.step(), 0.5);
  steps.accepted();
  EXPECT_EQ(steps.step(), 0.75);

  // a new level: the interval is 20 again (the steps in a row are counted on)
  steps.start_level();
  EXPECT_EQ(accept_until_change(), std::make_pair(19u, 1.0)); // the cap 0.75 / 0.75
  EXPECT_EQ(accept_until_change(), std::make_pair(20u, 1.0 / 0.75));
}

// The regrowth interval doubles at most 8 times in a level (20 x 256 = 5120), and with
// 'Cap regrowth steps' 0 the cap never grows back.
TEST(TimeStepController, RegrowthIntervalIsBoundedAndZeroMeansNever)
{
  TimeStepController::Parameters parameters; // 2, 1.5, 0.5, 0.75, 20
  parameters.min_time_step = 1e-12;
  TimeStepController steps(parameters);
  for (unsigned int k = 0; k < 12; ++k)
    ASSERT_TRUE(steps.cut());
  // cap 0.75 x 2^-10, h 2^-11: h reaches the cap at once
  const double cap = 0.75 * std::ldexp(2.0, -11);
  steps.accepted();
  EXPECT_EQ(steps.step(), cap);
  unsigned int k = 1;
  while (steps.step() == cap && k < 100000)
    {
      steps.accepted();
      ++k;
    }
  EXPECT_EQ(k, 20u << TimeStepController::max_interval_doublings);
  EXPECT_EQ(steps.step(), cap / 0.75);

  parameters.cap_regrowth_steps = 0;
  TimeStepController never(parameters);
  EXPECT_TRUE(never.cut());
  for (unsigned int k = 0; k < 10000; ++k)
    never.accepted();
  EXPECT_EQ(never.step(), 1.5);
  never.start_level();
  EXPECT_TRUE(never.cut());
  for (unsigned int k = 0; k < 10000; ++k)
    never.accepted();
  EXPECT_EQ(never.step(), 0.75 * 1.5);
}

// cut() is false once the new step is below 'Minimum time step' (0.25: 2 -> 1 -> 0.5 ->
// 0.25 are allowed, 0.125 is not).
TEST(TimeStepController, CutFailsBelowTheMinimum)
{
  TimeStepController::Parameters parameters;
  parameters.min_time_step = 0.25;
  TimeStepController steps(parameters);
  EXPECT_TRUE(steps.cut());
  EXPECT_TRUE(steps.cut());
  EXPECT_TRUE(steps.cut());
  EXPECT_EQ(steps.step(), 0.25);
  EXPECT_FALSE(steps.cut());
  EXPECT_EQ(steps.step(), 0.125);
}

// ======================================================================== equilibrium

namespace
{
  WallParameters
  walls_in(const RigidWall::Mode mode)
  {
    WallParameters parameters;
    parameters.mode = mode;
    return parameters;
  }
} // namespace

// Box size rate: the box's largest size change per step scaled to a step of 'Time step'
// (2 s): a width change delta in a step of h = 0.5 is a rate 4 delta; it fails while
// above the tolerance (1e-6 d), also at a cut step h = 0.25 with half the change, and
// passes once the box is still (forces balanced throughout).
TEST(EquilibriumTest, BoxSizeRatePassesOnceTheBoxIsStill)
{
  EquilibriumCriterion criterion;
  criterion.position_tolerance = 1e-6;
  criterion.force_tolerance    = 1e-4;
  BoxWalls box(walls_in(RigidWall::Mode::pressure), 0, 10, 0, 10);
  box.set_pressure(0.1); // P x 10 = 1 on every wall
  const std::vector<double> balanced(4, 1.0);
  const double              d = 2; // the body size
  EquilibriumTest           test(criterion, box, d, 2.0);
  const double              delta = 0.6e-6; // 4 delta = 2.4e-6 > 1e-6 x 2
  for (unsigned int k = 0; k < 3; ++k)
    {
      box.walls()[1].position -= delta; // the right wall moves out
      EXPECT_FALSE(test.walls_at_rest(box, balanced, 0.5));
      EXPECT_NEAR(test.motion(), 4 * delta / d, 1e-12);
      EXPECT_EQ(test.imbalance(), 0.0);
    }
  box.walls()[2].position += 0.5 * delta; // the bottom wall in: height - delta / 2
  EXPECT_FALSE(test.walls_at_rest(box, balanced, 0.25));
  EXPECT_NEAR(test.motion(), 4 * delta / d, 1e-12);
  box.walls()[2].position += 0.2 * delta; // a rate 1.6 delta = 0.96e-6 <= 2e-6
  EXPECT_TRUE(test.walls_at_rest(box, balanced, 0.25));
  EXPECT_TRUE(test.walls_at_rest(box, balanced, 0.5));
  EXPECT_EQ(test.motion(), 0.0);
}

// Averaging steps n: no pass before n steps, however still the box; the motion is taken
// over the window, so a jitter of period 2 passes with n = 2 and fails with n = 1.
TEST(EquilibriumTest, AveragingWindowDelaysThePassAndAveragesJitter)
{
  EquilibriumCriterion criterion;
  criterion.position_tolerance = 1e-6;
  criterion.averaging_steps    = 3;
  BoxWalls box(walls_in(RigidWall::Mode::pressure), 0, 10, 0, 10);
  box.set_pressure(0.1);
  const std::vector<double> balanced(4, 1.0);
  {
    EquilibriumTest test(criterion, box, 1.0, 2.0);
    EXPECT_FALSE(test.walls_at_rest(box, balanced, 0.5));
    EXPECT_FALSE(test.walls_at_rest(box, balanced, 0.5));
    EXPECT_TRUE(test.walls_at_rest(box, balanced, 0.5));
  }
  for (const unsigned int n : {1u, 2u})
    {
      criterion.averaging_steps = n;
      BoxWalls        jitter    = box;
      EquilibriumTest test(criterion, jitter, 1.0, 2.0);
      bool            passed = false;
      for (unsigned int k = 1; k <= 6; ++k)
        {
          jitter.walls()[3].position += (k % 2 == 1 ? 1e-5 : -1e-5);
          passed = test.walls_at_rest(jitter, balanced, 0.5);
        }
      EXPECT_EQ(passed, n == 2) << "averaging steps " << n;
      EXPECT_NEAR(test.motion(), n == 2 ? 0.0 : 4e-5, 1e-13);
    }
}

// A drift of the whole box (all four walls translated by dx, the box size unchanged)
// passes the box size rate but fails the wall displacement measure, which sees dx / d
// (not scaled by the step).
TEST(EquilibriumTest, DriftFailsWallDisplacementButNotBoxSizeRate)
{
  EquilibriumCriterion criterion;
  criterion.position_tolerance = 1e-6;
  for (const auto motion : {EquilibriumCriterion::Motion::box_size_rate,
                            EquilibriumCriterion::Motion::wall_displacement})
    {
      criterion.motion = motion;
      BoxWalls box(walls_in(RigidWall::Mode::pressure), 0, 10, 0, 10);
      box.set_pressure(0.1);
      EquilibriumTest test(criterion, box, 1.0, 2.0);
      const double    dx = 5e-6;
      box.walls()[0].position += dx; // x_min + dx
      box.walls()[1].position -= dx; // x_max + dx
      const bool at_rest = test.walls_at_rest(box, std::vector<double>(4, 1.0), 0.1);
      if (motion == EquilibriumCriterion::Motion::box_size_rate)
        {
          EXPECT_TRUE(at_rest);
          EXPECT_NEAR(test.motion(), 0.0, 1e-13);
        }
      else
        {
          EXPECT_FALSE(at_rest);
          EXPECT_NEAR(test.motion(), dx, 1e-13);
        }
    }
}

// Pressure walls: the imbalance is the largest |F - P L| / (P L) over the walls (2e-4
// fails the tolerance 1e-4, 5e-5 passes), with the walls at rest.
TEST(EquilibriumTest, PressureWallsBalanceTheirContactForces)
{
  EquilibriumCriterion criterion;
  BoxWalls             box(walls_in(RigidWall::Mode::pressure), 0, 10, 0, 4);
  box.set_pressure(0.1); // left and right: P x 4 = 0.4; bottom and top: P x 10 = 1
  EXPECT_TRUE(box.pressure_controlled());
  EquilibriumTest test(criterion, box, 1.0, 2.0);
  EXPECT_FALSE(test.walls_at_rest(box, {0.4, 0.4 * (1 + 2e-4), 1.0, 1 - 1e-4}, 0.5));
  EXPECT_NEAR(test.imbalance(), 2e-4, 1e-12);
  EXPECT_TRUE(test.walls_at_rest(box, {0.4, 0.4, 1.0 * (1 - 5e-5), 1.0}, 0.5));
  EXPECT_NEAR(test.imbalance(), 5e-5, 1e-12);
}

// Displacement control (walls in velocity mode): no applied force to balance; the
// imbalance is 1 at the first step, then the relative change of the walls' mean contact
// pressure sum F_w / L_w / 4 from the step before.
TEST(EquilibriumTest, DisplacementControlComparesSuccessiveMeanPressures)
{
  EquilibriumCriterion criterion;
  BoxWalls             box(walls_in(RigidWall::Mode::velocity), 0, 10, 0, 4);
  EXPECT_FALSE(box.pressure_controlled());
  EquilibriumTest test(criterion, box, 1.0, 2.0);
  // mean pressure (0.4 / 4 + 0.4 / 4 + 1 / 10 + 1 / 10) / 4 = 0.1
  EXPECT_FALSE(test.walls_at_rest(box, {0.4, 0.4, 1.0, 1.0}, 0.5));
  EXPECT_EQ(test.imbalance(), 1.0);
  EXPECT_NEAR(box.contact_pressure({0.4, 0.4, 1.0, 1.0}), 0.1, 1e-16);
  // 0.1 -> 0.1 + 0.4e-4 / 4 / 4: a relative change 2.5e-6 / 0.1000025 <= 1e-4
  EXPECT_TRUE(test.walls_at_rest(box, {0.4, 0.4 + 0.4e-4, 1.0, 1.0}, 0.5));
  EXPECT_NEAR(test.imbalance(), 2.5e-6 / 0.1000025, 1e-12);
  // 0.1000025 -> 0.1025
  EXPECT_FALSE(test.walls_at_rest(box, {0.4, 0.4, 1.0, 1.1}, 0.5));
  EXPECT_NEAR(test.imbalance(), (0.1025 - 0.1000025) / 0.1025, 1e-12);
}

// ========================================================================= step report

// StepWork += adds every field (the struct's size guards against a field added without
// its sum).
TEST(StepWork, SumsEveryField)
{
  StepWork a, b;
  a.contact_solves            = 1;
  a.nlgs_sweeps               = 2;
  a.active_set_iterations     = 3;
  a.primal_iterations         = 4;
  a.active_set_factorisations = 5;
  a.body_factorisations       = 6;
  a.assembly_seconds          = 0.5;
  a.factorisation_seconds     = 0.25;
  a.condensation_seconds      = 0.125;
  a.detection_seconds         = 0.0625;
  a.contact_seconds           = 0.03125;
  b.contact_solves            = 10;
  b.nlgs_sweeps               = 20;
  b.active_set_iterations     = 30;
  b.primal_iterations         = 40;
  b.active_set_factorisations = 50;
  b.body_factorisations       = 60;
  b.assembly_seconds          = 1;
  b.factorisation_seconds     = 2;
  b.condensation_seconds      = 4;
  b.detection_seconds         = 8;
  b.contact_seconds           = 16;
  StepWork &sum               = (a += b);
  EXPECT_EQ(&sum, &a);
  EXPECT_EQ(a.contact_solves, 11u);
  EXPECT_EQ(a.nlgs_sweeps, 22u);
  EXPECT_EQ(a.active_set_iterations, 33u);
  EXPECT_EQ(a.primal_iterations, 44u);
  EXPECT_EQ(a.active_set_factorisations, 55u);
  EXPECT_EQ(a.body_factorisations, 66u);
  EXPECT_EQ(a.assembly_seconds, 1.5);
  EXPECT_EQ(a.factorisation_seconds, 2.25);
  EXPECT_EQ(a.condensation_seconds, 4.125);
  EXPECT_EQ(a.detection_seconds, 8.0625);
  EXPECT_EQ(a.contact_seconds, 16.03125);
  EXPECT_EQ(b.contact_seconds, 16.0); // the other is untouched
  EXPECT_EQ(sizeof(StepWork), 6 * sizeof(unsigned int) + 5 * sizeof(double));
}
