#include <softgrain/contact/active_set_solver.h>

#include <Eigen/SparseCholesky>

#include <vector>

namespace softgrain
{
  ActiveSetSolver::Result
  ActiveSetSolver::solve(const FrictionContactProblem &problem,
                         Eigen::VectorXd              &r,
                         Eigen::VectorXd              &u,
                         const double                  tolerance,
                         const unsigned int            max_iterations)
  {
    Result             result;
    const unsigned int nc = problem.n_contacts;
    if (r.size() != 2 * nc)
      r = Eigen::VectorXd::Zero(2 * nc);
    for (unsigned int i = 0; i < nc; ++i)
      if (problem.mu(i) != 0)
        {
          u = problem.velocity(r);
          return result;
        }

    // N: normal-normal entries of W, then the rank-one wall terms
    std::vector<Eigen::Triplet<double>> entries;
    for (unsigned int i = 0; i < nc; ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(problem.W,
                                                                          2 * i);
           it;
           ++it)
        if (it.col() % 2 == 0)
          entries.emplace_back(i, it.col() / 2, it.value());
    for (const auto &term : problem.rank_one)
      for (const unsigned int i : term.contacts)
        for (const unsigned int j : term.contacts)
          entries.emplace_back(i, j, term.coefficient);
    Eigen::SparseMatrix<double, Eigen::RowMajor> N(nc, nc);
    N.setFromTriplets(entries.begin(), entries.end());
    const Eigen::VectorXd diagonal = N.diagonal();
    Eigen::VectorXd       q(nc), rn(nc);
    for (unsigned int i = 0; i < nc; ++i)
      {
        q(i)  = problem.q(2 * i);
        rn(i) = std::max(r(2 * i), 0.0);
      }
    Eigen::VectorXd un = N * rn + q;

    std::vector<char> active(nc), previous;
    for (unsigned int i = 0; i < nc; ++i)
      active[i] = diagonal(i) > 0 && rn(i) - un(i) / diagonal(i) > 0;
    for (unsigned int k = 1; k <= max_iterations; ++k)
      {
        result.iterations = k;
        // N_AA r_A = -q_A, r_I = 0
        std::vector<int> index(nc, -1), members;
        for (unsigned int i = 0; i < nc; ++i)
          if (active[i])
            {
              index[i] = members.size();
              members.push_back(i);
            }
        rn.setZero();
        if (!members.empty())
          {
            std::vector<Eigen::Triplet<double>> block;
            for (const unsigned int i : members)
              for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N, i);
                   it;
                   ++it)
                if (index[it.col()] >= 0)
                  block.emplace_back(index[i], index[it.col()], it.value());
            Eigen::SparseMatrix<double> NAA(members.size(), members.size());
            NAA.setFromTriplets(block.begin(), block.end());
            Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> cholesky(NAA);
            if (cholesky.info() != Eigen::Success ||
                (cholesky.vectorD().array() <= 0).any())
              break;
            Eigen::VectorXd rhs(members.size());
            for (std::size_t a = 0; a < members.size(); ++a)
              rhs(a) = -q(members[a]);
            const Eigen::VectorXd rA = cholesky.solve(rhs);
            for (std::size_t a = 0; a < members.size(); ++a)
              rn(members[a]) = rA(a);
          }
        un       = N * rn + q;
        previous = active;
        for (unsigned int i = 0; i < nc; ++i)
          active[i] = rn(i) - un(i) / diagonal(i) > 0;
        if (active == previous)
          {
            result.converged = true;
            break;
          }
      }
    r.setZero(2 * nc);
    for (unsigned int i = 0; i < nc; ++i)
      r(2 * i) = std::max(rn(i), 0.0);
    u            = problem.velocity(r);
    result.error = natural_map_error(problem, r, u);
    result.converged &= result.error <= tolerance;
    return result;
  }
} // namespace softgrain
