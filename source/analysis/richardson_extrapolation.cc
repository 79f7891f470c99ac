#include <softgrain/analysis/richardson_extrapolation.h>

#include <cmath>

namespace softgrain
{
  std::optional<RichardsonExtrapolation>
  richardson_extrapolation(const double coarse, const double middle, const double fine)
  {
    const double d1 = coarse - middle, d2 = middle - fine;
    if (!(d1 * d2 > 0) || !(std::abs(d2) < std::abs(d1)))
      return std::nullopt;
    const double ratio = d1 / d2;
    if (ratio < std::sqrt(2.0))
      return std::nullopt;
    RichardsonExtrapolation result;
    result.order = std::log2(ratio);
    result.limit = fine - d2 / (ratio - 1);
    return result;
  }
} // namespace softgrain
