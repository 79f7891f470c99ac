#include <softgrain/base/blas_threads.h>
#include <softgrain/contact/frictional_active_set_solver.h>

#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

namespace softgrain
{
  namespace
  {
    enum State : char
    {
      open,
      stick,
      slip_positive, ///< r_t = + mu r_n
      slip_negative  ///< r_t = - mu r_n
    };

    /// Alart-Curnier's states of the iterate (r, u)
    std::vector<char>
    states_of(const FrictionContactProblem &problem,
              const Eigen::VectorXd        &rho,
              const Eigen::VectorXd        &r,
              const Eigen::VectorXd        &u)
    {
      std::vector<char> states(problem.n_contacts);
      for (unsigned int i = 0; i < problem.n_contacts; ++i)
        {
          const double sigma_n = r(2 * i) - rho(2 * i) * u(2 * i);
          if (!(sigma_n > 0))
            {
              states[i] = open;
              continue;
            }
          const double sigma_t = r(2 * i + 1) - rho(2 * i + 1) * u(2 * i + 1);
          const double bound   = problem.mu(i) * sigma_n;
          if (problem.mu(i) == 0) // (r_t = 0: no sign to choose)
            states[i] = slip_positive;
          else if (std::abs(sigma_t) < bound)
            states[i] = stick;
          else
            states[i] = sigma_t > 0 ? slip_positive : slip_negative;
        }
      return states;
    }

    /// Where the states' system is singular up to round-off (a hyperstatic set of
    /// rigid contacts: W of rank below its size), its solution x is fixed only up to a
    /// near-null vector z, and the factorisation's choice can pull contacts that the
    /// states close (r_n < 0) or push sticking ones out of their cone, which sends the
    /// next states the wrong way and the method into a cycle (Siconos' 2020-contact
    /// problem: 108 systems, then a cycle at an error of 3e-4). So where x is not
    /// admissible, z is found by two steps of inverse iteration with the same
    /// factorisation and, if |A z| <= 1e-6 max |A_ij| |z|, x moves to the point of the
    /// line x + t z with the least violation sum_closed max(0, -r_n) + sum_stick
    /// max(0, |r_t| - mu r_n) (convex in t: golden section between the breakpoints of
    /// r_n). That problem then ends at 7e-16 in 79 systems.
    void
    move_along_near_null_direction(
        const Eigen::SparseMatrix<double>                   &A,
        const Eigen::UmfPackLU<Eigen::SparseMatrix<double>> &lu,
        const std::vector<std::pair<int, int>>              &closed,
        const std::vector<double>                           &mu,
        Eigen::VectorXd                                     &x)
    {
      const auto violation = [&](const Eigen::VectorXd &z, const double t) {
        double sum = 0;
        for (unsigned int c = 0; c < closed.size(); ++c)
          {
            const double r_n = x(closed[c].first) + t * z(closed[c].first);
            sum += std::max(0.0, -r_n);
            if (closed[c].second >= 0)
              sum += std::max(0.0,
                              std::abs(x(closed[c].second) + t * z(closed[c].second)) -
                                  mu[c] * r_n);
          }
        return sum;
      };
      const long      n  = x.size();
      Eigen::VectorXd z  = Eigen::VectorXd::Zero(n);
      const double    v0 = violation(z, 0);
      if (v0 == 0)
        return;
      for (long k = 0; k < n; ++k) // (a fixed start, for runs that repeat to the bit)
        z(k) = std::sin(1.2345 * k + 0.5);
      for (unsigned int step = 0; step < 2; ++step)
        {
          // through a new vector: UMFPACK reads B (its refinement's residual) after it
          // has written X, so an in-place solve is not A^-1 z
          const Eigen::VectorXd y = lu.solve(z);
          z                       = y;
          if (!z.allFinite() || z.norm() == 0)
            return;
          z /= z.norm();
        }
      double largest = 0;
      for (int k = 0; k < A.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
          largest = std::max(largest, std::abs(it.value()));
      if ((A * z).norm() > 1e-6 * largest)
        return; // not singular: x is the states' answer
      double low = 0, high = 0;
      for (const auto &unknowns : closed)
        if (z(unknowns.first) != 0)
          {
            const double t = -x(unknowns.first) / z(unknowns.first);
            low            = std::min(low, t);
            high           = std::max(high, t);
          }
      constexpr double golden = 0.6180339887498949;
      for (unsigned int step = 0; step < 100 && high - low > 0; ++step)
        {
          const double c = high - golden * (high - low), d = low + golden * (high - low);
          if (violation(z, c) <= violation(z, d))
            high = d;
          else
            low = c;
        }
      const double t = 0.5 * (low + high);
      if (violation(z, t) < v0)
        x += t * z;
    }

    /// The linear system of @p states: unknowns r_n of the closed contacts, r_t of the
    /// sticking ones, lambda_w per rank-one term; r of the problem's size on return.
    /// False where the factorisation fails even with the compliance.
    bool
    solve_states(const FrictionContactProblem &problem,
                 const std::vector<char>      &states,
                 const double                  compliance,
                 Eigen::VectorXd              &r,
                 bool                         &regularised)
    {
      const unsigned int nc   = problem.n_contacts;
      constexpr int      none = -1;
      std::vector<int>   normal_unknown(nc, none), tangent_unknown(nc, none);
      int                n = 0;
      for (unsigned int i = 0; i < nc; ++i)
        if (states[i] != open)
          {
            normal_unknown[i] = n++;
            if (states[i] == stick)
              tangent_unknown[i] = n++;
          }
      const int first_wall = n;
      n += problem.rank_one.size();
      // which walls a contact's normal row meets
      std::vector<std::vector<int>> walls_of(nc);
      for (unsigned int w = 0; w < problem.rank_one.size(); ++w)
        for (const unsigned int c : problem.rank_one[w].contacts)
          walls_of[c].push_back(first_wall + w);

      std::vector<Eigen::Triplet<double>> entries;
      entries.reserve(problem.W.nonZeros() + 4 * nc);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
      // the row of W (2 i + k) as an equation in the unknowns
      const auto add_row = [&](const int equation, const unsigned int row) {
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(problem.W,
                                                                            row);
             it;
             ++it)
          {
            const unsigned int j = it.col() / 2;
            if (states[j] == open)
              continue;
            if (it.col() % 2 == 0)
              entries.emplace_back(equation, normal_unknown[j], it.value());
            else if (states[j] == stick)
              entries.emplace_back(equation, tangent_unknown[j], it.value());
            else // r_t = s mu r_n
              entries.emplace_back(equation,
                                   normal_unknown[j],
                                   (states[j] == slip_positive ? 1.0 : -1.0) *
                                       problem.mu(j) * it.value());
          }
        rhs(equation) = -problem.q(row);
      };
      for (unsigned int i = 0; i < nc; ++i)
        if (states[i] != open)
          {
            add_row(normal_unknown[i], 2 * i);
            for (const int wall : walls_of[i])
              entries.emplace_back(normal_unknown[i], wall, 1.0);
            if (compliance > 0)
              entries.emplace_back(normal_unknown[i], normal_unknown[i], compliance);
            if (states[i] == stick)
              {
                add_row(tangent_unknown[i], 2 * i + 1);
                if (compliance > 0)
                  entries.emplace_back(
                      tangent_unknown[i], tangent_unknown[i], compliance);
              }
          }
      for (unsigned int w = 0; w < problem.rank_one.size(); ++w)
        {
          const int wall = first_wall + w;
          entries.emplace_back(wall, wall, 1.0);
          for (const unsigned int c : problem.rank_one[w].contacts)
            if (states[c] != open)
              entries.emplace_back(
                  wall, normal_unknown[c], -problem.rank_one[w].coefficient);
        }

      Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
      if (n > 0)
        {
          Eigen::SparseMatrix<double> A(n, n);
          A.setFromTriplets(entries.begin(), entries.end());
          // (no iterative refinement: the natural-map error of the iterate decides)
          Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
          lu.umfpackControl()(UMFPACK_IRSTEP) = 0;
          lu.compute(A);
          if (lu.info() != Eigen::Success)
            return false;
          x = lu.solve(rhs);
          if (lu.info() != Eigen::Success || !x.allFinite())
            return false;
          // the unknowns of a closed contact: normal, tangent (or none: slip)
          std::vector<std::pair<int, int>> closed;
          std::vector<double>              mu_closed;
          for (unsigned int i = 0; i < nc; ++i)
            if (states[i] != open)
              {
                closed.emplace_back(normal_unknown[i], tangent_unknown[i]);
                mu_closed.push_back(problem.mu(i));
              }
          move_along_near_null_direction(A, lu, closed, mu_closed, x);
        }
      regularised = compliance > 0;
      r.setZero(2 * nc);
      for (unsigned int i = 0; i < nc; ++i)
        if (states[i] != open)
          {
            r(2 * i)     = x(normal_unknown[i]);
            r(2 * i + 1) = states[i] == stick
                               ? x(tangent_unknown[i])
                               : (states[i] == slip_positive ? 1.0 : -1.0) *
                                     problem.mu(i) * r(2 * i);
          }
      return true;
    }

  } // namespace

  FrictionalActiveSetSolver::Result
  FrictionalActiveSetSolver::solve(const FrictionContactProblem &problem,
                                   Eigen::VectorXd              &r,
                                   Eigen::VectorXd              &u,
                                   const double                  tolerance,
                                   const unsigned int            max_iterations)
  {
    use_single_threaded_numerics();
    Result             result;
    const unsigned int nc = problem.n_contacts;
    if (r.size() != long(2 * nc))
      r = Eigen::VectorXd::Zero(2 * nc);
    u            = problem.velocity(r);
    result.error = natural_map_error(problem, r, u);
    if (result.error <= tolerance)
      {
        result.converged = true;
        return result;
      }
    const Eigen::VectorXd diagonal = problem.delassus_diagonal();
    Eigen::VectorXd       rho(2 * nc);
    for (unsigned int k = 0; k < 2 * nc; ++k)
      rho(k) = diagonal(k) > 0 ? 1.0 / diagonal(k) : 1.0;
    const double compliance = 1e-12 * (nc > 0 ? diagonal.cwiseAbs().mean() : 0.0);

    Eigen::VectorXd             best_r = r, best_u = u;
    std::set<std::vector<char>> seen;
    for (unsigned int iteration = 0; iteration < max_iterations; ++iteration)
      {
        const std::vector<char> states = states_of(problem, rho, r, u);
        // states that come back: a cycle (damped steps after it, measured on the
        // N_p = 64, mu = 0.8 run, rescued 20 of 86 such solves for 1.4x the run's time)
        if (!seen.insert(states).second)
          break;
        bool regularised = false;
        if (!solve_states(problem, states, 0.0, r, regularised) &&
            !solve_states(problem, states, compliance, r, regularised))
          break;
        ++result.iterations;
        result.regularised += regularised ? 1 : 0;
        u                  = problem.velocity(r);
        const double error = natural_map_error(problem, r, u);
        if (error < result.error)
          {
            result.error = error;
            best_r       = r;
            best_u       = u;
          }
        if (error <= tolerance)
          {
            result.converged = true;
            break;
          }
      }
    r = best_r;
    u = best_u;
    return result;
  }
} // namespace softgrain
