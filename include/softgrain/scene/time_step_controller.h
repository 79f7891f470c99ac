#pragma once

#include <deal.II/base/parameter_handler.h>

namespace softgrain
{
  /// The time step of a contact scene's levels: it grows after every accepted step up
  /// to a cap, and a failed step is retried with a shorter one. A cut lowers the cap
  /// to a fraction of the step that failed (the compressive geometric stiffness grows
  /// with P, so a step that failed is not soon tried again); after 'Cap regrowth
  /// steps' accepted steps in a row the cap grows back towards 'Time step' (most cuts
  /// are one contact solve that missed its tolerance, and a cap that only falls left
  /// later levels at a tenth of the step). Each cut doubles that interval for the rest
  /// of the level: a cap raised back every 20 steps to an h that fails again made a
  /// periodic orbit of a packing (9 disks at P/E = 0.3: a cut every 20 steps, each
  /// throwing the box by 4e-4 d, for 5000 steps).
  class TimeStepController
  {
  public:
    /// subsection "Time step control"
    struct Parameters
    {
      double       time_step          = 2;
      double       min_time_step      = 1e-6;
      double       growth_factor      = 1.5;
      double       cut_factor         = 0.5;
      double       cap_factor         = 0.75;
      unsigned int cap_regrowth_steps = 20; ///< 0: the cap never grows back

      static void
      declare(dealii::ParameterHandler &prm);
      void
      parse(dealii::ParameterHandler &prm);
    };

    /// The regrowth interval doubles at most this many times in a level.
    static constexpr unsigned int max_interval_doublings = 8;

    explicit TimeStepController(const Parameters &parameters);

    /// The step to try next [s].
    double
    step() const
    {
      return h;
    }
    /// The largest step, 'Time step' [s].
    double
    nominal_step() const
    {
      return settings.time_step;
    }
    /// A new level: the regrowth interval starts again from 'Cap regrowth steps'.
    void
    start_level();
    /// The step of length step() was accepted: the cap may grow, then the step.
    void
    accepted();
    /// The step of length step() failed: the cap falls, the step is cut. False if the
    /// new step is below 'Minimum time step'.
    bool
    cut();

    /// the state (checkpoints); the parameters come from the prm file
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &h &h_cap &accepted_in_a_row &growth_interval;
    }

  private:
    Parameters   settings;
    double       h, h_cap;
    unsigned int accepted_in_a_row = 0, growth_interval;
  };
} // namespace softgrain
