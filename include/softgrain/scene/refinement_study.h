#pragma once

#include <deal.II/base/parameter_handler.h>

#include <utility>
#include <vector>

namespace softgrain
{
  /// subsection "Refinement study": every (degree, refinement) pair of a scene run
  /// in turn, reported in convergence.csv as error against run time.
  struct RefinementStudy
  {
    /// the (degree k, refinement) pairs, degree by degree; empty if not enabled
    std::vector<std::pair<unsigned int, unsigned int>> cases;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);

    bool
    enabled() const
    {
      return !cases.empty();
    }
  };
} // namespace softgrain
