#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <string>

namespace softgrain
{
  using dealii::Point;
  using dealii::Tensor;

  /// A rigid straight wall {x : n . x = s} with inward unit normal n and one
  /// translational degree of freedom, its position s along n (moving inwards increases
  /// s). Modes: fixed; velocity (s moves at a prescribed speed towards a target and
  /// stops there: displacement control); pressure (applied force P x current length,
  /// pushing inwards, with the wall's own inertia).
  struct RigidWall
  {
    enum class Mode
    {
      fixed,
      velocity,
      pressure
    };

    std::string  name;
    Tensor<1, 2> normal;
    double       position = 0; ///< s [m]
    double       velocity = 0; ///< ds/dt [m/s]
    Mode         mode     = Mode::fixed;
    double       mass     = 1; ///< per unit thickness [kg/m]
    double       friction = 0; ///< Coulomb coefficient against the bodies [-]
    double       pressure = 0; ///< applied pressure in pressure mode [Pa]
    double       length   = 1; ///< current length (set by the scene) [m]
    double       target   = 0; ///< target position in velocity mode [m]
    double       speed    = 0; ///< speed towards the target in velocity mode [m/s]

    /// Signed distance of @p x from the wall, positive on the inner side.
    double
    gap(const Point<2> &x) const
    {
      return normal * x - position;
    }

    /// The unit tangent (normal rotated by +90 degrees).
    Tensor<1, 2>
    tangent() const
    {
      Tensor<1, 2> t;
      t[0] = -normal[1];
      t[1] = normal[0];
      return t;
    }

    /// Force pushing the wall inwards (pressure mode), per unit thickness [N/m].
    double
    applied_force() const
    {
      return mode == Mode::pressure ? pressure * length : 0.0;
    }

    /// Velocity mode: the velocity that brings the wall to its target without passing
    /// it during a step of length @p h.
    double
    prescribed_velocity(double h) const;

    /// all of it (checkpoints)
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &name &normal &position &velocity &mode &mass &friction &pressure &length &target
          &speed;
    }
  };

  /// The prm subsection "Walls": mode, mass, friction and speed shared by the four
  /// walls of a box.
  struct WallParameters
  {
    RigidWall::Mode mode     = RigidWall::Mode::pressure;
    double          mass     = 1e-2;
    double          friction = 0;
    double          speed    = 0.01;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };
} // namespace softgrain
