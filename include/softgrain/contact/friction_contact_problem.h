#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <string>
#include <vector>

namespace softgrain
{
  /// A 2D frictional contact problem in local coordinates: find impulses r and
  /// velocities u = W r + q such that every contact i (entries 2i: normal, 2i+1:
  /// tangent) satisfies Signorini (u_n >= 0, r_n >= 0, u_n r_n = 0) and Coulomb
  /// (|r_t| <= mu_i r_n, sliding opposite to u_t) conditions. This is Siconos' fc2d
  /// problem; the contact layer builds the same object from its Delassus blocks.
  struct FrictionContactProblem
  {
    /// W gets c e e^T over the normal rows of @p contacts: the compliance c = 1/m of a
    /// pressure-controlled wall couples every contact on it. Kept out of the sparse W
    /// so that a Gauss-Seidel sweep stays O(nnz(W) + n_contacts) instead of
    /// O(contacts on the wall^2), and the wall needs no dense block.
    struct RankOneTerm
    {
      double                    coefficient = 0;
      std::vector<unsigned int> contacts;
    };

    unsigned int                                 n_contacts = 0;
    Eigen::SparseMatrix<double, Eigen::RowMajor> W;
    std::vector<RankOneTerm>                     rank_one;
    Eigen::VectorXd                              q;
    Eigen::VectorXd                              mu;
    /// The size of q the error is measured against; negative: ||q||. The contact layer
    /// leaves out the pressure walls' free velocity h P L / m: for a light wall it is
    /// 1e2-1e3 times any velocity of the solution, and the NLGS stopped with the wall's
    /// impulse balance off by that factor times the tolerance (a period-4 jitter of
    /// 1e-3 d of the box at P/E = 0.15, mu = 0.2, which no equilibrium test passed).
    double q_scale = -1;

    /// u = (W + sum of the rank-one terms) r + q
    Eigen::VectorXd
    velocity(const Eigen::VectorXd &r) const;
    /// W with the rank-one terms, dense (for pivoting solvers and tests)
    Eigen::MatrixXd
    dense_delassus() const;
    /// the diagonal of W with the rank-one terms (their c on the normal entries)
    Eigen::VectorXd
    delassus_diagonal() const;
  };

  /// Reads a problem in Siconos' plain fc2d `.dat` format (dense or CSparse storage of
  /// W). Throws InputError naming the file and what is wrong with it.
  FrictionContactProblem
  read_fc2d(const std::string &path);

  /// The natural-map residual (doc/contact.md) (Siconos fc2d with De Saxce's shift):
  /// e_i = r_i - P_K(r_i - (u_i + mu_i |u_t,i| e_n)),
  /// error = ||e|| / max(||r||, ||u||, ||q||) (||q|| or q_scale; absolute when all
  /// three vanish).
  double
  natural_map_error(const FrictionContactProblem &problem,
                    const Eigen::VectorXd        &r,
                    const Eigen::VectorXd        &u);

  /// Projection of (r_n, r_t) onto the Coulomb cone |r_t| <= mu r_n.
  Eigen::Vector2d
  project_on_coulomb_cone(const Eigen::Vector2d &r, double mu);
} // namespace softgrain
