#include <softgrain/solver/body_iteration_matrix.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <algorithm>

namespace softgrain
{
  namespace
  {
    /// A kept rotation term may stiffen the rotation up to this multiple of the
    /// neutral scale before the mass shift is tried.
    constexpr double max_rotation_stiffening = 10;
    /// The mass shifts tried: 1, then this factor times the previous.
    constexpr double mass_shift_growth = 4;
  } // namespace

  void
  copy_nonzero_entries(const SparseMatrix<double> &full,
                       SparsityPattern            &pattern,
                       SparseMatrix<double>       &compact)
  {
    DynamicSparsityPattern nonzero(full.m(), full.n());
    for (unsigned int row = 0; row < full.m(); ++row)
      for (auto e = full.begin(row); e != full.end(row); ++e)
        if (e->value() != 0.0)
          nonzero.add(row, e->column());
    pattern.copy_from(nonzero);
    compact.reinit(pattern);
    for (unsigned int row = 0; row < full.m(); ++row)
      for (auto e = full.begin(row); e != full.end(row); ++e)
        if (e->value() != 0.0)
          compact.set(row, e->column(), e->value());
  }

  BodyIterationMatrix::BodyIterationMatrix(const SparsityPattern      &pattern,
                                           const SparseMatrix<double> &mass_,
                                           const RigidMotion          &rigid_)
      : mass(&mass_)
      , rigid(&rigid_)
  {
    matrix.reinit(pattern);
  }

  void
  BodyIterationMatrix::assemble(const SparseMatrix<double> &K,
                                const double                stiffness_coefficient,
                                const double                mass_coefficient)
  {
    matrix.copy_from(K);
    matrix *= stiffness_coefficient;
    add_mass(mass_coefficient);
    rotation_scale = 0;
  }

  void
  BodyIterationMatrix::add_mass(const double factor)
  {
    // M's entries are a subsequence of A's in each row
    for (unsigned int row = 0; row < matrix.m(); ++row)
      {
        auto a = matrix.begin(row);
        for (auto m = mass->begin(row); m != mass->end(row); ++m)
          {
            while (a->column() != m->column())
              ++a;
            a->value() += factor * m->value();
          }
      }
  }

  void
  BodyIterationMatrix::set_rotation_term(const Vector<double> &r, const double a)
  {
    rotation_scale   = a;
    rotation_neutral = a;
    if (a == 0)
      return;
    Vector<double> Mr(r.size());
    mass->vmult(Mr, r);
    rotation_g = Eigen::Map<const Eigen::VectorXd>(Mr.begin(), Mr.size()) / (r * Mr);
  }

  void
  BodyIterationMatrix::copy_to_eigen()
  {
    if (analysed)
      {
        // the values in place: the same numbers setFromTriplets() would store
        double     *values = eigen_matrix.valuePtr();
        std::size_t k      = 0;
        for (unsigned int row = 0; row < matrix.m(); ++row)
          for (auto e = matrix.begin(row); e != matrix.end(row); ++e)
            values[eigen_position[k++]] = e->value();
        return;
      }
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(matrix.n_nonzero_elements());
    for (unsigned int row = 0; row < matrix.m(); ++row)
      for (auto e = matrix.begin(row); e != matrix.end(row); ++e)
        entries.emplace_back(row, e->column(), e->value());
    eigen_matrix.resize(matrix.m(), matrix.n());
    eigen_matrix.setFromTriplets(entries.begin(), entries.end());
    ldlt.analyzePattern(eigen_matrix);
    // where each entry of deal.II's pattern sits in Eigen's (both fixed)
    eigen_position.clear();
    eigen_position.reserve(entries.size());
    for (const auto &entry : entries)
      {
        const int *begin =
            eigen_matrix.innerIndexPtr() + eigen_matrix.outerIndexPtr()[entry.col()];
        const int *end =
            eigen_matrix.innerIndexPtr() + eigen_matrix.outerIndexPtr()[entry.col() + 1];
        const int *at = std::lower_bound(begin, end, entry.row());
        Assert(at != end && *at == entry.row(), dealii::ExcInternalError());
        eigen_position.push_back(at - eigen_matrix.innerIndexPtr());
      }
    analysed = true;
  }

  bool
  BodyIterationMatrix::factorise(const double max_mass_shift, unsigned int &shifts)
  {
    frame_cos = 1;
    frame_sin = 0;
    for (double shift = 0;;)
      {
        copy_to_eigen();
        ldlt.factorize(eigen_matrix);
        if (ldlt.info() == Eigen::Success)
          {
            const long negative = (ldlt.vectorD().array() <= 0).count();
            if (rotation_scale > 0)
              {
                // (A + a g g^T): det scales by 1 + a g^T A^-1 g, and a positive
                // rank-one term removes at most one negative eigenvalue, so it is
                // positive definite iff A is (the factor is then positive), or A has
                // one negative eigenvalue and the factor is negative. Neutral rotation
                // (a = the virial) can leave a mode of rotation coupled to torsion
                // slightly negative: then the rotation is stiffened before the shift
                rotation_z      = ldlt.solve(rotation_g);
                const double gz = rotation_g.dot(rotation_z);
                if (negative == 1 && gz < 0 && (ldlt.vectorD().array() != 0).all())
                  {
                    rotation_scale = std::max(rotation_scale, -2 / gz);
                    if (rotation_scale <= max_rotation_stiffening * rotation_neutral)
                      {
                        rotation_denominator = 1 + rotation_scale * gz;
                        break;
                      }
                    rotation_scale = rotation_neutral;
                  }
                rotation_denominator = 1 + rotation_scale * gz;
                if (negative == 0)
                  break;
              }
            else if (negative == 0)
              break;
          }
        const double next = shift == 0 ? 1.0 : mass_shift_growth * shift;
        if (next > max_mass_shift)
          return false; // an indefinite A makes W indefinite too
        add_mass(next - shift);
        shift = next;
        ++shifts;
      }
    ++id;
    return true;
  }

  void
  BodyIterationMatrix::set_frame(const double c, const double s)
  {
    frame_cos = c;
    frame_sin = s;
  }

  void
  BodyIterationMatrix::apply_rotation_term(Eigen::MatrixXd &y) const
  {
    if (rotation_scale == 0)
      return;
    // column by column: a column's value does not depend on the others (a repeat of
    // the step computes only the columns of nodes new to its contacts)
    for (long j = 0; j < y.cols(); ++j)
      y.col(j) -=
          (rotation_scale / rotation_denominator * rotation_g.dot(y.col(j))) * rotation_z;
  }

  Eigen::MatrixXd
  BodyIterationMatrix::solve_unturned(const Eigen::MatrixXd &b) const
  {
    Eigen::MatrixXd y = ldlt.solve(b);
    apply_rotation_term(y);
    return y;
  }

  Eigen::MatrixXd
  BodyIterationMatrix::solve(Eigen::MatrixXd b) const
  {
    if (rotated())
      rigid->turn_pairs(b, frame_cos, -frame_sin);
    Eigen::MatrixXd y = ldlt.solve(b);
    apply_rotation_term(y);
    if (rotated())
      rigid->turn_pairs(y, frame_cos, frame_sin);
    return y;
  }
} // namespace softgrain
