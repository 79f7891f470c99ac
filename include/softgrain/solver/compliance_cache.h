#pragma once

#include <softgrain/solver/body_iteration_matrix.h>

#include <deal.II/lac/affine_constraints.h>

#include <vector>

namespace softgrain
{
  /// A body's compliance columns A^-1 e for both DoFs of its contact nodes. The
  /// columns of the boundary nodes met since the last factorisation are kept in its
  /// frame, so a repeat of the step and the steps that keep the factorisation solve
  /// only for the nodes new to the contacts. In the current frame A^-1 = Q A_f^-1 Q^T,
  /// and Q^T turns node k's unit pair E_k into E_k R^T: the columns are Q B_k R^T with
  /// B_k = A_f^-1 E_k from the cache.
  class ComplianceCache
  {
  public:
    /// @p columns (n_dofs x 2 contact_nodes.size()) <- A^-1 e of the contact nodes'
    /// DoFs (constrained DoFs distributed).
    void
    compute(const BodyIterationMatrix                          &A,
            const std::vector<DeformableBody<2>::BoundaryNode> &boundary,
            const AffineConstraints<double>                    &constraints,
            const std::vector<unsigned int>                    &contact_nodes,
            Eigen::MatrixXd                                    &columns);

  private:
    /// A_f^-1 e of @p nodes' DoFs, in the frame of the factorisation
    static Eigen::MatrixXd
    solve_for(const BodyIterationMatrix                          &A,
              const std::vector<DeformableBody<2>::BoundaryNode> &boundary,
              const AffineConstraints<double>                    &constraints,
              const std::vector<unsigned int>                    &nodes,
              unsigned int                                        n_dofs);

    Eigen::MatrixXd  base_columns;
    std::vector<int> base_slot; ///< boundary node -> its pair of columns, -1: none
    unsigned int     n_base = 0;
    /// the factorisation the columns belong to
    unsigned long base_id = static_cast<unsigned long>(-1);
  };
} // namespace softgrain
