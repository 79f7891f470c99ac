// Helpers shared by the benchmarks: peak memory and the N_p list argument.
#pragma once

#include <softgrain/solver/step_report.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace softgrain::bench
{
  /// peak resident memory of the process so far [MB] (VmHWM)
  inline double
  peak_memory_mb()
  {
    std::ifstream status("/proc/self/status");
    std::string   line;
    while (std::getline(status, line))
      if (line.rfind("VmHWM:", 0) == 0)
        return std::atof(line.substr(6).c_str()) / 1024.0;
    return 0;
  }

  /// "16,64,256" -> {16, 64, 256}
  inline std::vector<unsigned int>
  parse_sizes(const std::string &text)
  {
    std::vector<unsigned int> sizes;
    std::stringstream         list(text);
    std::string               item;
    while (std::getline(list, item, ','))
      sizes.push_back(std::atoi(item.c_str()));
    return sizes;
  }

  /// The shares [%] of assembly, factorisation, condensation (per-body work summed over
  /// bodies), detection and the contact solve in their sum, as columns of @p width
  inline std::string
  phase_shares(const StepWork &w, const int width)
  {
    const double parts[5] = {w.assembly_seconds,
                             w.factorisation_seconds,
                             w.condensation_seconds,
                             w.detection_seconds,
                             w.contact_seconds};
    const double sum      = parts[0] + parts[1] + parts[2] + parts[3] + parts[4];
    std::string  text;
    char         column[32];
    for (const double part : parts)
      {
        std::snprintf(column, sizeof(column), " %*.1f", width, 100 * part / sum);
        text += column;
      }
    return text;
  }
} // namespace softgrain::bench
