#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <string>

namespace softgrain
{
  /// A 2D frictional contact problem in local coordinates: find impulses r and
  /// velocities u = W r + q such that every contact i (entries 2i: normal, 2i+1:
  /// tangent) satisfies Signorini (u_n >= 0, r_n >= 0, u_n r_n = 0) and Coulomb
  /// (|r_t| <= mu_i r_n, sliding opposite to u_t) conditions. This is Siconos' fc2d
  /// problem; the contact layer builds the same object from its Delassus blocks.
  struct FrictionContactProblem
  {
    unsigned int                                 n_contacts = 0;
    Eigen::SparseMatrix<double, Eigen::RowMajor> W;
    Eigen::VectorXd                              q;
    Eigen::VectorXd                              mu;
  };

  /// Reads a problem in Siconos' plain fc2d `.dat` format (dense or CSparse storage of
  /// W). Throws InputError naming the file and what is wrong with it.
  FrictionContactProblem
  read_fc2d(const std::string &path);

  /// The natural-map residual of DESIGN.md (Siconos fc2d with De Saxce's shift):
  /// e_i = r_i - P_K(r_i - (u_i + mu_i |u_t,i| e_n)),
  /// error = ||e|| / max(||r||, ||u||, ||q||) (absolute when all three vanish).
  double
  natural_map_error(const FrictionContactProblem &problem,
                    const Eigen::VectorXd        &r,
                    const Eigen::VectorXd        &u);

  /// Projection of (r_n, r_t) onto the Coulomb cone |r_t| <= mu r_n.
  Eigen::Vector2d
  project_on_coulomb_cone(const Eigen::Vector2d &r, double mu);
} // namespace softgrain
