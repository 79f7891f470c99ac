#pragma once

#include <deal.II/base/point.h>

#include <vector>

namespace softgrain
{
  using dealii::Point;

  struct Disk
  {
    Point<2> centre;
    double   diameter = 1;
  };

  /// Geometric deposition of disks in the box [0, width] x [0, infinity): disks are
  /// placed one after the other, each at the lowest position where it touches the floor
  /// or a side wall or a placed disk (two supports, no overlap), ties broken by the
  /// smaller x (a "geometric rain", as in LMGC90's deposit). A cell grid keeps the
  /// search local: O(N) candidates per disk. Deterministic for given diameters.
  std::vector<Disk>
  deposit_disks(const std::vector<double> &diameters, double width);

  /// Diameters uniform in [d_min, ratio d_min] scaled to mean 1 exactly, from a
  /// reproducible generator seeded with @p seed (std::mt19937_64; the uniform variate is
  /// built from it directly, so the sequence is the same on every platform).
  std::vector<double>
  random_diameters(unsigned int n, double ratio, unsigned long seed);
} // namespace softgrain
