#pragma once

#include <softgrain/body/rigid_motion.h>

#include <vector>

namespace softgrain
{
  /// When a body may keep the factorised iteration matrix of an earlier step
  /// (Time integration/Tangent reuse tolerance): same h, and the state differs from
  /// the one the matrix was assembled at, less the rigid motion between the two (the
  /// best-fit translation and rotation), by at most the tolerance in displacement and
  /// (three-field) in every cell's RMS pressure. The kept matrix is then used turned
  /// by that rotation (frame invariance), so rolling and spinning bodies keep it.
  class TangentReuse
  {
  public:
    explicit TangentReuse(const DeformableBody<2> &body);

    /// Whether the first iterate (@p u, @p cells) of a step of length @p h may keep
    /// the factorisation: displacement deviation <= @p length_tolerance [m], RMS
    /// pressure change per cell <= @p pressure_tolerance [Pa]. @p fit gets the rigid
    /// motion since the assembly.
    bool
    may_keep(double                h,
             const Vector<double> &u,
             const Vector<double> &cells,
             const RigidMotion    &rigid,
             double                length_tolerance,
             double                pressure_tolerance,
             RigidMotion::Fit     &fit) const;

    /// A factorisation of a step of length @p h assembled at (@p u, @p cells).
    void
    record(double h, const Vector<double> &u, const Vector<double> &cells);

    /// The factorisation is being overwritten.
    void
    invalidate()
    {
      valid = false;
    }

    /// Whether a factorisation is kept, and the step length and state it was
    /// assembled at (@p h, @p u, @p cells): what rebuilds it after a restart.
    bool
    kept(double &h, const Vector<double> *&u, const Vector<double> *&cells) const
    {
      h     = factor_h;
      u     = &factor_u;
      cells = &factor_cells;
      return valid;
    }

    /// the state (checkpoints)
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &valid &factor_h &factor_u &factor_cells;
    }

  private:
    bool           valid    = false;
    double         factor_h = 0;
    Vector<double> factor_u, factor_cells;
    /// three-field: per active cell, 1 / sqrt(its area), to turn the change of its
    /// orthonormal pressure coefficients into the RMS change of p over the cell
    std::vector<double> cell_scale;
  };
} // namespace softgrain
