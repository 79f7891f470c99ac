#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <memory>
#include <string>
#include <vector>

namespace softgrain
{
  using namespace dealii;

  /// The linear solver for one body's tangent system (prm subsection "Linear solver"):
  /// a Trilinos Amesos direct factorisation by default, CG or GMRES preconditioned with
  /// ML algebraic multigrid for large single-body meshes, UMFPACK as a reference.
  /// factorize() does the expensive part (factorisation or AMG setup) once; solve()
  /// may then be called for many right-hand sides.
  class LinearSolver
  {
  public:
    enum class Method
    {
      direct,
      cg_amg,
      gmres_amg,
      umfpack
    };

    struct Parameters
    {
      Method       method         = Method::direct;
      std::string  direct_package = "Amesos_Klu";
      double       tolerance      = 1e-12;
      unsigned int max_iterations = 5000;

      static void
      declare(ParameterHandler &prm);
      void
      parse(ParameterHandler &prm);
    };

    explicit LinearSolver(const Parameters &parameters);
    ~LinearSolver();

    /// Rigid-body/constant modes for the AMG (one vector of n_dofs per mode); empty
    /// means ML's default.
    void
    set_constant_modes(const std::vector<std::vector<bool>> &modes);

    void
    factorize(const TrilinosWrappers::SparseMatrix &matrix);

    /// Solves A x = b with the matrix of the last factorize(). Throws SolverFailure if
    /// an iterative method does not reach its tolerance.
    void
    solve(Vector<double> &x, const Vector<double> &b);

    /// Iterations of the last solve (1 for direct methods).
    unsigned int
    last_iterations() const
    {
      return iterations;
    }

    const Parameters &
    parameters() const
    {
      return settings;
    }

    static std::string
    method_name(Method method);

  private:
    struct Implementation;
    Parameters                      settings;
    std::unique_ptr<Implementation> impl;
    unsigned int                    iterations = 0;
  };
} // namespace softgrain
