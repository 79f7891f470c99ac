#include <softgrain/analysis/granular_stress.h>

#include <cmath>
#include <map>

namespace softgrain
{
  GranularState
  granular_state(const std::vector<ContactForce> &contacts,
                 const std::vector<Point<2>>     &centroids,
                 const std::vector<double>       &radii,
                 const double                     volume,
                 const double                     mean_diameter,
                 const unsigned int               min_contacts)
  {
    GranularState state;
    const auto    n_p = centroids.size();
    // pair forces, as the force on the particle with the smaller index
    std::map<std::pair<unsigned int, unsigned int>, Tensor<1, 2>> pair_force;
    std::map<std::pair<unsigned int, int>, bool>                  wall_contact;
    for (const auto &c : contacts)
      {
        if (c.other < 0)
          {
            // wall: l from the contact point to the centroid
            const Tensor<1, 2> l = centroids[c.body] - c.point;
            for (unsigned int i = 0; i < 2; ++i)
              for (unsigned int j = 0; j < 2; ++j)
                state.sigma[i][j] += c.force[i] * l[j];
            wall_contact[{c.body, c.other}] = true;
            continue;
          }
        const unsigned int j = c.other;
        if (c.body < j)
          pair_force[{c.body, j}] += c.force;
        else
          pair_force[{j, c.body}] -= c.force;
      }
    std::vector<unsigned int> loaded(n_p, 0);
    for (const auto &entry : wall_contact)
      ++loaded[entry.first.first];
    double sum_fl = 0, sum_eps = 0, sum_l = 0;
    for (const auto &[pair, f] : pair_force)
      {
        const Tensor<1, 2> l = centroids[pair.first] - centroids[pair.second];
        for (unsigned int i = 0; i < 2; ++i)
          for (unsigned int j = 0; j < 2; ++j)
            state.sigma[i][j] += f[i] * l[j];
        // a pair whose contacts pull in sum carries no force
        if (f * l <= 0)
          continue;
        ++state.pairs;
        ++loaded[pair.first];
        ++loaded[pair.second];
        sum_fl += f * l;
        sum_l += l.norm();
        sum_eps += std::log(l.norm() / (radii[pair.first] + radii[pair.second]));
      }
    state.sigma /= volume;
    state.pressure = 0.5 * (state.sigma[0][0] + state.sigma[1][1]);
    state.Z        = n_p > 0 ? 2.0 * state.pairs / n_p : 0;
    if (state.pairs > 0)
      {
        state.sigma_l       = sum_fl / state.pairs / (mean_diameter * mean_diameter);
        state.eps_l         = sum_eps / state.pairs;
        state.branch_length = sum_l / state.pairs;
      }
    for (unsigned int p = 0; p < n_p; ++p)
      if (loaded[p] < min_contacts)
        ++state.rattlers;
    return state;
  }
} // namespace softgrain
