#pragma once

#include <deal.II/base/parameter_handler.h>

namespace softgrain
{
  /// subsection "Parallel": how many threads the per-body work and deal.II's
  /// assembly may use. Results do not depend on it.
  struct ThreadLimit
  {
    unsigned int threads = 0; ///< 0: all cores

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
    /// sets deal.II's (TBB's) thread limit
    void
    apply() const;
  };
} // namespace softgrain
