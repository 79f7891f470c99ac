#pragma once

#include <deal.II/base/parameter_handler.h>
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

  /// subsection "Sample": a polydisperse sample of disks deposited in a square box.
  struct SampleParameters
  {
    unsigned int  n_particles    = 64;
    double        diameter_ratio = 1.5;
    double        initial_phi    = 0.7; ///< total disk area / box area
    unsigned long seed           = 1;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };

  /// The disks (random_diameters, deposit_disks) in the square box [0, side]^2.
  struct Sample
  {
    std::vector<Disk> disks;
    double            side = 0, d_min = 0, mean_diameter = 0;
  };
  /// Throws InputError if the deposit does not fit in the box.
  Sample
  make_sample(const SampleParameters &parameters);
} // namespace softgrain
