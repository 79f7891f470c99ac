#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_helpers.h>
#include <softgrain/scene/pressure_programme.h>

#include <string>

#include <cmath>

namespace softgrain
{
  void
  PressureProgramme::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Pressure programme");
    prm.declare_entry(
        "Levels",
        "",
        Patterns::Anything(),
        "Comma-separated P/E levels [-]; empty: the log-spaced range below.");
    prm.declare_entry(
        "Minimum P over E", "1e-4", Patterns::Double(1e-12, 10), "First P/E [-].");
    prm.declare_entry(
        "Maximum P over E", "0.5", Patterns::Double(1e-12, 10), "Last P/E [-].");
    prm.declare_entry("Number of levels",
                      "30",
                      Patterns::Integer(1, 100000),
                      "Log-spaced levels from the minimum to the maximum [-].");
    prm.leave_subsection();
  }

  void
  PressureProgramme::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Pressure programme");
    const std::string list = prm.get("Levels");
    levels.clear();
    if (!list.empty())
      levels = parse_double_list(list, "Pressure programme/Levels", 1e-12, 10);
    else
      {
        const double       low  = prm.get_double("Minimum P over E");
        const double       high = prm.get_double("Maximum P over E");
        const unsigned int n    = prm.get_integer("Number of levels");
        if (high < low)
          throw InputError(
              "parameter 'Pressure programme/Minimum P over E' = " + std::to_string(low) +
              " is above 'Pressure programme/Maximum P over E' = " +
              std::to_string(high));
        for (unsigned int i = 0; i < n; ++i)
          levels.push_back(n == 1 ? low
                                  : low * std::pow(high / low, double(i) / (n - 1)));
      }
    for (std::size_t i = 1; i < levels.size(); ++i)
      if (levels[i] <= levels[i - 1])
        throw InputError("Pressure programme/Levels must increase");
    prm.leave_subsection();
  }

} // namespace softgrain
