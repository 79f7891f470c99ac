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
      prm.leave_subsection();
    }

    void
    Parameters::parse(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Body contact");
      friction   = prm.get_double("Friction coefficient");
      two_passes = prm.get_bool("Two passes");
      prm.leave_subsection();
    }

    Projection
    project_on_polygon(const Point<2> &x, const std::vector<Point<2>> &polygon)
    {
      Projection best;
      double     best_distance = std::numeric_limits<double>::max();
      const auto n             = polygon.size();
      for (unsigned int s = 0; s < n; ++s)
        {
          const Point<2>    &a  = polygon[s];
          const Tensor<1, 2> d  = polygon[(s + 1) % n] - a;
          const double       l2 = d * d;
          if (l2 == 0)
            continue;
          const double xi       = std::clamp(((x - a) * d) / l2, 0.0, 1.0);
          const double distance = (x - (a + xi * d)).norm_square();
          if (distance < best_distance)
            {
              best_distance  = distance;
              best.segment   = s;
              best.xi        = xi;
              const double l = std::sqrt(l2);
              best.normal[0] = d[1] / l;
              best.normal[1] = -d[0] / l;
              best.gap       = best.normal * (x - a);
            }
        }
      return best;
    }
  } // namespace BodyContact
} // namespace softgrain
