#pragma once

#include <string>

namespace softgrain
{
  /// The value @p text of the command-line option @p name as a number in [low, high]
  /// (an integer if @p integer). Throws InputError naming the option and the range.
  double
  number_option(const std::string &name,
                const char        *text,
                double             low,
                double             high,
                bool               integer = false);
} // namespace softgrain
