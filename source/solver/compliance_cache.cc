#include <softgrain/solver/compliance_cache.h>

namespace softgrain
{
  Eigen::MatrixXd
  ComplianceCache::solve_for(const BodyIterationMatrix                          &A,
                             const std::vector<DeformableBody<2>::BoundaryNode> &boundary,
                             const AffineConstraints<double> &constraints,
                             const std::vector<unsigned int> &nodes,
                             const unsigned int               n_dofs)
  {
    if (nodes.empty())
      return Eigen::MatrixXd(n_dofs, 0);
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(n_dofs, 2 * nodes.size());
    for (unsigned int k = 0; k < nodes.size(); ++k)
      for (unsigned int d = 0; d < 2; ++d)
        unit(boundary[nodes[k]].dofs[d], 2 * k + d) = 1.0;
    Eigen::MatrixXd columns = A.solve_unturned(unit);
    if (constraints.n_constraints() > 0)
      for (long j = 0; j < columns.cols(); ++j)
        {
          Vector<double> column(n_dofs);
          std::copy(
              columns.col(j).data(), columns.col(j).data() + n_dofs, column.begin());
          constraints.distribute(column);
          std::copy(column.begin(), column.end(), columns.col(j).data());
        }
    return columns;
  }

  void
  ComplianceCache::compute(const BodyIterationMatrix                          &A,
                           const std::vector<DeformableBody<2>::BoundaryNode> &boundary,
                           const AffineConstraints<double> &constraints,
                           const std::vector<unsigned int> &contact_nodes,
                           Eigen::MatrixXd                 &columns)
  {
    if (base_id != A.factorisation_id())
      {
        base_slot.assign(boundary.size(), -1);
        n_base  = 0;
        base_id = A.factorisation_id();
      }
    std::vector<unsigned int> missing;
    for (const unsigned int node : contact_nodes)
      if (base_slot[node] < 0)
        missing.push_back(node);
    if (!missing.empty())
      {
        const Eigen::MatrixXd fresh =
            solve_for(A, boundary, constraints, missing, columns.rows());
        if (n_base == 0)
          base_columns = fresh;
        else
          {
            base_columns.conservativeResize(Eigen::NoChange,
                                            2 * (n_base + missing.size()));
            base_columns.rightCols(fresh.cols()) = fresh;
          }
        for (const unsigned int node : missing)
          base_slot[node] = n_base++;
      }
    const double c = A.cos(), s = A.sin();
    for (unsigned int k = 0; k < contact_nodes.size(); ++k)
      {
        const auto base = base_columns.middleCols<2>(2 * base_slot[contact_nodes[k]]);
        if (!A.rotated())
          columns.middleCols<2>(2 * k) = base;
        else
          {
            columns.col(2 * k)     = c * base.col(0) - s * base.col(1);
            columns.col(2 * k + 1) = s * base.col(0) + c * base.col(1);
          }
      }
    if (A.rotated())
      A.turn_to_current_frame(columns);
  }
} // namespace softgrain
