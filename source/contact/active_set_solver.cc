#include <softgrain/base/blas_threads.h>
#include <softgrain/contact/active_set_solver.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <vector>

namespace softgrain
{
  namespace
  {
    /// the size of N_AA from which CHOLMOD's supernodal factorisation is used
    constexpr long supernodal_minimum = 1500;
  } // namespace

  ActiveSetSolver::Result
  ActiveSetSolver::solve(const FrictionContactProblem &problem,
                         Eigen::VectorXd              &r,
                         Eigen::VectorXd              &u,
                         const double                  tolerance,
                         const unsigned int            max_iterations)
  {
    use_single_threaded_blas(); // CHOLMOD's supernodes call BLAS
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

    // N = S + sum_w c_w e_w e_w^T: S the normal-normal entries of W (body blocks,
    // sparse), e_w the indicator of the contacts on wall w. The wall terms are kept
    // as rank-one factors (Woodbury) rather than written out: a wall with m contacts
    // would add m^2 entries (1.3 GB at N_p = 256 from the deposit)
    std::vector<Eigen::Triplet<double>> entries;
    for (unsigned int i = 0; i < nc; ++i)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(problem.W,
                                                                          2 * i);
           it;
           ++it)
        if (it.col() % 2 == 0)
          entries.emplace_back(i, it.col() / 2, it.value());
    Eigen::SparseMatrix<double, Eigen::RowMajor> S(nc, nc);
    S.setFromTriplets(entries.begin(), entries.end());
    const auto &walls   = problem.rank_one;
    const auto  N_times = [&](const Eigen::VectorXd &x) {
      Eigen::VectorXd y = S * x;
      for (const auto &term : walls)
        {
          double sum = 0;
          for (const unsigned int i : term.contacts)
            sum += x(i);
          for (const unsigned int i : term.contacts)
            y(i) += term.coefficient * sum;
        }
      return y;
    };
    Eigen::VectorXd diagonal = S.diagonal();
    for (const auto &term : walls)
      for (const unsigned int i : term.contacts)
        diagonal(i) += term.coefficient;
    Eigen::VectorXd q(nc), rn(nc);
    for (unsigned int i = 0; i < nc; ++i)
      {
        q(i)  = problem.q(2 * i);
        rn(i) = std::max(r(2 * i), 0.0);
      }
    Eigen::VectorXd un = N_times(rn) + q;

    // r_A solving N_AA r_A = -q_A on the contacts with @p active set (others zero);
    // false where N_AA is not numerically positive definite
    const auto solve_on = [&](const std::vector<char> &active, Eigen::VectorXd &x) {
      std::vector<int> index(nc, -1), members;
      for (unsigned int i = 0; i < nc; ++i)
        if (active[i])
          {
            index[i] = members.size();
            members.push_back(i);
          }
      x.setZero(nc);
      if (members.empty())
        return true;
      const long m = members.size();
      // S_AA's lower triangle, column by column: S is symmetric, so its row i (sorted)
      // is column i, and the renumbering keeps the order
      std::vector<int>    outer(m + 1, 0), inner;
      std::vector<double> values;
      inner.reserve(S.nonZeros() / 2 + nc);
      values.reserve(S.nonZeros() / 2 + nc);
      for (long a = 0; a < m; ++a)
        {
          for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(S,
                                                                              members[a]);
               it;
               ++it)
            if (index[it.col()] >= a)
              {
                inner.push_back(index[it.col()]);
                values.push_back(it.value());
              }
          outer[a + 1] = inner.size();
        }
      // U: one column per wall with active contacts, C = diag(c_w)
      std::vector<double> c;
      Eigen::MatrixXd     U = Eigen::MatrixXd::Zero(m, walls.size());
      for (const auto &term : walls)
        {
          bool any = false;
          for (const unsigned int i : term.contacts)
            if (index[i] >= 0)
              {
                U(index[i], c.size()) = 1;
                any                   = true;
              }
          if (any)
            c.push_back(term.coefficient);
        }
      U.conservativeResize(m, c.size());
      const Eigen::Map<const Eigen::SparseMatrix<double>> SAA(
          m, m, inner.size(), outer.data(), inner.data(), values.data());
      Eigen::VectorXd rhs(m);
      for (long a = 0; a < m; ++a)
        rhs(a) = -q(members[a]);
      Eigen::VectorXd rA;
      // (S + U C U^T)^-1 b = S^-1 b - S^-1 U (C^-1 + U^T S^-1 U)^-1 U^T S^-1 b with a
      // factorisation of S_AA; S + U C U^T is then positive definite too (C > 0)
      const auto woodbury = [&](const auto &cholesky) {
        const Eigen::VectorXd y = cholesky.solve(rhs);
        rA                      = y;
        if (!c.empty())
          {
            const Eigen::MatrixXd Z       = cholesky.solve(U);
            Eigen::MatrixXd       capital = U.transpose() * Z;
            for (std::size_t w = 0; w < c.size(); ++w)
              capital(w, w) += 1.0 / c[w];
            rA -= Z * capital.ldlt().solve(U.transpose() * y);
          }
      };
      bool factorised = false;
      if (m >= supernodal_minimum)
        {
          // CHOLMOD's supernodal LL^T: a body's contacts couple densely (its
          // compliance block), so S_AA is made of dense cliques, which the supernodes
          // factorise with BLAS 3 (bench_contact's 5640 contacts: 1.7x faster than
          // Eigen's simplicial LDL^T; with single-threaded BLAS the whole solve took
          // 0.18 s against 0.35 s). AMD ordering only (the default strategy would also
          // try METIS where the fill is high); a non-positive pivot is an answer here
          // (the dependent-rows branch below), not an error to print
          Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> cholesky;
          cholesky.cholmod().print              = 0;
          cholesky.cholmod().nmethods           = 1;
          cholesky.cholmod().method[0].ordering = CHOLMOD_AMD;
          cholesky.compute(SAA);
          factorised = cholesky.info() == Eigen::Success;
          if (factorised)
            woodbury(cholesky);
        }
      else
        {
          // small sets: the simplicial LDL^T, whose set-up costs less (CHOLMOD's
          // analysis made the ~700 contacts of level 1 at N_p = 256 1.5x slower)
          const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> cholesky(SAA);
          factorised =
              cholesky.info() == Eigen::Success && (cholesky.vectorD().array() > 0).all();
          if (factorised)
            woodbury(cholesky);
        }
      if (!factorised)
        {
          // S_AA singular (dependent constraints that only the walls' terms tie): the
          // block written out, as the definition
          Eigen::SparseMatrix<double> UCU(m, m);
          if (!c.empty())
            {
              Eigen::MatrixXd dense =
                  U * Eigen::VectorXd::Map(c.data(), c.size()).asDiagonal() *
                  U.transpose();
              UCU = dense.sparseView();
            }
          // (SAA holds the lower triangle only, which is all that LDL^T reads)
          const Eigen::SparseMatrix<double>                  NAA = SAA + UCU;
          Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> full(NAA);
          if (full.info() != Eigen::Success || (full.vectorD().array() <= 0).any())
            return false;
          rA = full.solve(rhs);
        }
      for (long a = 0; a < m; ++a)
        x(members[a]) = rA(a);
      return true;
    };
    const auto error_of = [&](const Eigen::VectorXd &x) {
      Eigen::VectorXd full_r = Eigen::VectorXd::Zero(2 * nc);
      for (unsigned int i = 0; i < nc; ++i)
        full_r(2 * i) = std::max(x(i), 0.0);
      return natural_map_error(problem, full_r, problem.velocity(full_r));
    };

    // 1. primal-dual active set: fast (a few iterations from a warm start), but
    // without a guarantee where N is not an M-matrix: the set can cycle
    std::vector<char> active(nc), previous;
    for (unsigned int i = 0; i < nc; ++i)
      active[i] = diagonal(i) > 0 && rn(i) - un(i) / diagonal(i) > 0;
    bool            pdas_converged = false;
    Eigen::VectorXd best           = rn.cwiseMax(0.0);
    double          best_error     = error_of(best);
    // the sets tried: one that comes back is a cycle, which the iteration would only
    // repeat up to max_iterations (at N_p = 64, P/E ~0.01: sets of period 3 from the
    // 7th iteration on, 30 factorisations before the primal method took 4)
    std::vector<std::vector<char>> tried{active};
    for (unsigned int k = 1; k <= max_iterations; ++k)
      {
        result.iterations = k;
        if (!solve_on(active, rn))
          break;
        un = N_times(rn) + q;
        // an iterate within the tolerance ends it even where the next set would differ:
        // at a degenerate contact (r_n = u_n = 0 in the solution) round-off in r_n and
        // u_n flips the contact in and out of the set for ever
        const double error = error_of(rn);
        if (error <= tolerance)
          {
            pdas_converged = true;
            break;
          }
        previous = active;
        for (unsigned int i = 0; i < nc; ++i)
          active[i] = rn(i) - un(i) / diagonal(i) > 0;
        if (active == previous)
          {
            pdas_converged = true;
            break;
          }
        if (error < best_error)
          {
            best_error = error;
            best       = rn.cwiseMax(0.0);
          }
        if (std::find(tried.begin(), tried.end(), active) != tried.end())
          break;
        tried.push_back(active);
      }

    // 2. where it did not settle (or settled above the tolerance): a primal feasible
    // active set method from its best iterate (Lawson-Hanson for min 1/2 r^T N r + q^T r,
    // r >= 0). Every iterate is feasible and minimises the energy on its set, the energy
    // falls strictly from set to set, so no set comes back and the method ends; it adds
    // all contacts that approach (u_n < 0) at once and drops, by a step back, those whose
    // impulse would turn negative
    if (pdas_converged && error_of(rn) <= tolerance)
      result.converged = true;
    else
      {
        if (pdas_converged || error_of(rn) < best_error)
          best = rn.cwiseMax(0.0);
        rn = best;
        std::vector<char> set(nc);
        for (unsigned int i = 0; i < nc; ++i)
          set[i] = rn(i) > 0;
        // energy 1/2 r.N r + q.r = 1/2 r.(u + q)
        const auto energy = [&](const Eigen::VectorXd &x, const Eigen::VectorXd &ux) {
          return 0.5 * x.dot(ux + q);
        };
        double             last_energy = energy(rn, N_times(rn) + q);
        bool               single      = false; // add only the fastest approaching
        Eigen::VectorXd    z;
        const unsigned int most = max_iterations + 4 * nc;
        for (unsigned int k = 1; k <= most; ++k)
          {
            ++result.iterations;
            ++result.primal_iterations;
            if (!solve_on(set, z))
              break;
            double alpha = 1;
            for (unsigned int i = 0; i < nc; ++i)
              if (set[i] && z(i) <= 0)
                alpha = std::min(alpha, rn(i) > 0 ? rn(i) / (rn(i) - z(i)) : 0.0);
            if (alpha < 1)
              {
                // step back to where the first impulse reaches zero; drop those at zero
                rn += alpha * (z - rn);
                const double zero = 1e-14 * rn.lpNorm<Eigen::Infinity>();
                for (unsigned int i = 0; i < nc; ++i)
                  if (set[i] && z(i) <= 0 && rn(i) <= zero)
                    {
                      set[i] = false;
                      rn(i)  = 0;
                    }
                continue;
              }
            rn = z;
            un = N_times(rn) + q;
            if (error_of(rn) <= tolerance)
              {
                result.converged = true;
                break;
              }
            // a pass that only dropped again what it had added (several contacts
            // at once can each be useless): add the fastest approaching one alone,
            // which lowers the energy; if even that does not, it is round-off
            const double e = energy(rn, un);
            if (e >= last_energy)
              {
                if (single)
                  break;
                single = true;
              }
            else
              single = false;
            last_energy        = e;
            unsigned int worst = nc;
            for (unsigned int i = 0; i < nc; ++i)
              if (!set[i] && un(i) < 0)
                {
                  if (worst == nc || un(i) / std::sqrt(diagonal(i)) <
                                         un(worst) / std::sqrt(diagonal(worst)))
                    worst = i;
                  if (!single)
                    set[i] = true;
                }
            if (worst == nc)
              break; // no contact approaches, but the error is above the tolerance
            set[worst] = true;
          }
      }
    if (!result.converged)
      if (error_of(best) < error_of(rn))
        rn = best;
    r.setZero(2 * nc);
    for (unsigned int i = 0; i < nc; ++i)
      r(2 * i) = std::max(rn(i), 0.0);
    u            = problem.velocity(r);
    result.error = natural_map_error(problem, r, u);
    result.converged &= result.error <= tolerance;
    return result;
  }
} // namespace softgrain
