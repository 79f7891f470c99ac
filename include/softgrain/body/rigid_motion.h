#pragma once

#include <softgrain/body/deformable_body.h>

#include <Eigen/Dense>

#include <vector>

namespace softgrain
{
  /// The rigid motions of one body's displacement field: per DoF its component, the
  /// DoF of the other component at the same support point and its reference position,
  /// weighted by the lumped mass M 1. A rotation Q of the body turns every node's DoF
  /// pair by the same 2x2 rotation, which is what frame invariance needs (the tangent
  /// of a rotated body is Q K Q^T).
  class RigidMotion
  {
  public:
    RigidMotion(const DeformableBody<2> &body, const Vector<double> &lumped_mass);

    /// The mass-weighted best-fit rotation (2D Procrustes about the mass centres)
    /// from the state @p reference to the state @p u, and how far @p u is from that
    /// rigid image of @p reference: the largest nodal distance [m].
    struct Fit
    {
      double cos = 1, sin = 0;
      double deviation = 0;
    };
    Fit
    best_fit(const Vector<double> &u, const Vector<double> &reference) const;

    /// The rigid rotation about the mass centre at displacement @p u, r = e_z x (x -
    /// c), into @p r; returns the virial -f . (x - c) of the nodal forces @p f.
    double
    rotation(const Vector<double> &u, const Vector<double> &f, Vector<double> &r) const;

    /// y <- Q y: every node's DoF pair of each column of @p y turned by the rotation
    /// (cos, sin).
    void
    turn_pairs(Eigen::MatrixXd &y, double cos, double sin) const;

    const Vector<double> &
    lumped_mass() const
    {
      return weights;
    }

  private:
    std::vector<Point<2>>                        dof_reference;
    std::vector<unsigned char>                   dof_component;
    std::vector<dealii::types::global_dof_index> dof_partner;
    Vector<double>                               weights;
  };
} // namespace softgrain
