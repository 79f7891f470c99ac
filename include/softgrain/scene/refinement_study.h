#pragma once

#include <softgrain/io/csv_table.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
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

    /// the empty convergence.csv: degree, refinement, cells, dofs, the errors
    /// (error_L2, error_H1, error_quantity), newton_iterations, the times, then a
    /// scene's @p extra_columns
    static CsvTable
    convergence_table(const std::vector<std::string> &extra_columns = {});
  };
} // namespace softgrain
