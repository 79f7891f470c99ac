#include <softgrain/contact/rigid_wall.h>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  double
  RigidWall::prescribed_velocity(const double h) const
  {
    if (mode != Mode::velocity)
      return 0.0;
    const double remaining = target - position;
    return std::copysign(std::min(speed, std::abs(remaining) / h), remaining);
  }

  void
  WallParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Walls");
    prm.declare_entry("Mode",
                      "pressure",
                      Patterns::Selection("fixed|velocity|pressure"),
                      "fixed: walls do not move; velocity: walls move at 'Speed' to the "
                      "position of the target solid fraction (displacement control); "
                      "pressure: wall force = P x current wall length, P from the "
                      "pressure programme.");
    prm.declare_entry("Mass",
                      "0.01",
                      Patterns::Double(1e-12, 1e12),
                      "Mass of each wall per unit thickness [kg/m] (pressure mode).");
    prm.declare_entry("Friction coefficient",
                      "0",
                      Patterns::Double(0, 10),
                      "Coulomb friction between walls and bodies [-].");
    prm.declare_entry("Speed",
                      "0.01",
                      Patterns::Double(1e-12, 1e6),
                      "Wall speed in velocity mode [m/s].");
    prm.leave_subsection();
  }

  void
  WallParameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Walls");
    const std::string m = prm.get("Mode");
    mode                = m == "fixed"      ? RigidWall::Mode::fixed
                          : m == "velocity" ? RigidWall::Mode::velocity
                                            : RigidWall::Mode::pressure;
    mass                = prm.get_double("Mass");
    friction            = prm.get_double("Friction coefficient");
    speed               = prm.get_double("Speed");
    prm.leave_subsection();
  }
} // namespace softgrain
