#pragma once

namespace softgrain
{
  /// Makes OpenBLAS (Debian's default BLAS, behind CHOLMOD's supernodal factorisation)
  /// single-threaded, once per process. softgrain runs its parallel work over bodies
  /// (TBB) and calls BLAS from one thread between those phases; OpenBLAS's own threads
  /// then only spin in sched_yield after each call, on the cores that TBB needs next
  /// (the frictionless active set of bench_contact took 0.20-0.29 s with two OpenBLAS
  /// threads and 0.17 s with one). A no-op for another BLAS.
  void
  use_single_threaded_blas();
} // namespace softgrain
