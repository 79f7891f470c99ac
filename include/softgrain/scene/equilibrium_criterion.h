#pragma once

#include <softgrain/scene/box_walls.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <deque>

namespace softgrain
{
  /// subsection "Equilibrium": when a stage of a pressure level is at rest. Tested after
  /// every accepted step (EquilibriumTest): the walls' forces balance and the walls have
  /// stopped (over the last 'Averaging steps' steps); then, at the level's own
  /// pressure, the granular pressure matches the walls'.
  struct EquilibriumCriterion
  {
    /// What must have stopped moving.
    enum class Motion
    {
      /// the box's width and height (the whole sample may drift between four pressure
      /// walls), their largest change over the window scaled to a step of length
      /// 'Time step control/Time step' (a rate: cut steps do not pass more easily)
      box_size_rate,
      /// each wall, its largest displacement over the window, not scaled
      wall_displacement
    };

    double       force_tolerance    = 1e-4;
    double       position_tolerance = 1e-9;
    Motion       motion             = Motion::box_size_rate;
    unsigned int averaging_steps    = 1;
    double       granular_tolerance = 0; ///< 0: not checked
    unsigned int max_steps          = 500;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };

  /// The equilibrium test of one stage of a level: fed the box after every accepted
  /// step, it says whether the walls balance their forces and are at rest.
  class EquilibriumTest
  {
  public:
    /// At the start of the stage; @p length_scale is d [m], @p time_step the nominal
    /// step of the rates [s].
    EquilibriumTest(const EquilibriumCriterion &criterion,
                    const BoxWalls             &walls,
                    double                      length_scale,
                    double                      time_step);

    /// After an accepted step of length @p h with the walls' contact forces
    /// @p contact_forces [N/m]: whether the walls balance and are at rest.
    bool
    walls_at_rest(const BoxWalls            &walls,
                  const std::vector<double> &contact_forces,
                  double                     h);

    /// the last step's force imbalance [-] (pressure walls: the largest relative
    /// mismatch; displacement control: the relative change of the walls' mean force)
    double
    imbalance() const
    {
      return force_imbalance;
    }
    /// the last step's motion, over d [-]
    double
    motion() const
    {
      return motion_over_d;
    }

    /// the state (checkpoints); the criterion comes from the prm file
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &history &previous_pressure &force_imbalance &motion_over_d;
    }

  private:
    /// the time since the stage began and the box at that time
    struct Record
    {
      double                time = 0, width = 0, height = 0;
      std::array<double, 4> positions{};

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &time &width &height &positions;
      }
    };

    const EquilibriumCriterion &criterion;
    double                      length_scale, time_step;
    std::deque<Record>          history; ///< the last averaging_steps + 1 records
    double                      previous_pressure = -1; ///< displacement control
    double                      force_imbalance = 0, motion_over_d = 0;
  };
} // namespace softgrain
