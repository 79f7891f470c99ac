#pragma once

#include <optional>

namespace softgrain
{
  /// The limit of a quantity from its values on three meshes, each with half the
  /// mesh size of the one before: with q_h = q + C h^p, the observed order
  /// p = log2((q_1 - q_2) / (q_2 - q_3)) and the limit q_3 - (q_2 - q_3) / (2^p - 1).
  struct RichardsonExtrapolation
  {
    double order = 0; ///< observed order p [-]
    double limit = 0; ///< extrapolated value (the quantity's unit)
  };

  /// Nothing when the three values do not converge monotonically (the two
  /// differences of one sign, the second the smaller), or at an observed order below
  /// 0.5: the differences hardly shrink, the values are not in their asymptotic range,
  /// and 1 / (2^p - 1) would multiply the last difference into a meaningless limit.
  std::optional<RichardsonExtrapolation>
  richardson_extrapolation(double coarse, double middle, double fine);
} // namespace softgrain
