#pragma once

#include <deal.II/base/parameter_handler.h>

#include <vector>

namespace softgrain
{
  /// subsection "Pressure programme": the P/E levels of a pressure-controlled
  /// compression, a list or a log-spaced range, strictly increasing.
  struct PressureProgramme
  {
    std::vector<double> levels;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };

} // namespace softgrain
