#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <vector>

namespace softgrain
{
  using dealii::Point;
  using dealii::Tensor;

  /// The force one contact transmits to particle @p body: from particle @p other, or
  /// from a wall (other < 0), applied at @p point.
  struct ContactForce
  {
    unsigned int body  = 0;
    int          other = -1;
    Tensor<1, 2> force;
    Point<2>     point;
  };

  /// What the paper measures on the contact network at one equilibrium state.
  struct GranularState
  {
    Tensor<2, 2> sigma; ///< sigma_ij = (1/V) sum_c f_i l_j, compression positive [Pa]
    double       pressure = 0; ///< (sigma_1 + sigma_2) / 2 = tr(sigma) / 2 [Pa]
    unsigned int pairs    = 0; ///< N_c: particle pairs with a non-zero force
    unsigned int rattlers = 0; ///< particles with fewer than min_contacts loaded contacts
    double       Z        = 0; ///< 2 N_c / N_p
    double       sigma_l  = 0; ///< <f . l> / d^2 over the pairs [Pa]
    double       eps_l    = 0; ///< <ln(|l| / (r_i + r_j))> over the pairs [-]
    double       branch_length = 0; ///< <|l|> over the pairs [m]

    /// all of it (checkpoints)
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &sigma &pressure &pairs &rattlers &Z &sigma_l &eps_l &branch_length;
    }
  };

  /// Sums the node contacts of each particle pair into one pair force, and forms the
  /// granular stress with the branch vectors l = x_i - x_j between current centroids
  /// (for a wall contact, l = x_i - contact point, which makes sigma the exact mean
  /// stress of the box in static equilibrium, so that P_granular = P_walls).
  /// @p radii are the reference radii (for eps_l), @p mean_diameter is d.
  GranularState
  granular_state(const std::vector<ContactForce> &contacts,
                 const std::vector<Point<2>>     &centroids,
                 const std::vector<double>       &radii,
                 double                           volume,
                 double                           mean_diameter,
                 unsigned int                     min_contacts);
} // namespace softgrain
