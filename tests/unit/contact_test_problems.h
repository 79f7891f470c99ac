// Contact problems for the solver tests: the fc2d files of Siconos (where the folder
// SOFTGRAIN_FC2D_DIR is present), an independent solve by enumeration, random SPD
// Delassus blocks.
#pragma once

#include <softgrain/contact/friction_contact_problem.h>

#include <Eigen/Dense>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace softgrain::test_problems
{
  inline const std::string fc2d_folder = std::string(SOFTGRAIN_FC2D_DIR) + "/";

  /// The problem file, or an empty string (the test then skips, naming the folder)
  /// where the fc2d folder is absent.
  inline std::string
  fc2d_file(const std::string &name)
  {
    const std::string path = fc2d_folder + name;
    return std::filesystem::exists(path) ? path : std::string();
  }

  /// Independent solve by enumeration: every combination of the four branches per
  /// contact gives a linear system; the admissible solutions are kept.
  inline std::vector<Eigen::VectorXd>
  enumerate_solutions(const FrictionContactProblem &problem)
  {
    const unsigned int           nc = problem.n_contacts, n = 2 * nc;
    const Eigen::MatrixXd        W = Eigen::MatrixXd(problem.W);
    std::vector<Eigen::VectorXd> solutions;
    unsigned int                 combinations = 1;
    for (unsigned int i = 0; i < nc; ++i)
      combinations *= 4;
    for (unsigned int c = 0; c < combinations; ++c)
      {
        Eigen::MatrixXd           A = Eigen::MatrixXd::Zero(n, n);
        Eigen::VectorXd           b = Eigen::VectorXd::Zero(n);
        std::vector<unsigned int> status(nc);
        for (unsigned int i = 0, code = c; i < nc; ++i, code /= 4)
          status[i] = code % 4;
        for (unsigned int i = 0; i < nc; ++i)
          {
            const unsigned int N = 2 * i, T = 2 * i + 1;
            if (status[i] == 0) // open
              A(N, N) = A(T, T) = 1;
            else if (status[i] == 1) // stick: u = 0
              {
                A.row(N) = W.row(N);
                A.row(T) = W.row(T);
                b(N)     = -problem.q(N);
                b(T)     = -problem.q(T);
              }
            else // slide: u_n = 0, r_t = s mu r_n
              {
                const double s = status[i] == 2 ? 1.0 : -1.0;
                A.row(N)       = W.row(N);
                b(N)           = -problem.q(N);
                A(T, T)        = 1;
                A(T, N)        = -s * problem.mu(i);
              }
          }
        const Eigen::VectorXd r = A.fullPivLu().solve(b);
        if ((A * r - b).norm() > 1e-10 * (1 + b.norm()))
          continue;
        const Eigen::VectorXd u = W * r + problem.q;
        if (natural_map_error(problem, r, u) < 1e-12)
          solutions.push_back(r);
      }
    return solutions;
  }
  /// A random body part of W: B B^T / n kept on a band of half-width @p band (sparse),
  /// plus @p shift times the identity (SPD).
  inline Eigen::MatrixXd
  random_banded_spd(std::mt19937      &generator,
                    const unsigned int n,
                    const unsigned int band,
                    const double       shift)
  {
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    Eigen::MatrixXd                        B(n, n);
    for (long i = 0; i < B.size(); ++i)
      B.data()[i] = uniform(generator);
    Eigen::MatrixXd body = B * B.transpose() / n;
    for (long i = 0; i < body.rows(); ++i)
      for (long j = 0; j < body.cols(); ++j)
        if (std::abs(i - j) > long(band))
          body(i, j) = 0;
    return body + shift * Eigen::MatrixXd::Identity(n, n);
  }
} // namespace softgrain::test_problems
