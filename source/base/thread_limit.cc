#include <softgrain/base/thread_limit.h>

#include <deal.II/base/multithread_info.h>

namespace softgrain
{
  void
  ThreadLimit::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Parallel");
    prm.declare_entry("Threads",
                      "0",
                      Patterns::Integer(0, 1024),
                      "Threads for the per-body work of the contact scenes and for "
                      "deal.II's own (0: all cores); results do not depend on it [-].");
    prm.leave_subsection();
  }

  void
  ThreadLimit::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Parallel");
    threads = prm.get_integer("Threads");
    prm.leave_subsection();
  }

  void
  ThreadLimit::apply() const
  {
    dealii::MultithreadInfo::set_thread_limit(
        threads == 0 ? dealii::numbers::invalid_unsigned_int : threads);
  }
} // namespace softgrain
