#pragma once

#include <softgrain/contact/friction_contact_problem.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <memory>
#include <vector>

struct cholmod_common_struct; // CHOLMOD's settings (cholmod.h)

namespace softgrain
{
  /// The solutions x of N_AA x_A = -q_A (zero off A) for the sets A of one active set
  /// solve, N = S + U C U^T (S sparse, the walls' rank-one terms U C U^T kept as
  /// factors).
  ///
  /// Successive sets differ in a few contacts, while a factorisation of a set of ~4000
  /// contacts costs ~0.05 s (at N_p = 256, P/E ~0.3, a solve took 12-14 of them). So
  /// S_BB of one base set B is factorised (CHOLMOD's supernodal LL^T from 1500 contacts
  /// on, Eigen's simplicial LDL^T below), and a set A = B - D + E is solved by a
  /// capacitance (Schur complement) system on the changes: E's columns bordered onto
  /// S_BB, D's impulses pinned to zero by multipliers, the walls' terms as in
  /// Woodbury's formula. Its size is |E| + |D| + walls; each contact costs one solve with
  /// the factor, once per base. A set too far from the base becomes the new base: one
  /// whose capacitance system would pass max(16, |B| / 32), or whose new columns would
  /// bring those solved since the base past the factorisation's cost in solves with
  /// its factor (supernodal factorisations only: a cost model in their flops and the
  /// entries of S_BB and L); an
  /// update whose residual misses N_AA x = -q_A by more than 1e-9 |q_A| is
  /// refactorised.
  class ActiveSetFactorisation
  {
  public:
    using RowMajorMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

    /// @p S, @p walls and @p q must outlive this object.
    ActiveSetFactorisation(const RowMajorMatrix                                   &S,
                           const std::vector<FrictionContactProblem::RankOneTerm> &walls,
                           const Eigen::VectorXd                                  &q);
    ~ActiveSetFactorisation();

    /// x with N_AA x_A = -q_A on the contacts where @p active is set, 0 elsewhere;
    /// false where N_AA is not numerically positive definite.
    bool
    solve(const std::vector<char> &active, Eigen::VectorXd &x);

    /// To be called after the entries of q changed (S and the walls did not): the
    /// factor and the columns met so far stay, only S_BB^-1 q_B is solved again.
    void
    right_hand_side_changed();

    /// N x (S x and the walls' terms)
    Eigen::VectorXd
    apply_N(const Eigen::VectorXd &x) const;

    /// factorisations of S_BB (or N_AA where S_AA is singular) so far
    unsigned int
    factorisations() const;

    /// The settings of the supernodal factorisation: AMD ordering only (the default
    /// strategy would also try METIS where the fill is high), nothing printed (a
    /// non-positive pivot is an answer, not an error). Shared with bench_contact,
    /// which times that factorisation alone.
    static void
    set_supernodal_options(cholmod_common_struct &common);

    /// What one supernodal factorisation of S_BB costs in solves with its factor (one
    /// column S_BB^-1 v each), from its flops and the entries of S_BB's lower triangle
    /// and of L (CHOLMOD's fl and lnz): the budget of new columns after which a set is
    /// factorised and becomes the base. bench_contact (section 2) prints it beside the
    /// measured ratio.
    static double
    supernodal_solves_per_factorisation(double flops,
                                        double matrix_entries,
                                        double factor_entries);

  private:
    class Implementation;
    std::unique_ptr<Implementation> implementation;
  };
} // namespace softgrain
