#include <softgrain/analysis/contact_edge.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace softgrain
{
  double
  contact_edge_angle(const BoundaryCurve                 &curve,
                     const std::vector<dealii::Point<2>> &x,
                     const std::vector<RigidWall>        &walls,
                     const std::vector<unsigned int>     &loaded_walls)
  {
    double       sum   = 0;
    unsigned int edges = 0;
    for (unsigned int w = 0; w < walls.size(); ++w)
      {
        const RigidWall &wall  = walls[w];
        const double     omega = std::atan2(-wall.normal[1], -wall.normal[0]);
        for (const int side : {-1, 1})
          {
            // (angle from the touching point, gap) of this side's free nodes
            double                                 s_loaded = -1;
            std::vector<std::pair<double, double>> free;
            for (unsigned int a = 0; a < curve.n_nodes(); ++a)
              {
                const dealii::Point<2> &X = curve.reference_position(a);
                const double            delta =
                    std::remainder(std::atan2(X[1], X[0]) - omega, 2 * M_PI);
                if (side * delta < 0 || std::abs(delta) > M_PI / 4)
                  continue;
                if (loaded_walls[a] & (1u << w))
                  s_loaded = std::max(s_loaded, std::abs(delta));
                else
                  free.emplace_back(std::abs(delta), wall.gap(x[a]));
              }
            if (s_loaded < 0)
              continue;
            std::sort(free.begin(), free.end());
            const auto first = std::find_if(free.begin(), free.end(), [&](auto &f) {
              return f.first > s_loaded;
            });
            if (free.end() - first < 2 || !(first->second > 0) ||
                !(first[1].second > first->second))
              continue;
            const double rho = std::pow(first->second / first[1].second, 2.0 / 3.0);
            const double s   = (first->first - rho * first[1].first) / (1 - rho);
            sum += std::clamp(s, s_loaded, first->first);
            ++edges;
          }
      }
    return edges > 0 ? sum / edges : 0;
  }
} // namespace softgrain
