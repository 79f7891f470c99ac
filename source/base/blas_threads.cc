#include <softgrain/base/blas_threads.h>

#include <dlfcn.h>

namespace softgrain
{
  void
  use_single_threaded_numerics()
  {
    using SetThreads = void (*)(int);
    static const SetThreads set_active_levels = []() {
      // looked up at run time: the BLAS behind libblas.so.3 is chosen by the system
      // (update-alternatives), and only OpenBLAS has this function
      if (const auto set = reinterpret_cast<SetThreads>(
              dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
        set(1);
      // libgomp is CHOLMOD's dependency, not ours: looked up at run time too
      return reinterpret_cast<SetThreads>(
          dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
    }();
    // OpenMP's limit belongs to the calling thread: set on every call
    if (set_active_levels)
      set_active_levels(0);
  }
} // namespace softgrain
