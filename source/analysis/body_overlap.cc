#include <softgrain/analysis/body_overlap.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/contact/broad_phase.h>

#include <deal.II/base/bounding_box.h>

#include <boost/geometry.hpp>

#include <algorithm>
#include <string>

namespace softgrain
{
  namespace bg    = boost::geometry;
  using BgPoint   = bg::model::d2::point_xy<double>;
  using BgPolygon = bg::model::polygon<BgPoint, /*clockwise=*/false>;

  std::vector<dealii::Point<2>>
  sampled_outline(const BoundaryCurve                 &curve,
                  const std::vector<dealii::Point<2>> &x,
                  const unsigned int                   points_per_face)
  {
    std::vector<dealii::Point<2>> outline;
    outline.reserve(curve.n_faces() * points_per_face);
    for (unsigned int f = 0; f < curve.n_faces(); ++f)
      for (unsigned int i = 0; i < points_per_face; ++i)
        outline.push_back(curve.point(f, double(i) / points_per_face, x));
    return outline;
  }

  BodyOverlap
  body_overlap(const std::vector<std::vector<dealii::Point<2>>> &outlines)
  {
    std::vector<BgPolygon>              polygons(outlines.size());
    std::vector<dealii::BoundingBox<2>> boxes;
    std::vector<double>                 areas;
    for (std::size_t b = 0; b < outlines.size(); ++b)
      {
        for (const auto &p : outlines[b])
          bg::append(polygons[b].outer(), BgPoint(p[0], p[1]));
        bg::correct(polygons[b]); // closes the ring
        std::string why;
        if (!bg::is_valid(polygons[b], why))
          throw SolverFailure("the boundary of body " + std::to_string(b) +
                              " is not a simple curve (" + why + ")");
        boxes.emplace_back(outlines[b]);
        areas.push_back(bg::area(polygons[b]));
      }
    BodyOverlap result;
    for (const auto &[a, b] : overlapping_pairs(boxes, 0.0))
      {
        std::vector<BgPolygon> common;
        bg::intersection(polygons[a], polygons[b], common);
        double area = 0;
        for (const auto &piece : common)
          area += bg::area(piece);
        if (area > 0)
          {
            ++result.overlapping_pairs;
            result.total_area += area;
            result.max_pair_fraction =
                std::max(result.max_pair_fraction, area / std::min(areas[a], areas[b]));
          }
      }
    return result;
  }
} // namespace softgrain
