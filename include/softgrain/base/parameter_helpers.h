#pragma once

#include <string>
#include <vector>

namespace softgrain
{
  /// Parses a comma-separated list of integers from parameter @p name and checks each
  /// entry against [min, max]; throws InputError naming the parameter otherwise.
  std::vector<unsigned int>
  parse_unsigned_list(const std::string &text,
                      const std::string &name,
                      unsigned int       min,
                      unsigned int       max);

  /// Parses a comma-separated list of doubles from parameter @p name, each in [min, max].
  std::vector<double>
  parse_double_list(const std::string &text,
                    const std::string &name,
                    double             min,
                    double             max);
} // namespace softgrain

namespace softgrain
{
  /// Where a parameter that moved now lives: @p full_path "Subsection/Name" of an
  /// entry that deal.II found undeclared at @p where ("file:line"). Returns the
  /// message naming the new place, or an empty string if the entry did not move.
  std::string
  moved_parameter_message(const std::string &where, const std::string &full_path);
} // namespace softgrain
