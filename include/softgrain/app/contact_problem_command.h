#pragma once

#include <iosfwd>

namespace softgrain
{
  /// `softgrain --solve-contact-problems FILE... [--active-set plain|proximal]
  /// [--tolerance T]`: solves contact problems that a run wrote
  /// (--write-contact-problems) again, each from its warm start with the run's solver
  /// settings (or those options), and prints one CSV row per file on @p out: the
  /// replay's sets, primal sets, factorisations, error and seconds beside the run's,
  /// the largest difference of the impulses from the run's answer over the largest
  /// impulse, and of the velocities over the largest |q_i| (redundant rows leave the
  /// impulses free, not the velocities), and the NLGS sweeps of both (frictional
  /// problems beyond the Newton method's size); the totals go to @p err. Returns 0 when every solve converged,
  /// 1 when one did not, 2 on bad input: an unknown option or a missing file (nothing
  /// is solved then), or a damaged file (after the rows of the files before it).
  int
  contact_problem_command(int                argc,
                          const char *const *argv,
                          std::ostream      &out,
                          std::ostream      &err);
} // namespace softgrain
