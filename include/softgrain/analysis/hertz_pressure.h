#pragma once

#include <softgrain/contact/boundary_curve.h>
#include <softgrain/material/neo_hookean_plane_strain.h>

#include <array>
#include <vector>

namespace softgrain
{
  /// Hertz's half-width for a plane-strain cylinder of radius @p R pressed by @p P per
  /// unit length: a^2 = 4 P R / (pi E*), E* = E / (1 - nu^2).
  double
  hertz_half_width(const NeoHookeanPlaneStrain &law, double P, double R);

  /// A discrete contact pressure against Hertz's p(x) = p0 sqrt(1 - x^2 / a^2),
  /// p0 = 2 P / (pi a).
  struct HertzPressure
  {
    double error      = 1; ///< relative L2 error over the plate [-]
    double half_width = 0; ///< from the second moment of the discrete pressure [m]
    /// at the nodes near the plate, by x: (x - centre, traction, Hertz's pressure)
    std::vector<std::array<double, 3>> profile;
  };

  /// The pressure sum_a traction_a psi_a (the multiplier field per reference length of
  /// the boundary @p curve at the node positions @p x, turned into a pressure per
  /// current length) on the plate below the body's mid-height, centred at @p centre,
  /// against Hertz's for the force @p P and half-width @p a.
  HertzPressure
  hertz_pressure(const BoundaryCurve         &curve,
                 const std::vector<Point<2>> &x,
                 const std::vector<double>   &traction,
                 double                       centre,
                 double                       P,
                 double                       a);
} // namespace softgrain
