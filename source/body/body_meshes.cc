#include <softgrain/body/body_meshes.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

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
  } // namespace body_meshes
} // namespace softgrain
