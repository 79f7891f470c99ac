#pragma once

#include <softgrain/contact/boundary_kinematics.h>
#include <softgrain/contact/contact_candidate.h>
#include <softgrain/contact/rigid_wall.h>

#include <deal.II/base/bounding_box.h>

#include <set>
#include <vector>

namespace softgrain
{
  /// The rows of `Contact discretisation/Method = points to curve` (doc/contact.md):
  /// each face's sample points against the other body's curved Q_k faces (closest
  /// point, master normal there) or against a wall, and the dip rows between two
  /// samples where the curves cross between them. ContactDetection's broad phase and
  /// reach decide which bodies and walls are searched.
  class PointsToCurveDetection
  {
  public:
    struct Settings
    {
      double theta          = 1; ///< Moreau-Jean theta (for the gap offsets) [-]
      double alert_distance = 0; ///< [m]
      /// a row deeper than this is not trusted: its closest point may be on the far
      /// side [m]
      double trusted_depth = 0;
      /// the depth below both samples at which a dip between them takes a row [m]
      double       dip_depth       = 0;
      double       friction        = 0; ///< Coulomb coefficient between bodies [-]
      unsigned int points_per_face = 6;
      bool         midpoint_rows   = true; ///< the dip rows
    };

    /// The fixed points between two samples at which a dip can take a row (r / 4 of
    /// the interval, r = 1, 2, 3). Sample q of face f is row f n_q + q; the dip rows
    /// of its interval follow all samples, from n_faces n_q + (f n_q + q)
    /// dip_rows_per_interval on.
    static constexpr unsigned int dip_rows_per_interval = 3;

    explicit PointsToCurveDetection(const Settings &settings);

    /// the sample points of body @p b against the walls, within @p wall_reach (per
    /// wall, [m]) plus what the point's approach covers in twice @p h; @p forced ones
    /// whatever their gap, @p held dip rows while their dips last
    void
    add_wall_candidates(const std::vector<BoundaryKinematics> &bodies,
                        unsigned int                           b,
                        const std::vector<RigidWall>          &walls,
                        const std::vector<double>             &wall_reach,
                        double                                 h,
                        const std::set<NodeAntagonist>        &forced,
                        const std::set<NodeAntagonist>        &held,
                        std::vector<ContactCandidate>         &candidates) const;

    /// the sample points of body @p i against the curve of body @p j, whose curve's
    /// box (the union of its BoundaryCurve::face_box) is @p box_j
    void
    add_body_candidates(const PairSearch             &search,
                        unsigned int                  i,
                        unsigned int                  j,
                        const dealii::BoundingBox<2> &box_j) const;

  private:
    Settings settings;
    /// the parameters xi_q of a face's sample points
    std::vector<double> sample_xi;
  };
} // namespace softgrain
