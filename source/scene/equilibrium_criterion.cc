#include <softgrain/scene/equilibrium_criterion.h>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  void
  EquilibriumCriterion::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Equilibrium");
    prm.declare_entry(
        "Force tolerance",
        "1e-4",
        Patterns::Double(1e-14, 1),
        "A stage of a level is in equilibrium when every pressure wall's contact force "
        "matches P x length to this relative tolerance (under displacement control: "
        "the walls' mean contact force changed by at most this fraction in the last "
        "step), and the walls are at rest (Motion measure) [-].");
    prm.declare_entry("Position tolerance",
                      "1e-9",
                      Patterns::Double(1e-16, 1),
                      "Walls at rest: the Motion measure at most this fraction of the "
                      "body size d [-].");
    prm.declare_entry(
        "Motion measure",
        "box size rate",
        Patterns::Selection("box size rate|wall displacement"),
        "What must be at rest. box size rate: the box's width and height (four pressure "
        "walls leave the whole sample free to drift), their largest change over the "
        "last 'Averaging steps' steps scaled to a step of length 'Time step control/"
        "Time step' (a rate: cut steps do not pass more easily). wall displacement: "
        "the largest displacement of any wall over the last 'Averaging steps' steps.");
    prm.declare_entry(
        "Averaging steps",
        "1",
        Patterns::Integer(1, 10000),
        "The motion is taken between now and this many accepted steps back, and a stage "
        "lasts at least this many steps. A light pressure wall jitters by about h^2 F / "
        "m_wall times the contact solver's tolerance per step without moving on "
        "average; a drift does not average out. 1: the last step [-].");
    prm.declare_entry(
        "Granular pressure tolerance",
        "0",
        Patterns::Double(0, 1),
        "At the level's own pressure, once the walls are in equilibrium: the pressure of "
        "the granular stress (Love-Weber, from the contact forces and branch vectors) "
        "must match the walls' to this relative tolerance. In a static state the two "
        "are equal; the walls can balance while the interior still rearranges (a 9 % "
        "mismatch at a level of N_p = 256 that passed the other tests). 0: not "
        "checked [-].");
    prm.declare_entry("Max steps per level",
                      "500",
                      Patterns::Integer(1, 10000000),
                      "Accepted time steps allowed per level before the run fails [-].");
    prm.leave_subsection();
  }

  void
  EquilibriumCriterion::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Equilibrium");
    force_tolerance    = prm.get_double("Force tolerance");
    position_tolerance = prm.get_double("Position tolerance");
    motion = prm.get("Motion measure") == "wall displacement" ? Motion::wall_displacement
                                                              : Motion::box_size_rate;
    averaging_steps    = prm.get_integer("Averaging steps");
    granular_tolerance = prm.get_double("Granular pressure tolerance");
    max_steps          = prm.get_integer("Max steps per level");
    prm.leave_subsection();
  }

  EquilibriumTest::EquilibriumTest(const EquilibriumCriterion &criterion_,
                                   const BoxWalls             &walls,
                                   const double                length_scale_,
                                   const double                time_step_)
      : criterion(criterion_)
      , length_scale(length_scale_)
      , time_step(time_step_)
  {
    Record start;
    start.width  = walls.width();
    start.height = walls.height();
    for (unsigned int w = 0; w < 4; ++w)
      start.positions[w] = walls.walls()[w].position;
    history.push_back(start);
  }

  bool
  EquilibriumTest::walls_at_rest(const BoxWalls            &walls,
                                 const std::vector<double> &contact_forces,
                                 const double               h)
  {
    Record now;
    now.time   = history.back().time + h;
    now.width  = walls.width();
    now.height = walls.height();
    for (unsigned int w = 0; w < 4; ++w)
      now.positions[w] = walls.walls()[w].position;
    history.push_back(now);
    if (history.size() > criterion.averaging_steps + 1)
      history.pop_front();
    const Record &then = history.front();
    bool          at_rest;
    if (criterion.motion == EquilibriumCriterion::Motion::box_size_rate)
      {
        const double moved = std::max(std::abs(now.width - then.width),
                                      std::abs(now.height - then.height)) *
                             time_step / (now.time - then.time);
        motion_over_d = moved / length_scale;
        at_rest       = moved <= criterion.position_tolerance * length_scale;
      }
    else
      {
        motion_over_d = 0;
        for (unsigned int w = 0; w < 4; ++w)
          motion_over_d =
              std::max(motion_over_d,
                       std::abs(now.positions[w] - then.positions[w]) / length_scale);
        at_rest = motion_over_d <= criterion.position_tolerance;
      }
    if (walls.pressure_controlled())
      force_imbalance = walls.force_imbalance(contact_forces);
    else
      {
        const double pressure = walls.contact_pressure(contact_forces);
        force_imbalance =
            previous_pressure > 0 ? std::abs(pressure - previous_pressure) / pressure : 1;
        previous_pressure = pressure;
      }
    return history.size() == criterion.averaging_steps + 1 && at_rest &&
           force_imbalance <= criterion.force_tolerance;
  }
} // namespace softgrain
