// The pieces of the assembly scene, each against an independent answer: the broad
// phase against all pairs, the node-to-segment projection against geometry done by
// hand, the geometric deposit (no overlap, inside the box, reproducible), the granular
// stress of a configuration whose stress is known, the model fits on data made
// from known parameters, the edge-fitted disk mesh against the circle, and the
// overlap of curved bodies against the lens of two circles.
#include <softgrain/analysis/body_overlap.h>
#include <softgrain/analysis/bulk_modulus_models.h>
#include <softgrain/analysis/granular_stress.h>
#include <softgrain/analysis/richardson_extrapolation.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/body/body_meshes.h>
#include <softgrain/contact/body_contact.h>
#include <softgrain/contact/broad_phase.h>
#include <softgrain/scene/disk_packing.h>

#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace softgrain;

TEST(BroadPhase, FindsExactlyTheOverlappingPairs)
{
  std::mt19937                           generator(3);
  std::uniform_real_distribution<double> x(0, 20), size(0.5, 1.5);
  std::vector<dealii::BoundingBox<2>>    boxes;
  for (int i = 0; i < 400; ++i)
    {
      const dealii::Point<2> lo(x(generator), x(generator));
      const dealii::Point<2> hi(lo[0] + size(generator), lo[1] + size(generator));
      boxes.emplace_back(std::make_pair(lo, hi));
    }
  const double                                       margin = 0.05;
  std::vector<std::pair<unsigned int, unsigned int>> brute;
  for (unsigned int a = 0; a < boxes.size(); ++a)
    for (unsigned int b = a + 1; b < boxes.size(); ++b)
      {
        const auto &[la, ha] = boxes[a].get_boundary_points();
        const auto &[lb, hb] = boxes[b].get_boundary_points();
        bool overlap         = true;
        for (unsigned int d = 0; d < 2; ++d)
          overlap = overlap && la[d] - margin <= hb[d] + margin &&
                    lb[d] - margin <= ha[d] + margin;
        if (overlap)
          brute.emplace_back(a, b);
      }
  EXPECT_GT(brute.size(), 50u);
  EXPECT_EQ(overlapping_pairs(boxes, margin), brute);
}

TEST(BodyContact, ProjectionOnPolygon)
{
  // unit square, counter-clockwise: outward normals -y, +x, +y, -x
  const std::vector<Point<2>> square = {
      Point<2>(0, 0), Point<2>(1, 0), Point<2>(1, 1), Point<2>(0, 1)};
  auto p = BodyContact::project_on_polygon(Point<2>(0.25, -0.1), square);
  EXPECT_EQ(p.segment, 0u);
  EXPECT_NEAR(p.xi, 0.25, 1e-15);
  EXPECT_NEAR(p.gap, 0.1, 1e-15);
  EXPECT_NEAR(p.normal[1], -1, 1e-15);
  p = BodyContact::project_on_polygon(Point<2>(0.95, 0.4), square); // inside: negative
  EXPECT_EQ(p.segment, 1u);
  EXPECT_NEAR(p.xi, 0.4, 1e-15);
  EXPECT_NEAR(p.gap, -0.05, 1e-15);
  EXPECT_NEAR(p.normal[0], 1, 1e-15);
}

TEST(BodyContact, SplineNormalIsContinuousAndTheGapGradient)
{
  // regular 16-gon of radius 1: a point circling just outside it at radius 1.01
  const unsigned int    n = 16;
  std::vector<Point<2>> polygon;
  for (unsigned int k = 0; k < n; ++k)
    polygon.emplace_back(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n));
  double largest_turn_spline = 0, largest_turn_polygon = 0, largest_gap_error = 0;
  auto   previous         = BodyContact::project_on_spline(Point<2>(1.01, 0), polygon);
  auto   previous_polygon = BodyContact::project_on_polygon(Point<2>(1.01, 0), polygon);
  for (unsigned int k = 1; k <= 1600; ++k)
    {
      const double   t = 2 * M_PI * k / 1600;
      const Point<2> x(1.01 * std::cos(t), 1.01 * std::sin(t));
      const auto     p = BodyContact::project_on_spline(x, polygon);
      const auto     q = BodyContact::project_on_polygon(x, polygon);
      largest_turn_spline =
          std::max(largest_turn_spline, (p.normal - previous.normal).norm());
      largest_turn_polygon =
          std::max(largest_turn_polygon, (q.normal - previous_polygon.normal).norm());
      largest_gap_error = std::max(largest_gap_error, std::abs(p.gap - 0.01));
      EXPECT_NEAR(p.normal.norm(), 1, 1e-14);
      EXPECT_NEAR(p.weights[0] + p.weights[1] + p.weights[2] + p.weights[3], 1, 1e-14);
      previous         = p;
      previous_polygon = q;
    }
  // steps of 0.225 degrees: the spline normal turns by about that, the segment normal
  // jumps by the vertex angle 22.5 degrees (0.39 in norm)
  EXPECT_LT(largest_turn_spline, 2 * 2 * M_PI / 1600);
  EXPECT_GT(largest_turn_polygon, 0.38);
  // the spline is near the circle (the polygon's sagitta is 1 - cos(pi / 16) = 0.019)
  EXPECT_LT(largest_gap_error, 2e-3);

  // the gap's gradient by central differences: d/dx = normal, d/dvertex = -w normal
  const Point<2> x(0.93, 0.41); // inside, between vertices 1 and 2
  const auto     p = BodyContact::project_on_spline(x, polygon);
  const double   e = 1e-6;
  for (unsigned int d = 0; d < 2; ++d)
    {
      Point<2> plus = x, minus = x;
      plus[d] += e;
      minus[d] -= e;
      EXPECT_NEAR((BodyContact::project_on_spline(plus, polygon).gap -
                   BodyContact::project_on_spline(minus, polygon).gap) /
                      (2 * e),
                  p.normal[d],
                  1e-8);
      for (unsigned int k = 0; k < 4; ++k)
        {
          const unsigned int    v  = (p.segment + n - 1 + k) % n;
          std::vector<Point<2>> up = polygon, down = polygon;
          up[v][d] += e;
          down[v][d] -= e;
          EXPECT_NEAR((BodyContact::project_on_spline(x, up).gap -
                       BodyContact::project_on_spline(x, down).gap) /
                          (2 * e),
                      -p.weights[k] * p.normal[d],
                      1e-8);
        }
    }
}

TEST(DiskPacking, DepositIsReproducibleInsideTheBoxAndWithoutOverlap)
{
  const auto d    = random_diameters(300, 1.5, 11);
  double     mean = 0, lo = 1e9, hi = 0;
  for (const double x : d)
    {
      mean += x / d.size();
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  EXPECT_NEAR(mean, 1.0, 1e-12);
  EXPECT_LE(hi / lo, 1.5 + 1e-12);
  EXPECT_GT(hi / lo, 1.4); // the range is used
  EXPECT_EQ(d, random_diameters(300, 1.5, 11));
  EXPECT_NE(d, random_diameters(300, 1.5, 12));

  const double width = 15;
  const auto   disks = deposit_disks(d, width);
  ASSERT_EQ(disks.size(), d.size());
  double top = 0, area = 0;
  for (std::size_t i = 0; i < disks.size(); ++i)
    {
      const double r = 0.5 * disks[i].diameter;
      EXPECT_GE(disks[i].centre[0], r - 1e-8);
      EXPECT_LE(disks[i].centre[0], width - r + 1e-8);
      EXPECT_GE(disks[i].centre[1], r - 1e-8);
      top = std::max(top, disks[i].centre[1] + r);
      area += M_PI * r * r;
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GE(disks[i].centre.distance(disks[j].centre),
                  r + 0.5 * disks[j].diameter - 1e-8);
    }
  // a geometric deposit is dense: well above random loose packing of the box as a whole
  EXPECT_GT(area / (width * top), 0.72);
}

TEST(GranularStress, EqualsTheWallPressureOfAStaticColumn)
{
  // two disks of radius 1/2 stacked between a floor and a ceiling, pressed by a force F,
  // in a box 1 wide and 2 high: sigma_yy V = F (l = 1) + F/2 + F/2 (walls) = 2 F
  const double              F         = 0.3;
  std::vector<Point<2>>     centroids = {Point<2>(0.5, 0.5), Point<2>(0.5, 1.5)};
  std::vector<ContactForce> contacts(3);
  contacts[0].body  = 0;
  contacts[0].other = -3; // bottom wall
  contacts[0].force = Tensor<1, 2>({0, F});
  contacts[0].point = Point<2>(0.5, 0);
  contacts[1].body  = 1;
  contacts[1].other = 0; // pushed up by disk 0
  contacts[1].force = Tensor<1, 2>({0, F});
  contacts[2].body  = 1;
  contacts[2].other = -4; // top wall
  contacts[2].force = Tensor<1, 2>({0, -F});
  contacts[2].point = Point<2>(0.5, 2);
  const auto s      = granular_state(contacts, centroids, {0.5, 0.5}, 2.0, 1.0, 2);
  EXPECT_NEAR(s.sigma[1][1], 2 * F / 2.0, 1e-15);
  EXPECT_NEAR(s.sigma[0][0], 0, 1e-15);
  EXPECT_NEAR(s.pressure, F / 2.0, 1e-15);
  EXPECT_EQ(s.pairs, 1u);
  EXPECT_NEAR(s.Z, 1.0, 1e-15);
  EXPECT_NEAR(s.sigma_l, F, 1e-15);
  EXPECT_NEAR(s.eps_l, 0, 1e-15);
  EXPECT_EQ(s.rattlers, 0u);
}

TEST(BulkModulusModels, FiniteDifferencesAndFitsRecoverKnownParameters)
{
  using namespace bulk_modulus_models;
  // K = phi dP/dphi is exact for a quadratic P on uniform phi (central differences)
  std::vector<double> phi, P, Z, K_model;
  for (int i = 0; i <= 20; ++i)
    {
      phi.push_back(0.80 + 0.009 * i);
      P.push_back(3 * phi.back() * phi.back());
    }
  const auto K = finite_difference(phi, P);
  for (std::size_t i = 1; i + 1 < phi.size(); ++i)
    EXPECT_NEAR(K[i], phi[i] * 6 * phi[i], 1e-10);
  // Z - Z0 = k (phi - phi0)^alpha with k = 4.2, alpha = 0.6
  const double phi_0 = 0.80, Z_0 = 3.9;
  for (const double f : phi)
    Z.push_back(Z_0 + 4.2 * std::pow(f - phi_0, 0.6));
  const auto c = fit_coordination(phi, Z, phi_0, Z_0);
  EXPECT_TRUE(c.converged);
  EXPECT_NEAR(c.k, 4.2, 1e-6);
  EXPECT_NEAR(c.alpha, 0.6, 1e-6);
  EXPECT_NEAR(c.r_squared, 1.0, 1e-10);
  // Eq. (k2) data with phi_max = 0.993
  for (const double f : phi)
    K_model.push_back(equation_k2(f, 0.12, 0.993, phi_0, Z_0, 5, 0.5));
  const auto m = fit_maximum_fraction(phi, K_model, 0.12, phi_0, Z_0, 5, 0.5, 0.85);
  EXPECT_TRUE(m.converged);
  EXPECT_NEAR(m.phi_max, 0.993, 1e-7);
  EXPECT_NEAR(m.r_squared, 1.0, 1e-10);
  // Eq. (k1) at phi = phi_0, Z = Z_0: Z0 phi0 / (4 pi) (5/2 - 1) - Z0 phi0 / (8 pi)
  EXPECT_NEAR(equation_k1(phi_0, Z_0, phi_0, Z_0),
              Z_0 * phi_0 / M_PI * (1.5 / 4 - 1.0 / 8),
              1e-15);
}

TEST(BodyMeshes, EdgeFittedDiskIsTheCircleWithVerticesAtTheEdges)
{
  // on every refinement: the area of the circle (degree-4 mapping: ~h^8), no cell of
  // small or negative measure, and boundary vertices at omega +- theta around each
  // axis (the contact edges stay vertices of the nested meshes)
  const double           R = 0.5, theta = 21.2 * M_PI / 180;
  const dealii::Point<2> centre(0.3, -0.2);
  for (unsigned int r = 0; r < 4; ++r)
    {
      dealii::Triangulation<2> tria;
      body_meshes::disk_with_edges(tria, centre, R, theta, r);
      EXPECT_EQ(tria.n_active_cells(), 21u << (2 * r));
      EXPECT_NEAR(dealii::GridTools::volume(tria, dealii::MappingQ<2>(4)),
                  M_PI * R * R,
                  1e-6 * std::pow(0.25, r));
      double smallest = 1e300, largest = 0;
      for (const auto &cell : tria.active_cell_iterators())
        {
          smallest = std::min(smallest, cell->measure());
          largest  = std::max(largest, cell->measure());
        }
      EXPECT_GT(smallest, 0.15 * largest) << "refinement " << r;
      unsigned int at_edges = 0;
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            for (unsigned int v = 0; v < 2; ++v)
              {
                const dealii::Tensor<1, 2> x = face->vertex(v) - centre;
                EXPECT_NEAR(x.norm(), R, 1e-12);
                const double angle = std::atan2(x[1], x[0]);
                for (int w = 0; w < 4; ++w)
                  for (const int s : {-1, 1})
                    if (std::abs(std::remainder(angle - w * M_PI / 2 - s * theta,
                                                2 * M_PI)) < 1e-12)
                      ++at_edges;
              }
      EXPECT_EQ(at_edges, 16u) << "refinement " << r; // 8 vertices, 2 faces each
    }
}

TEST(RichardsonExtrapolation, ExactOnAPowerLawAndSilentWithoutMonotoneConvergence)
{
  const double q = 0.0867, C = 0.013, p = 1.7;
  const auto   value = [&](int r) {
    return q + C * std::pow(0.5, p * r);
  };
  const auto e = richardson_extrapolation(value(1), value(2), value(3));
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->order, p, 1e-12);
  EXPECT_NEAR(e->limit, q, 1e-15);
  EXPECT_FALSE(richardson_extrapolation(1.0, 0.9, 0.95).has_value()); // alternates
  EXPECT_FALSE(richardson_extrapolation(1.0, 0.9, 0.7).has_value());  // not converging
  EXPECT_FALSE(richardson_extrapolation(1.0, 0.9, 0.81).has_value()); // order 0.15
}

TEST(BodyOverlap, LensOfTwoCirclesAndNothingForBodiesApart)
{
  // circles of radius R at centre distance c: the lens 2 R^2 acos(c / 2R) -
  // (c / 2) sqrt(4 R^2 - c^2); the sampled polygons miss it by O(1 / n^2)
  const double R = 0.5, c = 0.9;
  const auto   circle = [&](const double x0, const double y0) {
    std::vector<dealii::Point<2>> outline;
    for (unsigned int i = 0; i < 4096; ++i)
      {
        const double t = 2 * M_PI * i / 4096;
        outline.emplace_back(x0 + R * std::cos(t), y0 + R * std::sin(t));
      }
    return outline;
  };
  const double lens =
      2 * R * R * std::acos(c / (2 * R)) - 0.5 * c * std::sqrt(4 * R * R - c * c);
  const BodyOverlap two = body_overlap({circle(0, 0), circle(c, 0), circle(0, 3)});
  EXPECT_EQ(two.overlapping_pairs, 1u);
  EXPECT_NEAR(two.total_area, lens, 1e-3 * lens);
  EXPECT_NEAR(two.max_pair_fraction, lens / (M_PI * R * R), 1e-3 * lens);
  const BodyOverlap apart = body_overlap({circle(0, 0), circle(1.001, 0)});
  EXPECT_EQ(apart.overlapping_pairs, 0u);
  EXPECT_EQ(apart.total_area, 0.0);
  // an inverted (figure-of-eight) outline is named, not measured
  std::vector<dealii::Point<2>> eight = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_THROW(body_overlap({eight, circle(0, 0)}), SolverFailure);
}
