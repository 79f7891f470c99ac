#include <softgrain/base/exceptions.h>
#include <softgrain/scene/time_step_controller.h>

#include <algorithm>

namespace softgrain
{
  void
  TimeStepController::Parameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Time step control");
    prm.declare_entry("Time step",
                      "2",
                      Patterns::Double(1e-12, 1e12),
                      "Initial and largest time step h [s]. Keep (1 + h alpha) rho / h^2 "
                      "above the compressive geometric stiffness of the loaded body "
                      "(~P/d^2): beyond that the iteration matrix, and so W, become "
                      "indefinite and the contact problem has spurious solutions.");
    prm.declare_entry("Minimum time step",
                      "1e-6",
                      Patterns::Double(1e-15, 1e12),
                      "Smallest h before the run fails [s].");
    prm.declare_entry("Growth factor",
                      "1.5",
                      Patterns::Double(1, 10),
                      "After an accepted step h grows by this factor, up to the cap "
                      "[-].");
    prm.declare_entry("Cut factor",
                      "0.5",
                      Patterns::Double(0.01, 0.99),
                      "A failed step is retried with h times this factor [-].");
    prm.declare_entry("Cap factor",
                      "0.75",
                      Patterns::Double(0.01, 1),
                      "A failed step lowers the cap on h to this factor times the h "
                      "that failed; a regrowth raises it by its inverse [-].");
    prm.declare_entry("Cap regrowth steps",
                      "20",
                      Patterns::Integer(0, 1000000),
                      "Accepted steps in a row after which the cap on h grows back by "
                      "1 / Cap factor, up to Time step; each cut doubles this interval "
                      "for the rest of the level (up to 256 times). 0: the cap never "
                      "grows back [-].");
    prm.leave_subsection();
  }

  void
  TimeStepController::Parameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Time step control");
    time_step          = prm.get_double("Time step");
    min_time_step      = prm.get_double("Minimum time step");
    growth_factor      = prm.get_double("Growth factor");
    cut_factor         = prm.get_double("Cut factor");
    cap_factor         = prm.get_double("Cap factor");
    cap_regrowth_steps = prm.get_integer("Cap regrowth steps");
    prm.leave_subsection();
    if (min_time_step > time_step)
      throw InputError(
          "Time step control/Minimum time step must not exceed Time step control/Time "
          "step");
  }

  TimeStepController::TimeStepController(const Parameters &parameters)
      : settings(parameters)
      , h(parameters.time_step)
      , h_cap(parameters.time_step)
      , growth_interval(parameters.cap_regrowth_steps)
  {
  }

  void
  TimeStepController::start_level()
  {
    growth_interval = settings.cap_regrowth_steps;
  }

  void
  TimeStepController::accepted()
  {
    if (settings.cap_regrowth_steps > 0 && ++accepted_in_a_row % growth_interval == 0)
      h_cap = std::min(settings.time_step, h_cap / settings.cap_factor);
    h = std::min(h_cap, settings.growth_factor * h);
  }

  bool
  TimeStepController::cut()
  {
    h_cap             = std::min(h_cap, settings.cap_factor * h);
    accepted_in_a_row = 0;
    growth_interval   = std::min(2 * growth_interval,
                               settings.cap_regrowth_steps << max_interval_doublings);
    h *= settings.cut_factor;
    return h >= settings.min_time_step;
  }
} // namespace softgrain
