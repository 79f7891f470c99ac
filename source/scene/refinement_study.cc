#include <softgrain/base/parameter_helpers.h>
#include <softgrain/scene/refinement_study.h>

namespace softgrain
{
  void
  RefinementStudy::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Refinement study");
    prm.declare_entry("Enabled",
                      "false",
                      Patterns::Bool(),
                      "Run every (degree, refinement) pair and write convergence.csv "
                      "instead of a single run.");
    prm.declare_entry("Degrees",
                      "1,2,3,4",
                      Patterns::List(Patterns::Integer(1, 4)),
                      "Element degrees k of the study [-].");
    prm.declare_entry("Refinements",
                      "0,1,2,3",
                      Patterns::List(Patterns::Integer(0, 10)),
                      "Refinement levels of the study [-], for every degree.");
    prm.leave_subsection();
  }

  void
  RefinementStudy::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Refinement study");
    const bool enabled = prm.get_bool("Enabled");
    const auto degrees =
        parse_unsigned_list(prm.get("Degrees"), "Refinement study/Degrees", 1, 4);
    const auto refinements = parse_unsigned_list(
        prm.get("Refinements"), "Refinement study/Refinements", 0, 10);
    prm.leave_subsection();
    cases.clear();
    if (enabled)
      for (const unsigned int k : degrees)
        for (const unsigned int r : refinements)
          cases.emplace_back(k, r);
  }

  CsvTable
  RefinementStudy::convergence_table(const std::vector<std::string> &extra_columns)
  {
    std::vector<std::string> columns = {"degree",
                                        "refinement",
                                        "cells",
                                        "dofs",
                                        "error_L2",
                                        "error_H1",
                                        "error_quantity",
                                        "newton_iterations",
                                        "assembly_seconds",
                                        "solve_seconds",
                                        "total_seconds"};
    columns.insert(columns.end(), extra_columns.begin(), extra_columns.end());
    return CsvTable(columns);
  }
} // namespace softgrain
