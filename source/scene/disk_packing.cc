#include <softgrain/base/exceptions.h>
#include <softgrain/scene/disk_packing.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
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

namespace softgrain
{
  void
  SampleParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Sample");
    prm.declare_entry("Number of particles",
                      "64",
                      Patterns::Integer(2, 100000),
                      "N_p, the number of disks [-].");
    prm.declare_entry("Diameter ratio",
                      "1.5",
                      Patterns::Double(1, 3),
                      "d_max / d_min; diameters uniform in [d_min, ratio d_min], scaled "
                      "to a mean of exactly 1 [-].");
    prm.declare_entry(
        "Initial solid fraction",
        "0.7",
        Patterns::Double(0.05, 0.9),
        "Sets the square box: side^2 = total disk area / this. The disks are "
        "deposited geometrically from the bottom (each at the lowest place touching "
        "two supports); a fraction whose deposit does not fit in the box is an error "
        "[-].");
    prm.declare_entry("Random seed",
                      "1",
                      Patterns::Integer(0, 2147483647),
                      "Seed of the diameters (mt19937_64); same seed, same sample [-].");
    prm.leave_subsection();
  }

  void
  SampleParameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Sample");
    n_particles    = prm.get_integer("Number of particles");
    diameter_ratio = prm.get_double("Diameter ratio");
    initial_phi    = prm.get_double("Initial solid fraction");
    seed           = prm.get_integer("Random seed");
    prm.leave_subsection();
  }

  Sample
  make_sample(const SampleParameters &parameters)
  {
    const auto diameters = random_diameters(
        parameters.n_particles, parameters.diameter_ratio, parameters.seed);
    double area = 0;
    for (const double d : diameters)
      area += M_PI * d * d / 4;
    Sample sample;
    sample.side  = std::sqrt(area / parameters.initial_phi);
    sample.d_min = *std::min_element(diameters.begin(), diameters.end());
    sample.disks = deposit_disks(diameters, sample.side);
    double top   = 0;
    for (const auto &disk : sample.disks)
      {
        top = std::max(top, disk.centre[1] + 0.5 * disk.diameter);
        sample.mean_diameter += disk.diameter / sample.disks.size();
      }
    if (sample.disks.size() != diameters.size() || top > sample.side)
      {
        std::ostringstream message;
        message << "parameter 'Sample/Initial solid fraction' = "
                << parameters.initial_phi
                << " cannot be placed: the geometric deposit of "
                << parameters.n_particles << " disks reaches a height of " << top
                << " in a square box of side " << sample.side
                << " (the deposit itself reaches phi ~0.8; lower the fraction)";
        throw InputError(message.str());
      }
    return sample;
  }
} // namespace softgrain
