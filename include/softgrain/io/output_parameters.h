#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace softgrain
{
  /// Where and what a run writes: the top-level "Output directory" and the
  /// subsection "Output".
  struct OutputParameters
  {
    std::string  directory         = "out";
    bool         write_vtu         = false;
    unsigned int progress_interval = 100;  ///< steps between progress lines, 0: none
    bool         overwrite         = true; ///< replace another run's files, or refuse
    bool         checkpoints       = true; ///< contact scenes: write checkpoints
    double checkpoint_interval     = 600;  ///< wall time between two, 0: levels' ends [s]

    /// the parameters as @p prm holds them
    static OutputParameters
    parsed(dealii::ParameterHandler &prm)
    {
      OutputParameters parameters;
      parameters.parse(prm);
      return parameters;
    }

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };
} // namespace softgrain
