#pragma once

#include <softgrain/body/rigid_motion.h>

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <vector>

namespace softgrain
{
  /// The nonzero entries of the square matrix @p full on a pattern of their own
  /// (@p pattern, @p compact), in @p full's order in each row (diagonal first): a
  /// product with @p compact sums the same nonzero terms in the same order, so it
  /// gives the same numbers as one with @p full.
  void
  copy_nonzero_entries(const SparseMatrix<double> &full,
                       SparsityPattern            &pattern,
                       SparseMatrix<double>       &compact);

  /// A body's Moreau-Jean iteration matrix A = c_M M + c_K K_t, its sparse LDL^T
  /// factorisation (Eigen's: thread-safe, no MPI, and faster than KLU on bodies of a
  /// few thousand DoFs) and two corrections applied in the solves:
  /// - the rotation term a g g^T (Rotation load stiffness), by Sherman-Morrison, so
  ///   the sparse factor is kept;
  /// - the frame of a kept factorisation: solves with A = Q A_f Q^T, Q the rigid
  ///   rotation of the body since A_f was assembled.
  /// Where A (+ a g g^T) is not positive definite it is shifted by s M, s = 1, 4, 16,
  /// ... up to a bound.
  class BodyIterationMatrix
  {
  public:
    /// @p mass and @p rigid must outlive this object; @p pattern is the body's, and
    /// @p mass's pattern holds some of its entries, in its order in each row (the
    /// body's pattern itself, or its nonzero entries).
    BodyIterationMatrix(const SparsityPattern      &pattern,
                        const SparseMatrix<double> &mass,
                        const RigidMotion          &rigid);

    /// A = @p mass_coefficient M + @p stiffness_coefficient K, no rotation term.
    void
    assemble(const SparseMatrix<double> &K,
             double                      stiffness_coefficient,
             double                      mass_coefficient);

    /// The rank-one term a g g^T with g = M r / (r^T M r) for the rigid rotation
    /// field @p r; a = 0: none. Call after assemble().
    void
    set_rotation_term(const Vector<double> &r, double a);

    /// Factorises A (+ a g g^T). Not positive definite: if the rotation term leaves
    /// one negative eigenvalue, the rotation is stiffened first (a = 2 / (-g^T A^-1
    /// g), twice the least that makes it definite, up to 10 x the given a), then A is
    /// shifted by s M up to @p max_mass_shift (@p shifts counts the shifted
    /// factorisations). False if that does not make it definite. The frame is reset.
    bool
    factorise(double max_mass_shift, unsigned int &shifts);

    /// The rigid rotation of the body since the factorised matrix was assembled.
    void
    set_frame(double cos, double sin);
    bool
    rotated() const
    {
      return frame_sin != 0.0 || frame_cos != 1.0;
    }
    double
    cos() const
    {
      return frame_cos;
    }
    double
    sin() const
    {
      return frame_sin;
    }

    /// (A + a g g^T)^-1 b in the current frame: Q (A_f + a g g^T)^-1 Q^T b.
    Eigen::MatrixXd
    solve(Eigen::MatrixXd b) const;
    /// (A_f + a g g^T)^-1 b, in the frame of the assembly.
    Eigen::MatrixXd
    solve_unturned(const Eigen::MatrixXd &b) const;
    /// y <- Q y: from the frame of the assembly to the current one.
    void
    turn_to_current_frame(Eigen::MatrixXd &y) const
    {
      rigid->turn_pairs(y, frame_cos, frame_sin);
    }

    /// Counts the successful factorisations: what a solve with this object depends on.
    unsigned long
    factorisation_id() const
    {
      return id;
    }

  private:
    /// A += @p factor M, entry by entry (the same sums as SparseMatrix::add(), which
    /// needs M on A's pattern)
    void
    add_mass(double factor);
    /// copies A's values into Eigen's matrix (its pattern analysed at the first call)
    void
    copy_to_eigen();
    /// y <- (A + a g g^T)^-1 b given the columns y = A^-1 b (and z = A^-1 g)
    void
    apply_rotation_term(Eigen::MatrixXd &y) const;

    const SparseMatrix<double>                        *mass;
    const RigidMotion                                 *rigid;
    SparseMatrix<double>                               matrix;
    Eigen::SparseMatrix<double>                        eigen_matrix;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    bool                                               analysed = false;
    std::vector<int> eigen_position; ///< deal.II entry k -> index in Eigen's values
    /// a, its value as given (neutral rotation), 1 + a g^T z, g and z = A^-1 g
    double          rotation_scale = 0, rotation_neutral = 0, rotation_denominator = 1;
    Eigen::VectorXd rotation_g, rotation_z;
    double          frame_cos = 1, frame_sin = 0;
    unsigned long   id = 0;
  };
} // namespace softgrain
