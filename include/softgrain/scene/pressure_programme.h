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

  /// subsection "Equilibrium": when a level is in equilibrium.
  struct EquilibriumCriterion
  {
    double       force_tolerance    = 1e-4;
    double       position_tolerance = 1e-9;
    unsigned int max_steps          = 500;
    unsigned int averaging_steps    = 1; ///< assembly: box change over this many steps
    /// assembly: |P_granular - P_walls| / P_walls at most this (0: not checked)
    double granular_tolerance = 0;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };
} // namespace softgrain
