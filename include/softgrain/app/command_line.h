#pragma once

#include <iosfwd>

namespace softgrain
{
  /// What `softgrain ARGS` does, with its exit status: run a parameter file
  /// (0 done, 1 failed, 2 bad input), `--check FILE.prm` (read the file and build its
  /// scene without running it: 0 valid, 2 bad input), `--print-parameters`,
  /// `--solve-fc2d FILE.dat [options]` and `--solve-contact-problems FILE...`; a run,
  /// `--check` and `--resume` take `--write-contact-problems N [--from-level L]`.
  /// Messages go to @p out and @p err; nothing is written to the output directory before
  /// the input is known to be good. MPI must be initialised where command_builds_scene()
  /// (main does it), so that tests can call this in-process.
  int
  command_line(int argc, const char *const *argv, std::ostream &out, std::ostream &err);

  /// Whether the command builds a scene (a run, `--check`, `--resume`), whose bodies'
  /// Trilinos objects need MPI. `--print-parameters`, `--solve-fc2d` and the usage
  /// message do not: main initialises MPI only where this is true (OpenMPI's start-up
  /// was half of a trivial command's wall time, doc/benchmarks.md).
  bool
  command_builds_scene(int argc, const char *const *argv);
} // namespace softgrain
