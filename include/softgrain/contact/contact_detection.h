#pragma once

#include <softgrain/contact/body_contact.h>
#include <softgrain/contact/boundary_curve.h>
#include <softgrain/contact/boundary_kinematics.h>
#include <softgrain/contact/contact_candidate.h>
#include <softgrain/contact/contact_discretisation.h>
#include <softgrain/contact/points_to_curve_detection.h>
#include <softgrain/contact/rigid_wall.h>

#include <deal.II/base/bounding_box.h>

#include <limits>
#include <optional>
#include <set>
#include <vector>

namespace softgrain
{
  /// Finds the contact candidates of a step of length h: node-to-wall pairs, and
  /// node-to-segment pairs between bodies (broad phase on the polygons' boxes, then
  /// the closest segment or Catmull-Rom span; both segments at a reflex vertex), or
  /// the mortar rows, or the points-to-curve rows (PointsToCurveDetection).
  /// A pair is a candidate if its gap is below the alert distance plus twice the
  /// distance its approach velocity covers in the step; a pressure wall that the last
  /// step's contacts did not hold widens its reach by its free flight.
  class ContactDetection
  {
  public:
    struct Settings
    {
      double theta          = 1; ///< Moreau-Jean theta (for the gap offsets) [-]
      double alert_distance = 0; ///< [m]
      double length_scale   = 1; ///< the body size d [m]
      /// the penetration a step may end with (Time integration/Maximum penetration)
      /// [m]; points to curve's midpoint rows take dips of half this
      double maximum_penetration = std::numeric_limits<double>::infinity();
      BodyContact::Parameters body_contact;
      ContactDiscretisation   discretisation;
    };

    /// A node deeper than this fraction of the body size inside another body's
    /// polygon is no candidate: its closest segment may be on the far side.
    static constexpr double trusted_depth_fraction = 0.1;
    /// A pressure wall whose contacts carried less than this fraction of its applied
    /// force in the last step is in free flight: its reach grows by h^2 P L / m.
    static constexpr double held_wall_fraction = 0.5;

    explicit ContactDetection(const Settings &settings);

    /// The candidates at the given state: pairs within reach of a step @p h, and the
    /// @p forced ones whatever their gap. @p wall_force: the walls' contact force of
    /// the last step [N/m]. @p too_deep, if given, gets the depth of the deepest node
    /// that is too deep to be trusted (0 if none). @p held: the contacts that carry
    /// force (points to curve keeps their midpoint rows while their dips last).
    std::vector<ContactCandidate>
    detect(const std::vector<BoundaryKinematics> &bodies,
           const std::vector<RigidWall>          &walls,
           const std::vector<double>             &wall_force,
           double                                 h,
           const std::set<NodeAntagonist>        &forced   = {},
           double                                *too_deep = nullptr,
           const std::set<NodeAntagonist>        &held     = {}) const;

    /// whether detect() needs the contacts that carry force (@p held): points to
    /// curve with midpoint rows
    bool
    rows_follow_dips() const
    {
      return settings.discretisation.rows_follow_dips();
    }

  private:
    void
    add_wall_candidates(const std::vector<BoundaryKinematics> &bodies,
                        const std::vector<RigidWall>          &walls,
                        const std::vector<double>             &wall_force,
                        double                                 h,
                        const std::set<NodeAntagonist>        &forced,
                        const std::set<NodeAntagonist>        &held,
                        std::vector<ContactCandidate>         &candidates) const;
    /// the depth below which a row against another body is not trusted (its closest
    /// point may be on the far side): the alert distance, at least
    /// trusted_depth_fraction of the body size [m]
    double
    trusted_depth() const;

    /// node to segment: the nodes of body @p i against the polygon of body @p j,
    /// whose box is @p box_j
    void
    add_body_candidates(const PairSearch             &search,
                        unsigned int                  i,
                        unsigned int                  j,
                        const dealii::BoundingBox<2> &box_j) const;
    /// mortar: the slave nodes of body @p i against the curve of body @p j
    void
             add_mortar_candidates(const PairSearch             &search,
                                   unsigned int                  i,
                                   unsigned int                  j,
                                   const dealii::BoundingBox<2> &box_j) const;
    Settings settings;
    /// with Method = points to curve
    std::optional<PointsToCurveDetection> points_to_curve;
  };
} // namespace softgrain
