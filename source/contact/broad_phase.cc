#include <softgrain/contact/broad_phase.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace softgrain
{
  std::vector<std::pair<unsigned int, unsigned int>>
  overlapping_pairs(const std::vector<dealii::BoundingBox<2>> &boxes, const double margin)
  {
    std::vector<std::pair<unsigned int, unsigned int>> pairs;
    if (boxes.size() < 2)
      return pairs;
    double           cell = 0;
    dealii::Point<2> origin(boxes[0].get_boundary_points().first);
    for (const auto &box : boxes)
      {
        const auto &[lo, hi] = box.get_boundary_points();
        cell = std::max({cell, hi[0] - lo[0] + 2 * margin, hi[1] - lo[1] + 2 * margin});
        for (unsigned int d = 0; d < 2; ++d)
          origin[d] = std::min(origin[d], lo[d] - margin);
      }
    auto index = [&](const double x, const unsigned int d) {
      return static_cast<long>(std::floor((x - origin[d]) / cell));
    };
    // bin by the lower corner of the inflated box
    std::unordered_map<long long, std::vector<unsigned int>> grid;
    auto key = [](const long i, const long j) {
      return (static_cast<long long>(i) << 32) ^ static_cast<long long>(j & 0xffffffff);
    };
    std::vector<std::pair<long, long>> bin(boxes.size());
    for (unsigned int b = 0; b < boxes.size(); ++b)
      {
        const auto &lo = boxes[b].get_boundary_points().first;
        bin[b]         = {index(lo[0] - margin, 0), index(lo[1] - margin, 1)};
        grid[key(bin[b].first, bin[b].second)].push_back(b);
      }
    auto overlap = [&](const unsigned int a, const unsigned int b) {
      const auto &[lo_a, hi_a] = boxes[a].get_boundary_points();
      const auto &[lo_b, hi_b] = boxes[b].get_boundary_points();
      for (unsigned int d = 0; d < 2; ++d)
        if (lo_a[d] - margin > hi_b[d] + margin || lo_b[d] - margin > hi_a[d] + margin)
          return false;
      return true;
    };
    for (unsigned int a = 0; a < boxes.size(); ++a)
      for (long di = -1; di <= 1; ++di)
        for (long dj = -1; dj <= 1; ++dj)
          {
            const auto it = grid.find(key(bin[a].first + di, bin[a].second + dj));
            if (it == grid.end())
              continue;
            for (const unsigned int b : it->second)
              if (b > a && overlap(a, b))
                pairs.emplace_back(a, b);
          }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
  }
} // namespace softgrain
