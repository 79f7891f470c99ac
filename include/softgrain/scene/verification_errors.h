#pragma once

#include <softgrain/body/deformable_body.h>

namespace softgrain
{
  /// Displacement errors against an exact field: absolute L2 norm and H1 seminorm, and
  /// both relative to the exact field's norms.
  struct DisplacementErrors
  {
    double L2          = 0;
    double H1          = 0;
    double relative_L2 = 0;
    double relative_H1 = 0;
  };

  DisplacementErrors
  displacement_errors(const DeformableBody<2> &body, const Function<2> &exact);
} // namespace softgrain
