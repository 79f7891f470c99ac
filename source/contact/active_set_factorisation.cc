#include <softgrain/contact/active_set_factorisation.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softgrain
{
  namespace
  {
    /// the size of N_AA from which CHOLMOD's supernodal factorisation is used
    constexpr long supernodal_minimum = 1500;

    using RowMajorMatrix = ActiveSetFactorisation::RowMajorMatrix;
    using Walls          = std::vector<FrictionContactProblem::RankOneTerm>;

  } // namespace

  class ActiveSetFactorisation::Implementation
  {
  public:
    Implementation(const RowMajorMatrix &S, const Walls &walls, const Eigen::VectorXd &q)
        : S(S)
        , q(q)
        , nc(q.size())
        , base_index(nc, -1)
        , column_of(nc, -1)
        , change_index(nc, -1)
    {
      for (const auto &term : walls)
        if (term.coefficient > 0)
          this->walls.push_back(&term);
    }

    /// false where N_AA is not numerically positive definite
    bool
    solve(const std::vector<char> &active, Eigen::VectorXd &x)
    {
      x.setZero(nc);
      std::vector<int> members;
      for (unsigned int i = 0; i < nc; ++i)
        if (active[i])
          members.push_back(i);
      if (members.empty())
        return true;
      if (has_base && changes_from_base(active) <= change_limit() &&
          n_columns + missing_columns() <= column_budget)
        {
          if (right_hand_side_stale)
            solve_base_right_hand_side();
          if (solve_on_base(active, x, true))
            return true;
        }
      if (factorise(members) && solve_on_base(active, x, false))
        return true;
      return solve_directly(members, x);
    }

    /// y0 is solved again when the base is next used (not where a new factorisation
    /// comes first, which solves it anyway)
    void
    right_hand_side_changed()
    {
      right_hand_side_stale = true;
    }

    /// N x (S x and the walls' terms)
    Eigen::VectorXd
    apply_N(const Eigen::VectorXd &x) const
    {
      Eigen::VectorXd y = S * x;
      add_wall_terms(x, y);
      return y;
    }

    /// y += U C U^T x (the walls' rank-one terms)
    void
    add_wall_terms(const Eigen::VectorXd &x, Eigen::VectorXd &y) const
    {
      for (const auto *term : walls)
        {
          double sum = 0;
          for (const unsigned int i : term->contacts)
            sum += x(i);
          for (const unsigned int i : term->contacts)
            y(i) += term->coefficient * sum;
        }
    }

    unsigned int factorisations = 0; ///< of S_BB (or N_AA where S_AA is singular)

  private:
    const RowMajorMatrix                                    &S;
    std::vector<const FrictionContactProblem::RankOneTerm *> walls;
    const Eigen::VectorXd                                   &q;
    const unsigned int                                       nc;

    // the base B: its members, their positions, the factor of S_BB
    bool             has_base = false;
    std::vector<int> base_members;
    std::vector<int> base_index;
    std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>> llt;
    std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>       ldlt;
    Eigen::VectorXd y0;                            // S_BB^-1 (-q_B)
    bool            right_hand_side_stale = false; // q changed since y0
    Eigen::MatrixXd Z_walls;                       // S_BB^-1 U_B
    // S_BB^-1 v_j for the contacts j met since the base (v_j: column j of S on B for
    // a contact outside B, the unit vector of j for one in B)
    std::vector<int> column_of;
    Eigen::MatrixXd  Z;
    long             n_columns = 0;
    // this set's changes E (outside B) and D (in B, not active), in that order
    std::vector<int> changes;
    std::vector<int> change_index;
    long             n_entering = 0;

    // how many solves with the factor (S_BB^-1 v_j, a forward and a backward sweep)
    // one factorisation of S_BB costs; set by factorise(). Past it, a new
    // factorisation is cheaper than the columns of the next set: at N_p = 1500, P/E =
    // 0.5 (27600 contacts in the base) a factorisation takes 0.4 s and a column 4 ms,
    // so the limit of m / 32 = 860 changes alone spent 3.3 s on one set's columns.
    // Unbounded for the simplicial LDL^T (below supernodal_minimum), where the change
    // limit alone decides, as before.
    double column_budget = std::numeric_limits<double>::infinity();

    long
    change_limit() const
    {
      // the capacitance system's size cubed: beyond this, a new factorisation is
      // cheaper whatever the columns cost
      return std::max<long>(16, long(base_members.size()) / 32);
    }

    // the changes of the last changes_from_base() without their column S_BB^-1 v_j
    long
    missing_columns() const
    {
      return std::count_if(changes.begin(), changes.end(), [&](const int j) {
        return column_of[j] < 0;
      });
    }

    long
    changes_from_base(const std::vector<char> &active)
    {
      for (const int j : changes)
        change_index[j] = -1;
      changes.clear();
      for (unsigned int i = 0; i < nc; ++i)
        if (active[i] && base_index[i] < 0)
          changes.push_back(i);
      n_entering = changes.size();
      for (const int i : base_members)
        if (!active[i])
          changes.push_back(i);
      for (std::size_t a = 0; a < changes.size(); ++a)
        change_index[changes[a]] = a;
      return changes.size();
    }

    template <typename Matrix>
    Matrix
    solve_with_factor(const Matrix &b) const
    {
      if (llt)
        return llt->solve(b);
      return ldlt->solve(b);
    }

    // S_BB's lower triangle, column by column: S is symmetric, so its row i (sorted)
    // is column i, and the renumbering keeps the order
    static void
    lower_triangle(const RowMajorMatrix   &S,
                   const std::vector<int> &members,
                   const std::vector<int> &index,
                   std::vector<int>       &outer,
                   std::vector<int>       &inner,
                   std::vector<double>    &values)
    {
      const long m = members.size();
      outer.assign(m + 1, 0);
      inner.clear();
      values.clear();
      for (long a = 0; a < m; ++a)
        {
          for (RowMajorMatrix::InnerIterator it(S, members[a]); it; ++it)
            if (index[it.col()] >= a)
              {
                inner.push_back(index[it.col()]);
                values.push_back(it.value());
              }
          outer[a + 1] = inner.size();
        }
    }

    bool
    factorise(const std::vector<int> &members)
    {
      has_base = false;
      for (const int i : base_members)
        base_index[i] = -1;
      std::fill(column_of.begin(), column_of.end(), -1);
      n_columns = 0;
      for (const int j : changes)
        change_index[j] = -1;
      changes.clear();
      n_entering   = 0;
      base_members = members;
      for (std::size_t a = 0; a < members.size(); ++a)
        base_index[members[a]] = a;
      const long          m = members.size();
      std::vector<int>    outer, inner;
      std::vector<double> values;
      lower_triangle(S, members, base_index, outer, inner, values);
      const Eigen::Map<const Eigen::SparseMatrix<double>> SBB(
          m, m, inner.size(), outer.data(), inner.data(), values.data());
      ++factorisations;
      llt.reset();
      ldlt.reset();
      if (m >= supernodal_minimum)
        {
          // CHOLMOD's supernodal LL^T: a body's contacts couple densely (its
          // compliance block), so S_BB is made of dense cliques, which the supernodes
          // factorise with BLAS 3 (bench_contact's 5640 contacts: 1.7x faster than
          // Eigen's simplicial LDL^T); a non-positive pivot goes to the
          // dependent-rows branch
          llt = std::make_unique<
              Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>>();
          ActiveSetFactorisation::set_supernodal_options(llt->cholmod());
          llt->compute(SBB);
          if (llt->info() != Eigen::Success)
            {
              llt.reset();
              return false;
            }
          column_budget = ActiveSetFactorisation::supernodal_solves_per_factorisation(
              llt->cholmod().fl, double(inner.size()), llt->cholmod().lnz);
        }
      else
        {
          // small sets: the simplicial LDL^T, whose set-up costs less (CHOLMOD's
          // analysis made the ~700 contacts of level 1 at N_p = 256 1.5x slower)
          ldlt =
              std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(SBB);
          if (ldlt->info() != Eigen::Success || (ldlt->vectorD().array() <= 0).any())
            {
              ldlt.reset();
              return false;
            }
          column_budget = std::numeric_limits<double>::infinity();
        }
      solve_base_right_hand_side();
      Eigen::MatrixXd U = Eigen::MatrixXd::Zero(m, walls.size());
      for (std::size_t w = 0; w < walls.size(); ++w)
        for (const unsigned int i : walls[w]->contacts)
          if (base_index[i] >= 0)
            U(base_index[i], w) += 1;
      Z_walls = walls.empty() ? Eigen::MatrixXd(m, 0) : solve_with_factor(U);
      Z       = Eigen::MatrixXd(
          m, std::min<long>(2 * std::min<double>(column_budget, change_limit()), nc));
      has_base = true;
      return true;
    }

    // y0 = S_BB^-1 (-q_B) from the current q
    void
    solve_base_right_hand_side()
    {
      Eigen::VectorXd b(base_members.size());
      for (std::size_t a = 0; a < base_members.size(); ++a)
        b(a) = -q(base_members[a]);
      y0                    = solve_with_factor(b);
      right_hand_side_stale = false;
    }

    // x on the set of the last changes_from_base() (or the base itself); false
    // where the capacitance system is singular, or, with @p check, where its answer
    // misses N_AA x_A = -q_A by more than round-off
    bool
    solve_on_base(const std::vector<char> &active, Eigen::VectorXd &x, const bool check)
    {
      const long m         = base_members.size();
      const long n_walls   = walls.size();
      const long n_changes = changes.size();
      // S_BB^-1 v_j for the changes not met since the base, in one block solve
      std::vector<int> missing;
      for (const int j : changes)
        if (column_of[j] < 0)
          missing.push_back(j);
      if (!missing.empty())
        {
          Eigen::MatrixXd V = Eigen::MatrixXd::Zero(m, missing.size());
          for (std::size_t c = 0; c < missing.size(); ++c)
            {
              const int j = missing[c];
              if (base_index[j] >= 0)
                V(base_index[j], c) = 1;
              else
                for (RowMajorMatrix::InnerIterator it(S, j); it; ++it)
                  if (base_index[it.col()] >= 0)
                    V(base_index[it.col()], c) = it.value();
            }
          const Eigen::MatrixXd solved = solve_with_factor(V);
          if (n_columns + long(missing.size()) > Z.cols())
            Z.conservativeResize(
                m, std::max<long>(2 * Z.cols(), n_columns + missing.size()));
          for (std::size_t c = 0; c < missing.size(); ++c)
            {
              Z.col(n_columns)      = solved.col(c);
              column_of[missing[c]] = n_columns++;
            }
        }
      // the capacitance system on (x_E, wall impulses, multipliers of D):
      // [M - V^T S_BB^-1 V] z = [-q_E; 0; 0] - V^T y0, with M holding S_EE, the
      // walls' incidence on E and -1/c_w
      const long k         = n_changes + n_walls;
      const auto column_at = [&](const long a) -> Eigen::Ref<const Eigen::VectorXd> {
        if (a >= n_entering && a < n_entering + n_walls)
          return Z_walls.col(a - n_entering);
        const int j = changes[a < n_entering ? a : a - n_walls];
        return Z.col(column_of[j]);
      };
      Eigen::MatrixXd capacitance = Eigen::MatrixXd::Zero(k, k);
      Eigen::VectorXd rhs         = Eigen::VectorXd::Zero(k);
      for (long a = 0; a < n_entering; ++a)
        {
          rhs(a) = -q(changes[a]);
          for (RowMajorMatrix::InnerIterator it(S, changes[a]); it; ++it)
            if (change_index[it.col()] >= 0 && change_index[it.col()] < n_entering)
              capacitance(a, change_index[it.col()]) = it.value();
        }
      for (long w = 0; w < n_walls; ++w)
        {
          capacitance(n_entering + w, n_entering + w) = -1.0 / walls[w]->coefficient;
          for (const unsigned int i : walls[w]->contacts)
            if (change_index[i] >= 0 && change_index[i] < n_entering)
              {
                capacitance(change_index[i], n_entering + w) += 1;
                capacitance(n_entering + w, change_index[i]) += 1;
              }
        }
      for (long b = 0; b < k; ++b)
        {
          const auto zb = column_at(b);
          for (long a = 0; a < k; ++a)
            capacitance(a, b) -= border_dot_ordered(a, zb);
        }
      for (long a = 0; a < k; ++a)
        rhs(a) -= border_dot_ordered(a, y0);
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(capacitance);
      const Eigen::VectorXd                      z = lu.solve(rhs);
      if (!z.allFinite())
        return false;
      Eigen::VectorXd xB = y0;
      for (long a = 0; a < k; ++a)
        xB -= z(a) * column_at(a);
      for (long a = 0; a < m; ++a)
        x(base_members[a]) = active[base_members[a]] ? xB(a) : 0.0;
      for (long a = 0; a < n_entering; ++a)
        x(changes[a]) = z(a);
      if (!check)
        return true;
      // the capacitance system can be ill-conditioned where the factor is not: the
      // residual on A decides, and a new base is the remedy
      // (on A's rows only: a third of the candidates at the dense levels)
      Eigen::VectorXd on_walls = Eigen::VectorXd::Zero(nc);
      add_wall_terms(x, on_walls);
      double residual = 0, size = 0;
      for (unsigned int i = 0; i < nc; ++i)
        if (active[i])
          {
            double Nx_i = on_walls(i);
            for (RowMajorMatrix::InnerIterator it(S, i); it; ++it)
              Nx_i += it.value() * x(it.col());
            residual = std::max(residual, std::abs(Nx_i + q(i)));
            size     = std::max(size, std::abs(q(i)));
          }
      return residual <= 1e-9 * size;
    }

    // the border column a in the order entering, walls, leaving
    double
    border_dot_ordered(const long a, const Eigen::Ref<const Eigen::VectorXd> &y) const
    {
      const long n_walls = walls.size();
      if (a < n_entering)
        {
          double sum = 0;
          for (RowMajorMatrix::InnerIterator it(S, changes[a]); it; ++it)
            if (base_index[it.col()] >= 0)
              sum += it.value() * y(base_index[it.col()]);
          return sum;
        }
      if (a < n_entering + n_walls)
        {
          double sum = 0;
          for (const unsigned int i : walls[a - n_entering]->contacts)
            if (base_index[i] >= 0)
              sum += y(base_index[i]);
          return sum;
        }
      return y(base_index[changes[a - n_walls]]);
    }

    // S_AA singular (dependent constraints that only the walls' terms tie): N_AA
    // written out, as the definition
    bool
    solve_directly(const std::vector<int> &members, Eigen::VectorXd &x)
    {
      const long       m = members.size();
      std::vector<int> index(nc, -1);
      for (long a = 0; a < m; ++a)
        index[members[a]] = a;
      std::vector<int>    outer, inner;
      std::vector<double> values;
      lower_triangle(S, members, index, outer, inner, values);
      const Eigen::Map<const Eigen::SparseMatrix<double>> SAA(
          m, m, inner.size(), outer.data(), inner.data(), values.data());
      // the walls' terms c_w e_w e_w^T on A, lower triangle, as triplets: written out
      // densely they were an m x m matrix (6 GB at the 27600 loaded contacts of
      // N_p = 1500 at P/E = 0.5), whatever the walls' share of A
      std::vector<Eigen::Triplet<double>> wall_terms;
      for (const auto *term : walls)
        for (const unsigned int i : term->contacts)
          for (const unsigned int j : term->contacts)
            if (index[i] >= 0 && index[j] >= 0 && index[i] >= index[j])
              wall_terms.emplace_back(index[i], index[j], term->coefficient);
      Eigen::SparseMatrix<double> UCU(m, m);
      UCU.setFromTriplets(wall_terms.begin(), wall_terms.end());
      // (SAA and UCU hold the lower triangle only, which is all that LDL^T reads)
      const Eigen::SparseMatrix<double>                  NAA = SAA + UCU;
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> full(NAA);
      ++factorisations;
      if (full.info() != Eigen::Success || (full.vectorD().array() <= 0).any())
        return false;
      Eigen::VectorXd rhs(m);
      for (long a = 0; a < m; ++a)
        rhs(a) = -q(members[a]);
      const Eigen::VectorXd rA = full.solve(rhs);
      for (long a = 0; a < m; ++a)
        x(members[a]) = rA(a);
      return true;
    }
  };

  void
  ActiveSetFactorisation::set_supernodal_options(cholmod_common_struct &common)
  {
    common.print              = 0;
    common.nmethods           = 1;
    common.method[0].ordering = CHOLMOD_AMD;
  }

  double
  ActiveSetFactorisation::supernodal_solves_per_factorisation(const double flops,
                                                              const double matrix_entries,
                                                              const double factor_entries)
  {
    // on this machine (real contact blocks of the N_p = 1500 run at P/E = 0.5, 1000 to
    // 31000 contacts) the analysis and the numeric factorisation took 1.0e-10 s per
    // flop plus 9.3e-8 s per entry of S_BB's lower triangle, a column in blocks of 10
    // to 100 4.5e-10 s per entry of L
    return std::max(16.0, (flops + 930 * matrix_entries) / (4.5 * factor_entries));
  }

  ActiveSetFactorisation::ActiveSetFactorisation(
      const RowMajorMatrix                                   &S,
      const std::vector<FrictionContactProblem::RankOneTerm> &walls,
      const Eigen::VectorXd                                  &q)
      : implementation(std::make_unique<Implementation>(S, walls, q))
  {
  }

  ActiveSetFactorisation::~ActiveSetFactorisation() = default;

  bool
  ActiveSetFactorisation::solve(const std::vector<char> &active, Eigen::VectorXd &x)
  {
    return implementation->solve(active, x);
  }

  void
  ActiveSetFactorisation::right_hand_side_changed()
  {
    implementation->right_hand_side_changed();
  }

  Eigen::VectorXd
  ActiveSetFactorisation::apply_N(const Eigen::VectorXd &x) const
  {
    return implementation->apply_N(x);
  }

  unsigned int
  ActiveSetFactorisation::factorisations() const
  {
    return implementation->factorisations;
  }
} // namespace softgrain
