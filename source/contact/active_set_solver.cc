#include <softgrain/base/blas_threads.h>
#include <softgrain/contact/active_set_factorisation.h>
#include <softgrain/contact/active_set_solver.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace softgrain
{
  namespace
  {
    using RowMajorMatrix = ActiveSetFactorisation::RowMajorMatrix;

    /// A frictionless problem in its normal unknowns: N = S + sum_w c_w e_w e_w^T, S
    /// the normal-normal entries of W (body blocks, sparse), e_w the indicator of the
    /// contacts on wall w. The wall terms are kept as rank-one factors (Woodbury) rather
    /// than written out: a wall with m contacts would add m^2 entries (1.3 GB at N_p =
    /// 256 from the deposit).
    class NormalProblem
    {
    public:
      explicit NormalProblem(const FrictionContactProblem &problem)
          : problem(problem)
          , nc(problem.n_contacts)
          , S(normal_block(problem))
          , diagonal(S.diagonal())
          , q(nc)
          , sets(S, problem.rank_one, q)
      {
        for (const auto &term : problem.rank_one)
          for (const unsigned int i : term.contacts)
            diagonal(i) += term.coefficient;
        for (unsigned int i = 0; i < nc; ++i)
          q(i) = problem.q(2 * i);
      }

      /// u_n = N x + q
      Eigen::VectorXd
      velocity(const Eigen::VectorXd &x) const
      {
        return sets.apply_N(x) + q;
      }
      /// the natural-map error of the impulses max(x, 0)
      double
      error_of(const Eigen::VectorXd &x) const
      {
        Eigen::VectorXd full_r = Eigen::VectorXd::Zero(2 * nc);
        for (unsigned int i = 0; i < nc; ++i)
          full_r(2 * i) = std::max(x(i), 0.0);
        return natural_map_error(problem, full_r, problem.velocity(full_r));
      }

      const FrictionContactProblem &problem;
      const unsigned int            nc;
      const RowMajorMatrix          S;
      Eigen::VectorXd               diagonal, q;
      /// r_A solving N_AA r_A = -q_A on the contacts of a set (others zero)
      ActiveSetFactorisation sets;

    private:
      /// S, built in place from W's sorted rows (without triplets to sort)
      static RowMajorMatrix
      normal_block(const FrictionContactProblem &problem)
      {
        const unsigned int  nc = problem.n_contacts;
        std::vector<int>    S_outer(nc + 1, 0), S_inner;
        std::vector<double> S_values;
        S_inner.reserve(problem.W.nonZeros() / 3);
        S_values.reserve(problem.W.nonZeros() / 3);
        for (unsigned int i = 0; i < nc; ++i)
          {
            for (RowMajorMatrix::InnerIterator it(problem.W, 2 * i); it; ++it)
              if (it.col() % 2 == 0)
                {
                  S_inner.push_back(it.col() / 2);
                  S_values.push_back(it.value());
                }
            S_outer[i + 1] = S_inner.size();
          }
        return Eigen::Map<const RowMajorMatrix>(
            nc, nc, S_inner.size(), S_outer.data(), S_inner.data(), S_values.data());
      }
    };

    /// How the primal-dual stage ended: settled (the set did not change, or the iterate
    /// met the tolerance), the error of its last iterate (-1: not known), and its best
    /// iterate.
    struct PrimalDualOutcome
    {
      bool            settled = false;
      double          error   = -1;
      Eigen::VectorXd best;
      double          best_error = 0;
    };

    /// 1. the primal-dual active set method from @p rn (on return its last iterate):
    /// fast (a few iterations from a warm start), but without a guarantee where N is
    /// not an M-matrix: the set can cycle
    PrimalDualOutcome
    primal_dual(NormalProblem           &N,
                Eigen::VectorXd         &rn,
                const double             tolerance,
                const unsigned int       max_iterations,
                ActiveSetSolver::Result &result)
    {
      const unsigned int nc = N.nc;
      Eigen::VectorXd    un = N.velocity(rn);
      std::vector<char>  active(nc), previous;
      for (unsigned int i = 0; i < nc; ++i)
        active[i] = N.diagonal(i) > 0 && rn(i) - un(i) / N.diagonal(i) > 0;
      PrimalDualOutcome outcome;
      outcome.best       = rn.cwiseMax(0.0);
      outcome.best_error = N.error_of(outcome.best);
      // the sets tried: one that comes back is a cycle, which the iteration would only
      // repeat up to max_iterations (at N_p = 64, P/E ~0.01: sets of period 3 from the
      // 7th iteration on, 30 factorisations before the primal method took 4)
      std::vector<std::vector<char>> tried{active};
      for (unsigned int k = 1; k <= max_iterations; ++k)
        {
          result.iterations = k;
          if (!N.sets.solve(active, rn))
            {
              outcome.error = -1;
              break;
            }
          un = N.velocity(rn);
          // an iterate within the tolerance ends it even where the next set would
          // differ: at a degenerate contact (r_n = u_n = 0 in the solution) round-off in
          // r_n and u_n flips the contact in and out of the set for ever
          const double error = N.error_of(rn);
          outcome.error      = error;
          if (error <= tolerance)
            {
              outcome.settled = true;
              break;
            }
          previous = active;
          for (unsigned int i = 0; i < nc; ++i)
            active[i] = rn(i) - un(i) / N.diagonal(i) > 0;
          if (active == previous)
            {
              outcome.settled = true;
              break;
            }
          if (error < outcome.best_error)
            {
              outcome.best_error = error;
              outcome.best       = rn.cwiseMax(0.0);
            }
          if (std::find(tried.begin(), tried.end(), active) != tried.end())
            break;
          tried.push_back(active);
        }
      return outcome;
    }

    /// 2. a primal feasible active set method from @p rn (Lawson-Hanson for min 1/2 r^T
    /// N r + q^T r, r >= 0). Every iterate is feasible and minimises the energy on its
    /// set, the energy falls strictly from set to set, so no set comes back and the
    /// method ends; it adds all contacts that approach (u_n < 0) at once and drops, by a
    /// step back, those whose impulse would turn negative. True if it met the tolerance.
    bool
    primal(NormalProblem           &N,
           Eigen::VectorXd         &rn,
           const double             tolerance,
           const unsigned int       max_iterations,
           ActiveSetSolver::Result &result)
    {
      const unsigned int nc = N.nc;
      std::vector<char>  set(nc);
      for (unsigned int i = 0; i < nc; ++i)
        set[i] = rn(i) > 0;
      // energy 1/2 r.N r + q.r = 1/2 r.(u + q)
      const auto energy = [&](const Eigen::VectorXd &x, const Eigen::VectorXd &ux) {
        return 0.5 * x.dot(ux + N.q);
      };
      double             last_energy = energy(rn, N.velocity(rn));
      bool               single      = false; // add only the fastest approaching
      Eigen::VectorXd    z, un;
      const unsigned int most = max_iterations + 4 * nc;
      for (unsigned int k = 1; k <= most; ++k)
        {
          ++result.iterations;
          ++result.primal_iterations;
          if (!N.sets.solve(set, z))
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
          un = N.velocity(rn);
          if (N.error_of(rn) <= tolerance)
            return true;
          // a pass that only dropped again what it had added (several contacts at once
          // can each be useless): add the fastest approaching one alone, which lowers
          // the energy; if even that does not, it is round-off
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
                if (worst == nc || un(i) / std::sqrt(N.diagonal(i)) <
                                       un(worst) / std::sqrt(N.diagonal(worst)))
                  worst = i;
                if (!single)
                  set[i] = true;
              }
          if (worst == nc)
            break; // no contact approaches, but the error is above the tolerance
          set[worst] = true;
        }
      return false;
    }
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
    NormalProblem   N(problem);
    Eigen::VectorXd rn(nc);
    for (unsigned int i = 0; i < nc; ++i)
      rn(i) = std::max(r(2 * i), 0.0);
    PrimalDualOutcome outcome = primal_dual(N, rn, tolerance, max_iterations, result);
    // where it did not settle (or settled above the tolerance): the primal method from
    // the best iterate
    if (outcome.error < 0)
      outcome.error = N.error_of(rn);
    if (outcome.settled && outcome.error <= tolerance)
      result.converged = true;
    else
      {
        if (outcome.settled || outcome.error < outcome.best_error)
          outcome.best = rn.cwiseMax(0.0);
        rn               = outcome.best;
        result.converged = primal(N, rn, tolerance, max_iterations, result);
      }
    if (!result.converged)
      if (N.error_of(outcome.best) < N.error_of(rn))
        rn = outcome.best;
    r.setZero(2 * nc);
    for (unsigned int i = 0; i < nc; ++i)
      r(2 * i) = std::max(rn(i), 0.0);
    u            = problem.velocity(r);
    result.error = natural_map_error(problem, r, u);
    result.converged &= result.error <= tolerance;
    result.factorisations = N.sets.factorisations();
    return result;
  }
} // namespace softgrain
