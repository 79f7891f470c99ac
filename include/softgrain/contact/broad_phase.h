#pragma once

#include <deal.II/base/bounding_box.h>

#include <utility>
#include <vector>

namespace softgrain
{
  /// Broad-phase contact detection on a uniform cell grid: the pairs (i < j) of boxes
  /// that overlap once each is inflated by @p margin. The cell size is the largest
  /// inflated box, so each box is binned by its lower corner and only the 3 x 3
  /// neighbouring cells are searched: the cost grows linearly with the number of boxes
  /// for boxes of similar size. Pairs come sorted, each once.
  std::vector<std::pair<unsigned int, unsigned int>>
  overlapping_pairs(const std::vector<dealii::BoundingBox<2>> &boxes, double margin);
} // namespace softgrain
