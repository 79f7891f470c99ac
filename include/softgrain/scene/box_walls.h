#pragma once

#include <softgrain/contact/rigid_wall.h>

#include <vector>

namespace softgrain
{
  /// Four rigid walls around a rectangular box, in this order: left (x = x_min),
  /// right (x = x_max), bottom (y = y_min), top (y = y_max), normals pointing inwards.
  /// Their mode, mass, friction and speed come from the subsection "Walls"; their
  /// lengths follow the box (the force of a pressure wall is P x its length).
  class BoxWalls
  {
  public:
    BoxWalls(const WallParameters &parameters,
             double                x_min,
             double                x_max,
             double                y_min,
             double                y_max);

    std::vector<RigidWall> &
    walls()
    {
      return box;
    }
    const std::vector<RigidWall> &
    walls() const
    {
      return box;
    }
    double
    width() const
    {
      return -(box[0].position + box[1].position);
    }
    double
    height() const
    {
      return -(box[2].position + box[3].position);
    }
    /// the walls' lengths: the box's sides, or 1 with unit lengths
    void
    update_lengths();
    /// Every wall's length stays 1: its force is the "pressure" per unit length
    /// (plates pushing a body).
    void
    use_unit_lengths();
    /// Sets the pressure of every wall [Pa] (only pressure walls feel it).
    void
    set_pressure(double pressure);
    /// Whether the box is loaded by pressure (some wall in pressure mode).
    bool
    pressure_controlled() const;

    /// The mean over the four walls of the contact force per length [Pa], given the
    /// walls' contact forces [N/m] (MoreauJeanIntegrator::wall_contact_forces()).
    double
    contact_pressure(const std::vector<double> &contact_forces) const;
    /// The largest |F_contact - F_applied| / F_applied over the pressure walls [-].
    double
    force_imbalance(const std::vector<double> &contact_forces) const;

  private:
    std::vector<RigidWall> box;
    bool                   unit_lengths = false;
  };
} // namespace softgrain
