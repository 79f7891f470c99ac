#include <softgrain/scene/disk_packing.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <unordered_map>

namespace softgrain
{
  std::vector<double>
  random_diameters(const unsigned int n, const double ratio, const unsigned long seed)
  {
    std::mt19937_64     generator(seed);
    std::vector<double> d(n);
    double              mean = 0;
    for (auto &x : d)
      {
        // 53 random bits -> [0, 1): independent of the library's distributions
        const double u = (generator() >> 11) * (1.0 / 9007199254740992.0);
        x              = 1 + (ratio - 1) * u;
        mean += x / n;
      }
    for (auto &x : d)
      x /= mean;
    return d;
  }

  std::vector<Disk>
  deposit_disks(const std::vector<double> &diameters, const double width)
  {
    std::vector<Disk> placed;
    if (diameters.empty())
      return placed;
    const double d_max = *std::max_element(diameters.begin(), diameters.end());
    const double cell  = d_max;
    std::unordered_map<long long, std::vector<unsigned int>> grid;
    auto key = [](const long i, const long j) {
      return (static_cast<long long>(i) << 32) ^ static_cast<long long>(j & 0xffffffff);
    };
    auto bin = [&](const Point<2> &x) {
      return std::make_pair(static_cast<long>(std::floor(x[0] / cell)),
                            static_cast<long>(std::floor(x[1] / cell)));
    };
    // the placed disks within distance 2 d_max + r of x (a superset of any overlap)
    auto neighbours = [&](const Point<2> &x, const long reach) {
      std::vector<unsigned int> list;
      const auto [i0, j0] = bin(x);
      for (long i = i0 - reach; i <= i0 + reach; ++i)
        for (long j = j0 - reach; j <= j0 + reach; ++j)
          {
            const auto it = grid.find(key(i, j));
            if (it != grid.end())
              list.insert(list.end(), it->second.begin(), it->second.end());
          }
      return list;
    };
    const double tolerance = 1e-9;
    auto         fits      = [&](const Point<2> &x, const double r) {
      if (x[0] < r - tolerance || x[0] > width - r + tolerance || x[1] < r - tolerance)
        return false;
      for (const unsigned int k : neighbours(x, 2))
        {
          const double contact = r + 0.5 * placed[k].diameter;
          if (x.distance_square(placed[k].centre) <
              (contact - tolerance) * (contact - tolerance))
            return false;
        }
      return true;
    };
    // the lowest candidate of the surface: columns of the top disks

    for (const double d : diameters)
      {
        const double r = 0.5 * d;
        if (2 * r > width)
          return {}; // cannot place: reported by the caller
        std::vector<Point<2>> candidates = {Point<2>(r, r), Point<2>(width - r, r)};
        for (unsigned int k = 0; k < placed.size(); ++k)
          {
            const Point<2> &c = placed[k].centre;
            const double    R = r + 0.5 * placed[k].diameter;
            // on the floor next to k
            if (c[1] < R)
              {
                const double dx = std::sqrt(R * R - (c[1] - r) * (c[1] - r));
                candidates.emplace_back(c[0] - dx, r);
                candidates.emplace_back(c[0] + dx, r);
              }
            // against a side wall and k
            for (const double x : {r, width - r})
              if (std::abs(x - c[0]) <= R)
                candidates.emplace_back(
                    x, c[1] + std::sqrt(R * R - (x - c[0]) * (x - c[0])));
            // resting on k and a neighbour m
            for (const unsigned int m : neighbours(c, 2))
              if (m > k)
                {
                  const Point<2> &e  = placed[m].centre;
                  const double    Rm = r + 0.5 * placed[m].diameter;
                  const double    L  = c.distance(e);
                  if (L > R + Rm || L < std::abs(R - Rm) || L == 0)
                    continue;
                  const double   a   = (R * R - Rm * Rm + L * L) / (2 * L);
                  const double   y   = std::sqrt(std::max(R * R - a * a, 0.0));
                  const Point<2> mid = c + (a / L) * (e - c);
                  const Point<2> perp((e[1] - c[1]) / L, -(e[0] - c[0]) / L);
                  candidates.push_back(mid + y * perp);
                  candidates.push_back(Point<2>(mid - y * perp));
                }
          }
        std::sort(candidates.begin(),
                  candidates.end(),
                  [](const Point<2> &a, const Point<2> &b) {
                    return a[1] < b[1] || (a[1] == b[1] && a[0] < b[0]);
                  });
        bool done = false;
        for (const auto &x : candidates)
          if (fits(x, r))
            {
              placed.push_back({x, d});
              const auto [i, j] = bin(x);
              grid[key(i, j)].push_back(placed.size() - 1);
              done = true;
              break;
            }
        if (!done)
          return {};
      }
    return placed;
  }
} // namespace softgrain
