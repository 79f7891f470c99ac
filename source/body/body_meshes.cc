#include <softgrain/body/body_meshes.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <array>
#include <cmath>

namespace softgrain
{
  namespace body_meshes
  {
    using namespace dealii;

    void
    disk(Triangulation<2>  &tria,
         const Point<2>    &center,
         const double       radius,
         const unsigned int n_refinements)
    {
      tria.clear();
      // spherical manifold on the whole outer ring of cells, not only on the boundary
      // faces: with the default transfinite interior, Q_k (k >= 3) interpolants converge
      // at a non-asymptotic ~k + 1.45 in L2 on every level we can afford, which hides
      // whether the solver is optimal; with this mesh they converge at exactly k + 1.
      GridGenerator::hyper_ball(tria,
                                center,
                                radius,
                                /*attach_spherical_manifold_on_boundary_cells=*/true);
      tria.refine_global(n_refinements);
    }

    void
    disk_with_edges(Triangulation<2>  &tria,
                    const Point<2>    &center,
                    const double       radius,
                    const double       edge_angle,
                    const unsigned int n_refinements)
    {
      Assert(edge_angle > 0.02 && edge_angle < M_PI / 4 - 0.02,
             ExcMessage("edge angle out of (0.02, pi/4 - 0.02)"));
      tria.clear();
      // inner square of half side c, cut at +- t so that its perimeter points lie on
      // the rays through the outer vertices
      const double                c = 0.45 * radius, t = c * std::tan(edge_angle);
      const std::array<double, 4> q = {{-c, -t, t, c}};
      std::vector<Point<2>>       vertices;
      for (unsigned int j = 0; j < 4; ++j)
        for (unsigned int i = 0; i < 4; ++i)
          vertices.push_back(center + Point<2>(q[i], q[j]));
      // the perimeter of the grid counter-clockwise from (c, -c): 12 points
      const std::array<std::pair<unsigned int, unsigned int>, 12> perimeter = {{{3, 0},
                                                                                {3, 1},
                                                                                {3, 2},
                                                                                {3, 3},
                                                                                {2, 3},
                                                                                {1, 3},
                                                                                {0, 3},
                                                                                {0, 2},
                                                                                {0, 1},
                                                                                {0, 0},
                                                                                {1, 0},
                                                                                {2, 0}}};
      for (const auto &[i, j] : perimeter)
        {
          const Tensor<1, 2> p = vertices[i + 4 * j] - center;
          vertices.push_back(center + (radius / p.norm()) * p);
        }
      std::vector<CellData<2>> cells;
      for (unsigned int j = 0; j < 3; ++j)
        for (unsigned int i = 0; i < 3; ++i)
          {
            CellData<2> cell;
            cell.vertices = {
                i + 4 * j, i + 1 + 4 * j, i + 4 * (j + 1), i + 1 + 4 * (j + 1)};
            cells.push_back(cell);
          }
      for (unsigned int m = 0; m < 12; ++m)
        {
          const unsigned int n = (m + 1) % 12;
          const auto [i0, j0]  = perimeter[m];
          const auto [i1, j1]  = perimeter[n];
          CellData<2> cell;
          // local x radial, local y counter-clockwise: positive orientation
          cell.vertices    = {i0 + 4 * j0, 16 + m, i1 + 4 * j1, 16 + n};
          cell.manifold_id = 1;
          cells.push_back(cell);
        }
      GridTools::consistently_order_cells(cells);
      tria.create_triangulation(vertices, cells, SubCellData());
      // the ring's radial and outer faces (a vertex on the circle) follow the circle;
      // its inner face stays the straight side of the middle grid; inside a ring cell,
      // transfinite interpolation between them (a spherical cell manifold would bend
      // the points of a cell with one straight face into inverted cells)
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->manifold_id() == 1)
          for (const auto &face : cell->face_iterators())
            if (face->vertex(0).distance(center) > 0.999 * radius ||
                face->vertex(1).distance(center) > 0.999 * radius)
              face->set_manifold_id(0);
      tria.set_manifold(0, SphericalManifold<2>(center));
      TransfiniteInterpolationManifold<2> ring;
      ring.initialize(tria);
      tria.set_manifold(1, ring);
      tria.refine_global(n_refinements);
    }

    void
    quarter_annulus(Triangulation<2>  &tria,
                    const double       inner_radius,
                    const double       outer_radius,
                    const unsigned int n_refinements)
    {
      tria.clear();
      // 3 cells of 30 degrees: near-square cells for B/A = 2
      GridGenerator::quarter_hyper_shell(tria,
                                         Point<2>(),
                                         inner_radius,
                                         outer_radius,
                                         3,
                                         /*colorize=*/true);
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const Point<2> c = face->center();
              const double   r = c.norm();
              face->set_boundary_id(std::abs(c[0]) < 1e-12 * outer_radius     ? 2
                                    : std::abs(c[1]) < 1e-12 * outer_radius   ? 3
                                    : r < 0.5 * (inner_radius + outer_radius) ? 0
                                                                              : 1);
            }
      tria.set_all_manifold_ids(0);
      tria.set_manifold(0, SphericalManifold<2>(Point<2>()));
      tria.refine_global(n_refinements);
    }

    void
    cook_membrane(Triangulation<2> &tria, const unsigned int n_refinements)
    {
      tria.clear();
      const unsigned int n = 1u << n_refinements;
      GridGenerator::subdivided_hyper_rectangle(
          tria, {n, n}, Point<2>(0, 0), Point<2>(1, 1));
      GridTools::transform(
          [](const Point<2> &p) {
            const double x        = 48.0 * p[0];
            const double y_bottom = 44.0 * p[0];
            const double y_top    = 44.0 + 16.0 * p[0];
            return Point<2>(x, y_bottom + p[1] * (y_top - y_bottom));
          },
          tria);
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const double x = face->center()[0];
              face->set_boundary_id(std::abs(x) < 1e-10          ? 1
                                    : std::abs(x - 48.0) < 1e-10 ? 2
                                                                 : 0);
            }
    }

    void
    refine_boundary_layer(Triangulation<2> &tria, const unsigned int m)
    {
      for (unsigned int i = 0; i < m; ++i)
        {
          for (const auto &cell : tria.active_cell_iterators())
            if (cell->at_boundary())
              cell->set_refine_flag();
          tria.execute_coarsening_and_refinement();
        }
    }
  } // namespace body_meshes
} // namespace softgrain
