#include <softgrain/contact/lemke_solver.h>

#include <cmath>
#include <limits>
#include <vector>

namespace softgrain
{
  bool
  solve_lcp_lemke(const Eigen::MatrixXd &M,
                  const Eigen::VectorXd &q,
                  Eigen::VectorXd       &z,
                  const unsigned int     max_pivots,
                  unsigned int          *pivots)
  {
    const Eigen::Index n = q.size();
    z                    = Eigen::VectorXd::Zero(n);
    if (pivots)
      *pivots = 0;
    if (n == 0 || q.minCoeff() >= 0)
      return true;
    // variables: w_0..w_{n-1}, z_0..z_{n-1}, z0 (index 2n); tableau T x = rhs
    Eigen::MatrixXd T(n, 2 * n + 1);
    T.leftCols(n)      = Eigen::MatrixXd::Identity(n, n);
    T.middleCols(n, n) = -M;
    T.col(2 * n).setConstant(-1.0);
    Eigen::VectorXd           rhs = q;
    std::vector<Eigen::Index> basis(n);
    for (Eigen::Index i = 0; i < n; ++i)
      basis[i] = i;
    const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());

    auto pivot = [&](const Eigen::Index r, const Eigen::Index c) {
      const double p = T(r, c);
      T.row(r) /= p;
      rhs(r) /= p;
      for (Eigen::Index i = 0; i < n; ++i)
        if (i != r && T(i, c) != 0.0)
          {
            const double f = T(i, c);
            T.row(i) -= f * T.row(r);
            rhs(i) -= f * rhs(r);
          }
      basis[r] = c;
    };

    Eigen::Index row;
    q.minCoeff(&row);
    pivot(row, 2 * n);
    Eigen::Index leaving = row; // w_row left the basis
    for (unsigned int k = 1; k <= max_pivots; ++k)
      {
        if (pivots)
          *pivots = k;
        const Eigen::Index entering = leaving < n ? leaving + n : leaving - n;
        // ratio test, ties broken in favour of z0 leaving, then the smallest index
        Eigen::Index best  = -1;
        double       ratio = std::numeric_limits<double>::max();
        for (Eigen::Index i = 0; i < n; ++i)
          if (T(i, entering) > 1e-12 * scale)
            {
              const double t = rhs(i) / T(i, entering);
              if (t < ratio - 1e-14 * std::abs(ratio) ||
                  (std::abs(t - ratio) <= 1e-14 * std::abs(ratio) && basis[i] == 2 * n))
                {
                  ratio = t;
                  best  = i;
                }
            }
        if (best < 0)
          return false; // ray termination
        leaving = basis[best];
        pivot(best, entering);
        if (leaving == 2 * n)
          {
            for (Eigen::Index i = 0; i < n; ++i)
              if (basis[i] >= n && basis[i] < 2 * n)
                z(basis[i] - n) = std::max(0.0, rhs(i));
            return true;
          }
      }
    return false;
  }

  bool
  solve_contact_lemke(const FrictionContactProblem &problem,
                      Eigen::VectorXd              &r,
                      Eigen::VectorXd              &u,
                      unsigned int                 *pivots)
  {
    const unsigned int    nc = problem.n_contacts;
    const Eigen::MatrixXd W  = problem.dense_delassus();
    // LCP unknowns per contact: r_n, and if mu > 0: b+, b-, lambda
    std::vector<Eigen::Index> first(nc);
    Eigen::Index              n = 0;
    for (unsigned int i = 0; i < nc; ++i)
      {
        first[i] = n;
        n += problem.mu(i) > 0 ? 4 : 1;
      }
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    for (unsigned int i = 0; i < nc; ++i)
      {
        const Eigen::Index a = first[i];
        q(a)                 = problem.q(2 * i);
        for (unsigned int j = 0; j < nc; ++j)
          {
            const Eigen::Index b = first[j];
            M(a, b)              = W(2 * i, 2 * j);
            if (problem.mu(j) > 0)
              {
                M(a, b + 1) = W(2 * i, 2 * j + 1);
                M(a, b + 2) = -W(2 * i, 2 * j + 1);
              }
            if (problem.mu(i) > 0)
              {
                // w+ = lambda + u_t, w- = lambda - u_t
                M(a + 1, b) = W(2 * i + 1, 2 * j);
                M(a + 2, b) = -W(2 * i + 1, 2 * j);
                if (problem.mu(j) > 0)
                  {
                    M(a + 1, b + 1) = W(2 * i + 1, 2 * j + 1);
                    M(a + 1, b + 2) = -W(2 * i + 1, 2 * j + 1);
                    M(a + 2, b + 1) = -W(2 * i + 1, 2 * j + 1);
                    M(a + 2, b + 2) = W(2 * i + 1, 2 * j + 1);
                  }
              }
          }
        if (problem.mu(i) > 0)
          {
            q(a + 1)        = problem.q(2 * i + 1);
            q(a + 2)        = -problem.q(2 * i + 1);
            M(a + 1, a + 3) = 1;
            M(a + 2, a + 3) = 1;
            M(a + 3, a)     = problem.mu(i);
            M(a + 3, a + 1) = -1;
            M(a + 3, a + 2) = -1;
          }
      }
    Eigen::VectorXd z;
    const bool      ok =
        solve_lcp_lemke(M, q, z, 50 * static_cast<unsigned int>(n) + 100, pivots);
    r = Eigen::VectorXd::Zero(2 * nc);
    for (unsigned int i = 0; i < nc; ++i)
      {
        r(2 * i) = z(first[i]);
        if (problem.mu(i) > 0)
          r(2 * i + 1) = z(first[i] + 1) - z(first[i] + 2);
      }
    u = problem.velocity(r);
    return ok;
  }
} // namespace softgrain
