#include <softgrain/base/blas_threads.h>

#include <dlfcn.h>

#include <mutex>

namespace softgrain
{
  void
  use_single_threaded_blas()
  {
    static std::once_flag once;
    std::call_once(once, []() {
      // looked up at run time: the BLAS behind libblas.so.3 is chosen by the system
      // (update-alternatives), and only OpenBLAS has this function
      using SetThreads = void (*)(int);
      if (const auto set = reinterpret_cast<SetThreads>(
              dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
        set(1);
    });
  }
} // namespace softgrain
