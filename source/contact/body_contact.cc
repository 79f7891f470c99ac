#include <softgrain/contact/body_contact.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softgrain
{
  namespace BodyContact
  {
    void
    Parameters::declare(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Body contact");
      prm.declare_entry("Friction coefficient",
                        "0",
                        Patterns::Double(0, 10),
                        "Coulomb coefficient mu between bodies [-].");
      prm.declare_entry("Two passes",
                        "true",
                        Patterns::Bool(),
                        "Node-to-segment in both directions for every pair of bodies "
                        "(symmetric, no master/slave bias); false: only the nodes of "
                        "the body with the smaller index are candidates.");
      prm.declare_entry("Master surface",
                        "polygon",
                        Patterns::Selection("polygon|spline"),
                        "Surface a node is projected on: the polygon of the other "
                        "body's boundary nodes (its normal turns by the vertex angle, "
                        "22.5 degrees on a 16-gon, where the closest segment changes), "
                        "or the C1 Catmull-Rom spline through them (continuous normal, "
                        "four master nodes per contact).");
      prm.leave_subsection();
    }

    void
    Parameters::parse(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Body contact");
      friction       = prm.get_double("Friction coefficient");
      two_passes     = prm.get_bool("Two passes");
      spline_surface = prm.get("Master surface") == "spline";
      prm.leave_subsection();
    }

    Projection
    project_on_segment(const Point<2>              &x,
                       const std::vector<Point<2>> &polygon,
                       const unsigned int           s)
    {
      Projection         p;
      const Point<2>    &a  = polygon[s];
      const Tensor<1, 2> d  = polygon[(s + 1) % polygon.size()] - a;
      const double       l2 = d * d;
      p.segment             = s;
      if (l2 == 0)
        {
          p.gap = std::numeric_limits<double>::max();
          return p;
        }
      p.xi           = std::clamp(((x - a) * d) / l2, 0.0, 1.0);
      const double l = std::sqrt(l2);
      p.normal[0]    = d[1] / l;
      p.normal[1]    = -d[0] / l;
      p.gap          = p.normal * (x - a);
      return p;
    }

    Projection
    project_on_polygon(const Point<2> &x, const std::vector<Point<2>> &polygon)
    {
      Projection best;
      double     best_distance = std::numeric_limits<double>::max();
      const auto n             = polygon.size();
      for (unsigned int s = 0; s < n; ++s)
        {
          const Point<2> &a = polygon[s];
          if (polygon[(s + 1) % n] == a)
            continue;
          const Projection p = project_on_segment(x, polygon, s);
          const double     distance =
              (x - (a + p.xi * (polygon[(s + 1) % n] - a))).norm_square();
          if (distance < best_distance)
            {
              best_distance = distance;
              best          = p;
            }
        }
      return best;
    }

    namespace
    {
      /// the sine of the turn below which a vertex counts as reflex (3 degrees)
      constexpr double reflex_turn_sine = 0.05;
    } // namespace

    bool
    is_reflex_vertex(const std::vector<Point<2>> &polygon, const unsigned int v)
    {
      const auto         n    = polygon.size();
      const Tensor<1, 2> into = polygon[v] - polygon[(v + n - 1) % n];
      const Tensor<1, 2> out  = polygon[(v + 1) % n] - polygon[v];
      // sin of the turn below -0.05 (3 degrees): a nearly straight vertex (a flat
      // interface) flips between convex and reflex with round-off-sized motion, and
      // a second, nearly parallel constraint there only makes W singular
      return into[0] * out[1] - into[1] * out[0] <
             -reflex_turn_sine * into.norm() * out.norm();
    }

    namespace
    {
      /// Catmull-Rom weights of the four vertices s - 1 .. s + 2 and their first and
      /// second derivatives in xi
      void
      catmull_rom(const double xi, double w[4], double dw[4], double ddw[4])
      {
        const double x2 = xi * xi, x3 = x2 * xi;
        w[0]   = 0.5 * (-x3 + 2 * x2 - xi);
        w[1]   = 0.5 * (3 * x3 - 5 * x2 + 2);
        w[2]   = 0.5 * (-3 * x3 + 4 * x2 + xi);
        w[3]   = 0.5 * (x3 - x2);
        dw[0]  = 0.5 * (-3 * x2 + 4 * xi - 1);
        dw[1]  = 0.5 * (9 * x2 - 10 * xi);
        dw[2]  = 0.5 * (-9 * x2 + 8 * xi + 1);
        dw[3]  = 0.5 * (3 * x2 - 2 * xi);
        ddw[0] = 0.5 * (-6 * xi + 4);
        ddw[1] = 0.5 * (18 * xi - 10);
        ddw[2] = 0.5 * (-18 * xi + 8);
        ddw[3] = 0.5 * (6 * xi - 2);
      }
    } // namespace

    SplineProjection
    project_on_spline(const Point<2> &x, const std::vector<Point<2>> &polygon)
    {
      const unsigned int n     = polygon.size();
      const Projection   chord = project_on_polygon(x, polygon);
      SplineProjection   best;
      double             best_distance = std::numeric_limits<double>::max();
      // the spline stays within a sagitta of the polygon: its closest point is on the
      // chord's closest segment or a neighbour
      for (const unsigned int s :
           {(chord.segment + n - 1) % n, chord.segment, (chord.segment + 1) % n})
        {
          const Point<2> *v[4] = {&polygon[(s + n - 1) % n],
                                  &polygon[s],
                                  &polygon[(s + 1) % n],
                                  &polygon[(s + 2) % n]};
          double          xi   = s == chord.segment ? chord.xi : 0.5;
          double          w[4], dw[4], ddw[4];
          Tensor<1, 2>    p, dp, ddp;
          const auto      evaluate = [&]() {
            catmull_rom(xi, w, dw, ddw);
            p = dp = ddp = Tensor<1, 2>();
            for (unsigned int k = 0; k < 4; ++k)
              {
                p += w[k] * (*v[k]);
                dp += dw[k] * (*v[k]);
                ddp += ddw[k] * (*v[k]);
              }
          };
          // Newton on (p - x) . p' = 0, clamped to the segment
          for (unsigned int it = 0; it < 20; ++it)
            {
              evaluate();
              const Tensor<1, 2> d = p - x;
              const double       f = d * dp, df = dp * dp + d * ddp;
              const double next = std::clamp(xi - f / (df > 0 ? df : dp * dp), 0.0, 1.0);
              const bool   done = std::abs(next - xi) < 1e-13;
              xi                = next;
              if (done)
                break;
            }
          evaluate();
          const double distance = (x - Point<2>(p)).norm_square();
          if (distance < best_distance)
            {
              best_distance  = distance;
              best.segment   = s;
              best.xi        = xi;
              const double l = dp.norm();
              best.normal[0] = dp[1] / l;
              best.normal[1] = -dp[0] / l;
              best.gap       = best.normal * (x - Point<2>(p));
              for (unsigned int k = 0; k < 4; ++k)
                best.weights[k] = w[k];
            }
        }
      return best;
    }
  } // namespace BodyContact
} // namespace softgrain
