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

    /// The proximal shift eps of N + eps D (relative to N's diagonal D). On the 9-disk
    /// points-to-curve sample 1e-3 took the fewest sets; 1e-2 and 1e-4 took 1.5-2.5x as
    /// many (their tails: slower Tikhonov steps, or set flips on round-off).
    constexpr double proximal_shift = 1e-3;
    /// Conjugate gradient steps on a set that did not change
    constexpr unsigned int conjugate_gradient_steps = 10;
    /// Sets without halving the best error after which the method gives up to the
    /// primal one (a cycle: the set comes back only approximately, the proximal term
    /// moves the iterates)
    constexpr unsigned int stall_window = 15;
    /// The method aims at this fraction of the tolerance (and accepts the tolerance
    /// where it stalls): an answer just inside the tolerance leaves an approaching
    /// velocity of that size on the loaded contacts, which on the 9-disk points-to-curve
    /// sample at P/E = 0.5 kept a body rocking between steps for 4800 steps (kinetic
    /// energy 4e-7, box size 4e-5 d per step); with 1e-2 the level settled in 177.
    constexpr double polish = 1e-2;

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
          , diagonal(nc)
          , q(nc)
          , sets(S, problem.rank_one, q)
          , T(tangential_block(problem))
          , q_tangential(nc)
      {
        for (unsigned int i = 0; i < nc; ++i)
          q_tangential(i) = problem.q(2 * i + 1);
        const Eigen::VectorXd full_diagonal = problem.delassus_diagonal();
        for (unsigned int i = 0; i < nc; ++i)
          {
            diagonal(i) = full_diagonal(2 * i);
            q(i)        = problem.q(2 * i);
          }
      }

      /// The proximal problem of @p N: N + shift D (D the diagonal of N), positive
      /// definite where N is only semidefinite; q is set per step. Its sets and
      /// velocities only: error_of() needs T, which it does not have.
      NormalProblem(const NormalProblem &N, const double shift)
          : problem(N.problem)
          , nc(N.nc)
          , S(shifted(N.S, N.diagonal, shift))
          , diagonal((1 + shift) * N.diagonal)
          , q(N.q)
          , sets(S, problem.rank_one, q)
      {
      }

      /// the contacts that carry an impulse after @p x, by the primal-dual rule
      /// x_i - u_n,i / N_ii > 0 (@p un = N x + q; none where N_ii = 0)
      std::vector<char>
      loaded_set(const Eigen::VectorXd &x, const Eigen::VectorXd &un) const
      {
        std::vector<char> set(nc);
        for (unsigned int i = 0; i < nc; ++i)
          set[i] = diagonal(i) > 0 && x(i) - un(i) / diagonal(i) > 0;
        return set;
      }

      /// u_n = N x + q
      Eigen::VectorXd
      velocity(const Eigen::VectorXd &x) const
      {
        return sets.apply_N(x) + q;
      }
      /// the natural-map error of the impulses max(x, 0), as natural_map_error()
      /// computes it, from the normal and tangential rows of W on the normal columns
      /// (a frictionless contact's error is min(r_n, u_n); the tangential velocities
      /// count only in the scale)
      double
      error_of(const Eigen::VectorXd &x) const
      {
        const Eigen::VectorXd r = x.cwiseMax(0.0);
        return error_of(r, sets.apply_N(r) + q);
      }
      /// the same, with @p un_x = N x + q known: where x >= 0 it is not computed again
      double
      error_of(const Eigen::VectorXd &x, const Eigen::VectorXd &un_x) const
      {
        if (x.size() > 0 && x.minCoeff() < 0)
          return error_of(x);
        const Eigen::VectorXd &r   = x;
        const Eigen::VectorXd &un  = un_x;
        const Eigen::VectorXd  ut  = T * r + q_tangential;
        const double           sum = r.cwiseMin(un).squaredNorm();
        const double q_norm = problem.q_scale >= 0 ? problem.q_scale : problem.q.norm();
        const double scale =
            std::max({r.norm(), std::sqrt(un.squaredNorm() + ut.squaredNorm()), q_norm});
        return std::sqrt(sum) / (scale > 0 ? scale : 1.0);
      }

      const FrictionContactProblem &problem;
      const unsigned int            nc;
      const RowMajorMatrix          S;
      Eigen::VectorXd               diagonal, q;
      /// r_A solving N_AA r_A = -q_A on the contacts of a set (others zero)
      ActiveSetFactorisation sets;
      /// W's tangential rows on its normal columns, and q's tangential entries (for
      /// the error; empty in a proximal problem)
      const RowMajorMatrix T;
      Eigen::VectorXd      q_tangential;

    private:
      static RowMajorMatrix
      shifted(const RowMajorMatrix  &S,
              const Eigen::VectorXd &diagonal,
              const double           shift)
      {
        RowMajorMatrix M = S;
        for (Eigen::Index i = 0; i < M.rows(); ++i)
          M.coeffRef(i, i) += shift * diagonal(i);
        M.makeCompressed();
        return M;
      }

      static RowMajorMatrix
      normal_block(const FrictionContactProblem &problem)
      {
        return block(problem, 0);
      }
      static RowMajorMatrix
      tangential_block(const FrictionContactProblem &problem)
      {
        return block(problem, 1);
      }
      /// W's rows 2i + @p row_offset on its normal columns, built in place from W's
      /// sorted rows (without triplets to sort)
      static RowMajorMatrix
      block(const FrictionContactProblem &problem, const unsigned int row_offset)
      {
        const unsigned int  nc = problem.n_contacts;
        std::vector<int>    S_outer(nc + 1, 0), S_inner;
        std::vector<double> S_values;
        S_inner.reserve(problem.W.nonZeros() / 3);
        S_values.reserve(problem.W.nonZeros() / 3);
        for (unsigned int i = 0; i < nc; ++i)
          {
            for (RowMajorMatrix::InnerIterator it(problem.W, 2 * i + row_offset); it;
                 ++it)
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
      Eigen::VectorXd   un     = N.velocity(rn);
      std::vector<char> active = N.loaded_set(rn, un), previous;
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
          const double error = N.error_of(rn, un);
          outcome.error      = error;
          if (error <= tolerance)
            {
              outcome.settled = true;
              break;
            }
          previous = active;
          active   = N.loaded_set(rn, un);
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
          if (N.error_of(rn, un) <= tolerance)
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

    /// 1'. the primal-dual active set method with a proximal term, for redundant
    /// rows: each set A (the contacts with r_n - u_n / N_ii > 0, u_n from N) is solved
    /// with N_AA + eps D_AA and the right-hand side -q_A + eps D_AA r_A of the last
    /// iterate. Where N_AA is singular (redundant rows: many impulses give the same
    /// velocities) this gives the solution nearest the last iterate instead of a wild
    /// null-space component that throws contacts out of the set; on a set that stays,
    /// the steps are iterated Tikhonov, and conjugate gradients on N_AA r_A = -q_A
    /// preconditioned by N_AA + eps D_AA take them on. One factorisation of N + eps D
    /// serves every set (ActiveSetFactorisation's updates). On a set that settles the
    /// answer is the plain method's (the proximal term vanishes at a fixed point).
    /// Ends at polish x the tolerance, after @p max_iterations sets, when the best
    /// error has not halved in stall_window sets, or when a set comes back without a
    /// better iterate since (a cycle); @p rn is then the best iterate. True if it met
    /// the tolerance.
    bool
    proximal_primal_dual(NormalProblem           &N,
                         Eigen::VectorXd         &rn,
                         const double             tolerance,
                         const unsigned int       max_iterations,
                         ActiveSetSolver::Result &result)
    {
      const unsigned int nc = N.nc;
      NormalProblem      M(N, proximal_shift);
      Eigen::VectorXd    un     = N.velocity(rn);
      std::vector<char>  active = N.loaded_set(rn, un);
      // M_AA z_A = b_A (M.q is the right-hand side's store)
      const auto solve_shifted = [&](const Eigen::VectorXd &b, Eigen::VectorXd &z) {
        M.q = -b;
        M.sets.right_hand_side_changed();
        return M.sets.solve(active, z);
      };
      // the next iterate: the set's answer of the shifted problem from x
      const auto set_answer = [&](Eigen::VectorXd &x) {
        return solve_shifted(proximal_shift * N.diagonal.cwiseProduct(x) - N.q, x);
      };
      const auto on_set = [&](Eigen::VectorXd v) {
        for (unsigned int i = 0; i < nc; ++i)
          if (!active[i])
            v(i) = 0;
        return v;
      };
      Eigen::VectorXd best = rn.cwiseMax(0.0), x = rn;
      double          best_error = N.error_of(best), halved_error = best_error;
      unsigned int    halved_at = 0;
      const auto keep_best = [&](const Eigen::VectorXd &iterate, const double error) {
        if (error >= best_error)
          return;
        best_error = error;
        best       = iterate.cwiseMax(0.0);
      };
      const double target   = polish * tolerance;
      bool         same_set = false;
      // the sets so far, with the best error when each was last chosen
      std::vector<std::pair<std::vector<char>, double>> tried{{active, best_error}};
      for (unsigned int k = 1; k <= max_iterations; ++k)
        {
          ++result.iterations;
          if (!set_answer(x))
            break;
          un                 = N.velocity(x);
          const double error = N.error_of(x, un);
          keep_best(x, error);
          if (best_error <= target)
            break;
          if (best_error < 0.5 * halved_error)
            {
              halved_error = best_error;
              halved_at    = k;
            }
          if (k - halved_at >= stall_window)
            break;
          if (same_set)
            {
              // preconditioned conjugate gradients on N_AA r_A = -q_A from x, until
              // the tolerance or an impulse turns negative (then the set changes)
              Eigen::VectorXd residual = on_set(-un), z, p, Np;
              if (solve_shifted(residual, z))
                {
                  p                   = z;
                  double rz           = residual.dot(z);
                  bool   precondition = true;
                  for (unsigned int j = 0; j < conjugate_gradient_steps && precondition;
                       ++j)
                    {
                      ++result.conjugate_gradient_steps;
                      const Eigen::VectorXd Np_all = N.sets.apply_N(p);
                      Np                           = on_set(Np_all);
                      const double pNp             = p.dot(Np);
                      if (!(pNp > 0))
                        break;
                      x += (rz / pNp) * p;
                      un += (rz / pNp) * Np_all;
                      residual -= (rz / pNp) * Np;
                      keep_best(x, N.error_of(x, un));
                      if (best_error <= target || x.minCoeff() < 0)
                        break;
                      precondition      = solve_shifted(residual, z);
                      const double rz_1 = residual.dot(z);
                      p                 = z + (rz_1 / rz) * p;
                      rz                = rz_1;
                    }
                  if (best_error <= target)
                    break;
                  // un = N x + q: kept along with x above
                }
            }
          std::vector<char> next = N.loaded_set(x, un);
          same_set               = next == active;
          active                 = std::move(next);
          // a set that comes back without a better iterate since: a cycle
          const auto seen_before =
              std::find_if(tried.begin(), tried.end(), [&](const auto &entry) {
                return entry.first == active;
              });
          if (seen_before != tried.end())
            {
              if (seen_before->second <= best_error)
                break;
              seen_before->second = best_error;
            }
          else
            tried.emplace_back(active, best_error);
        }
      result.factorisations += M.sets.factorisations();
      rn = best;
      return best_error <= tolerance;
    }
  } // namespace

  ActiveSetSolver::Result
  ActiveSetSolver::solve(const FrictionContactProblem &problem,
                         Eigen::VectorXd              &r,
                         Eigen::VectorXd              &u,
                         const double                  tolerance,
                         const unsigned int            max_iterations,
                         const bool                    proximal)
  {
    use_single_threaded_numerics(); // CHOLMOD: its supernodes call BLAS, its loops OpenMP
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
    if (proximal)
      {
        // 1'., and where it did not meet the tolerance 2. from its best iterate
        result.converged = max_iterations > 0 &&
                           proximal_primal_dual(N, rn, tolerance, max_iterations, result);
        if (!result.converged)
          {
            const Eigen::VectorXd start = rn;
            result.converged = primal(N, rn, tolerance, max_iterations, result);
            if (!result.converged && N.error_of(start) < N.error_of(rn))
              rn = start;
          }
      }
    else
      {
        PrimalDualOutcome outcome = primal_dual(N, rn, tolerance, max_iterations, result);
        // where it did not settle (or settled above the tolerance): the primal method
        // from the best iterate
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
      }
    r.setZero(2 * nc);
    for (unsigned int i = 0; i < nc; ++i)
      r(2 * i) = std::max(rn(i), 0.0);
    u            = problem.velocity(r);
    result.error = natural_map_error(problem, r, u);
    result.converged &= result.error <= tolerance;
    result.factorisations += N.sets.factorisations();
    return result;
  }
} // namespace softgrain
