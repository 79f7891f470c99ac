#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_helpers.h>
#include <softgrain/scene/pressure_programme.h>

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
          throw InputError("Pressure programme/Maximum P over E must not be below the "
                           "minimum");
        for (unsigned int i = 0; i < n; ++i)
          levels.push_back(n == 1 ? low
                                  : low * std::pow(high / low, double(i) / (n - 1)));
      }
    for (std::size_t i = 1; i < levels.size(); ++i)
      if (levels[i] <= levels[i - 1])
        throw InputError("Pressure programme/Levels must increase");
    prm.leave_subsection();
  }

  void
  EquilibriumCriterion::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Equilibrium");
    prm.declare_entry(
        "Force tolerance",
        "1e-4",
        Patterns::Double(1e-14, 1),
        "A level is in equilibrium when every pressure wall's contact force "
        "matches P x length to this relative tolerance ... [-]");
    prm.declare_entry("Position tolerance",
                      "1e-9",
                      Patterns::Double(1e-16, 1),
                      "... and in the last step no wall moved (single particle) / "
                      "neither box side changed (assembly, which may drift as a "
                      "whole; the change is scaled to a step of length 'Time "
                      "step', i.e. a rate) by more than this fraction of d [-].");
    prm.declare_entry(
        "Averaging steps",
        "1",
        Patterns::Integer(1, 10000),
        "Assembly: the box size change is taken between now and this many steps "
        "back (as a rate, and a stage of a level lasts at least this many steps). A "
        "light pressure wall jitters by about h^2 F / m_wall times the contact "
        "solver's tolerance per step without moving on average; a drift does not "
        "average out. 1: the last step only [-].");
    prm.declare_entry(
        "Granular pressure tolerance",
        "0",
        Patterns::Double(0, 1),
        "Assembly: ... and the pressure of the granular stress (Love-Weber, from the "
        "contact forces and branch vectors) matches the walls' to this relative "
        "tolerance. In a static state the two are equal; the walls can balance while "
        "the interior still rearranges (a 9 % mismatch at a level of N_p = 256 that "
        "passed the other tests). Checked once the others pass. 0: not checked [-].");
    prm.declare_entry("Max steps per level",
                      "500",
                      Patterns::Integer(1, 10000000),
                      "Time steps allowed per level before the run fails [-].");
    prm.leave_subsection();
  }

  void
  EquilibriumCriterion::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Equilibrium");
    force_tolerance    = prm.get_double("Force tolerance");
    position_tolerance = prm.get_double("Position tolerance");
    max_steps          = prm.get_integer("Max steps per level");
    averaging_steps    = prm.get_integer("Averaging steps");
    granular_tolerance = prm.get_double("Granular pressure tolerance");
    prm.leave_subsection();
  }
} // namespace softgrain
