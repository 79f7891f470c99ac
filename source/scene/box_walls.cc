#include <softgrain/scene/box_walls.h>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  BoxWalls::BoxWalls(const WallParameters &parameters,
                     const double          x_min,
                     const double          x_max,
                     const double          y_min,
                     const double          y_max)
      : box(4)
  {
    // the plane n . x = s: left and bottom s = x_min, y_min; right and top s = -x_max,
    // -y_max
    const char  *names[4]      = {"left", "right", "bottom", "top"};
    const double normals[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    const double positions[4]  = {x_min, -x_max, y_min, -y_max};
    for (unsigned int w = 0; w < 4; ++w)
      {
        box[w].name      = names[w];
        box[w].normal[0] = normals[w][0];
        box[w].normal[1] = normals[w][1];
        box[w].position  = positions[w];
        box[w].mode      = parameters.mode;
        box[w].mass      = parameters.mass;
        box[w].friction  = parameters.friction;
        box[w].speed     = parameters.speed;
      }
    update_lengths();
  }

  void
  BoxWalls::update_lengths()
  {
    if (unit_lengths)
      {
        for (auto &wall : box)
          wall.length = 1.0;
        return;
      }
    box[0].length = box[1].length = height();
    box[2].length = box[3].length = width();
  }

  void
  BoxWalls::use_unit_lengths()
  {
    unit_lengths = true;
    update_lengths();
  }

  void
  BoxWalls::set_pressure(const double pressure)
  {
    for (auto &wall : box)
      wall.pressure = pressure;
  }

  bool
  BoxWalls::pressure_controlled() const
  {
    return std::any_of(box.begin(), box.end(), [](const RigidWall &wall) {
      return wall.mode == RigidWall::Mode::pressure;
    });
  }

  double
  BoxWalls::contact_pressure(const std::vector<double> &contact_forces) const
  {
    double pressure = 0;
    for (unsigned int w = 0; w < 4; ++w)
      pressure += contact_forces[w] / box[w].length / 4;
    return pressure;
  }

  double
  BoxWalls::force_imbalance(const std::vector<double> &contact_forces) const
  {
    double imbalance = 0;
    for (unsigned int w = 0; w < 4; ++w)
      if (box[w].mode == RigidWall::Mode::pressure)
        imbalance = std::max(imbalance,
                             std::abs(contact_forces[w] - box[w].applied_force()) /
                                 box[w].applied_force());
    return imbalance;
  }
} // namespace softgrain
