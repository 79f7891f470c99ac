#pragma once

#include <iosfwd>

namespace softgrain
{
  /// `softgrain --solve-fc2d FILE.dat [--tolerance T] [--max-iterations N]
  /// [--relaxation W] [--method nlgs|active-set] [--output FILE.csv]`: solve a Siconos
  /// fc2d problem and print one line of results (and r, u into the CSV file). Returns
  /// the exit status: 0 converged, 1 not converged or failed, 2 bad input (the message
  /// on @p err). Nothing here needs deal.II, MPI or a scene: the front end of the
  /// `softgrain` executable runs it without loading them (doc/design.md, "Two
  /// executables, one command").
  int
  fc2d_command(int argc, const char *const *argv, std::ostream &out, std::ostream &err);
} // namespace softgrain
