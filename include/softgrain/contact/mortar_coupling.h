#pragma once

#include <softgrain/contact/boundary_curve.h>

#include <utility>
#include <vector>

namespace softgrain
{
  /// The mortar (segment-to-segment) constraint of one slave node a against the
  /// curved boundary of another body: with the multiplier shape function psi_a = N_a
  /// on the slave faces of node a and the closest point x_m(X) of the master curve
  /// to each slave point x_s(X), the weighted gap
  ///   g_a = int psi_a n_m . (x_s - x_m) dS / s_a,   s_a = |int psi_a n_m dS|,
  ///       = sum_b d_ab . x_b - sum_c m_ac . x_c,
  /// d_ab = int psi_a N_b n_m dS / s_a (slave), m_ac = int psi_a N_c(x_m) n_m dS / s_a
  /// (master), with n_m the master normal under each point. The multiplier of the row
  /// acts along these pointwise normals, so a uniform multiplier is a uniform
  /// pressure on the curve itself, and its resultant is r_n n_a + r_t t_a along the
  /// averaged normal n_a = int psi_a n_m dS / s_a. The integrals run over the points
  /// of the slave faces that face the master (facing_cosine), split where the closest
  /// master face changes (the projections of the master vertices on the slave face).
  /// Where the two sides' curves coincide and the master parameter is affine in the
  /// slave's, each piece is a polynomial that Gauss integrates exactly: a uniform
  /// pressure passes a non-matching interface to round-off, straight or curved (the
  /// contact patch tests).
  struct MortarRow
  {
    /// A slave point takes part where its normal and the master's at its closest
    /// point are more than 120 degrees apart (n_s . n_m < -1/2): facing surfaces.
    static constexpr double facing_cosine = 0.5;
    Tensor<1, 2>            normal; ///< from the master to the slave: n_a
    /// wall rows: D_ab / w_a, sum 1 (the wall's normal is the same at every point)
    std::vector<std::pair<unsigned int, double>> slave;
    /// body rows: d_ab and m_ac, the pointwise-normal weights of the slave and
    /// master nodes (sum_b d_ab = sum_c m_ac = n_a)
    std::vector<std::pair<unsigned int, Tensor<1, 2>>> slave_normals, master_normals;
    double                                             gap = 0; ///< g_a [m] (body rows)
    /// wall rows: w_a = int psi_a dS, body rows: s_a, over the facing part [m];
    /// r / (h weight) is the nominal traction
    double weight = 0;
    /// whether no point of the node's faces faces the master (then it has no row)
    bool
    empty() const
    {
      return slave.empty() && slave_normals.empty();
    }
  };
  /// The row of node @p a against a wall of inward normal @p wall_normal: sum_b D_ab
  /// x_b / w_a over the node's faces that face the wall (chord normal . wall normal <
  /// -facing_cosine), whose gap against the plane is the weighted gap (exact: the
  /// gap is linear in x). Only the slave side and the weight are set.
  MortarRow
  mortar_wall_row(const BoundaryCurve         &curve,
                  const std::vector<Point<2>> &x,
                  unsigned int                 a,
                  const Tensor<1, 2>          &wall_normal);

  /// The row of slave node @p a of @p slave (positions @p xs) against the faces
  /// @p master_faces of @p master (positions @p xm): the faces its closest points may
  /// lie on.
  MortarRow
  mortar_row(const BoundaryCurve             &slave,
             const std::vector<Point<2>>     &xs,
             unsigned int                     a,
             const BoundaryCurve             &master,
             const std::vector<Point<2>>     &xm,
             const std::vector<unsigned int> &master_faces);
} // namespace softgrain
