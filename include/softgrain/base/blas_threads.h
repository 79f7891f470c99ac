#pragma once

namespace softgrain
{
  /// Makes the numeric libraries behind the contact solvers single-threaded: OpenBLAS
  /// (Debian's default BLAS, behind CHOLMOD's supernodal factorisation), once per
  /// process, and OpenMP's regions on the calling thread (CHOLMOD's own loops).
  /// softgrain runs its parallel work over bodies (TBB) and calls these libraries from
  /// one thread between those phases. OpenBLAS's own threads then only spun in
  /// sched_yield after each call, on the cores that TBB needs next (the frictionless
  /// active set of bench_contact took 0.20-0.29 s with two OpenBLAS threads and 0.17 s
  /// with one). Debian's CHOLMOD (SuiteSparse 5.12) fills and assembles each supernode
  /// in OpenMP loops of a fixed 4 threads whatever OMP_NUM_THREADS says; on 2 cores
  /// their start-ups and barriers (libgomp, futex) were ~25 % of a dense solve of the
  /// N_p = 1500 run (doc/benchmarks.md, "CHOLMOD's OpenMP loops"). With no active
  /// level (omp_set_max_active_levels(0)) every region runs on one thread. A no-op
  /// for a BLAS or OpenMP runtime without these functions.
  void
  use_single_threaded_numerics();
} // namespace softgrain
