#include <softgrain/base/exceptions.h>
#include <softgrain/solver/linear_solver.h>

#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

namespace softgrain
{
  void
  LinearSolver::Parameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    prm.declare_entry("Method",
                      "direct",
                      Patterns::Selection("direct|cg_amg|gmres_amg|umfpack"),
                      "The static (verification) scenes' linear solver; the contact "
                      "scenes factorise each body with Eigen's sparse LDL^T. direct: "
                      "Trilinos Amesos factorisation; cg_amg / gmres_amg: Krylov with ML "
                      "algebraic multigrid (large single-body meshes); umfpack: deal.II's "
                      "UMFPACK (reference).");
    prm.declare_entry("Direct package",
                      "Amesos_Klu",
                      Patterns::Selection("Amesos_Klu|Amesos_Lapack|Amesos_Mumps"),
                      "Amesos package for Method = direct.");
    prm.declare_entry("Relative tolerance",
                      "1e-12",
                      Patterns::Double(1e-16, 1e-2),
                      "Krylov stopping tolerance relative to the right-hand side [-].");
    prm.declare_entry("Max iterations",
                      "5000",
                      Patterns::Integer(1, 1000000),
                      "Krylov iteration limit [-].");
    prm.leave_subsection();
  }

  void
  LinearSolver::Parameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    const std::string m = prm.get("Method");
    method              = m == "direct"      ? Method::direct
                          : m == "cg_amg"    ? Method::cg_amg
                          : m == "gmres_amg" ? Method::gmres_amg
                                             : Method::umfpack;
    direct_package      = prm.get("Direct package");
    tolerance           = prm.get_double("Relative tolerance");
    max_iterations      = prm.get_integer("Max iterations");
    prm.leave_subsection();
  }

  std::string
  LinearSolver::method_name(const Method method)
  {
    switch (method)
      {
      case Method::direct:
        return "direct";
      case Method::cg_amg:
        return "cg_amg";
      case Method::gmres_amg:
        return "gmres_amg";
      default:
        return "umfpack";
      }
  }

  struct LinearSolver::Implementation
  {
    SolverControl                                   direct_control{1, 0};
    std::unique_ptr<TrilinosWrappers::SolverDirect> direct;
    TrilinosWrappers::PreconditionAMG               amg;
    const TrilinosWrappers::SparseMatrix           *matrix = nullptr;
    std::vector<std::vector<bool>>                  constant_modes;
    SparsityPattern                                 umfpack_pattern;
    SparseMatrix<double>                            umfpack_matrix;
    SparseDirectUMFPACK                             umfpack;
    LinearAlgebra::distributed::Vector<double>      x, b;
  };

  LinearSolver::LinearSolver(const Parameters &parameters)
      : settings(parameters)
      , impl(std::make_unique<Implementation>())
  {
  }

  LinearSolver::~LinearSolver() = default;

  void
  LinearSolver::set_constant_modes(const std::vector<std::vector<bool>> &modes)
  {
    impl->constant_modes = modes;
  }

  void
  LinearSolver::factorize(const TrilinosWrappers::SparseMatrix &matrix)
  {
    impl->matrix = &matrix;
    switch (settings.method)
      {
      case Method::direct:
        impl->direct = std::make_unique<TrilinosWrappers::SolverDirect>(
            impl->direct_control,
            TrilinosWrappers::SolverDirect::AdditionalData(false,
                                                           settings.direct_package));
        impl->direct->initialize(matrix);
        break;
      case Method::cg_amg:
      case Method::gmres_amg:
        {
          TrilinosWrappers::PreconditionAMG::AdditionalData data;
          data.elliptic              = true;
          data.higher_order_elements = true;
          data.smoother_sweeps       = 2;
          data.aggregation_threshold = 1e-4;
          data.constant_modes        = impl->constant_modes;
          impl->amg.initialize(matrix, data);
          break;
        }
      case Method::umfpack:
        {
          // copy into deal.II's format: UMFPACK is a reference, not the fast path
          DynamicSparsityPattern dsp(matrix.m(), matrix.n());
          for (unsigned int row = 0; row < matrix.m(); ++row)
            for (auto it = matrix.begin(row); it != matrix.end(row); ++it)
              dsp.add(row, it->column());
          impl->umfpack_pattern.copy_from(dsp);
          impl->umfpack_matrix.reinit(impl->umfpack_pattern);
          for (unsigned int row = 0; row < matrix.m(); ++row)
            for (auto it = matrix.begin(row); it != matrix.end(row); ++it)
              impl->umfpack_matrix.set(row, it->column(), it->value());
          impl->umfpack.initialize(impl->umfpack_matrix);
          break;
        }
      }
  }

  void
  LinearSolver::solve(Vector<double> &x, const Vector<double> &b)
  {
    if (impl->matrix == nullptr)
      throw std::logic_error("LinearSolver::solve before factorize");
    switch (settings.method)
      {
      case Method::direct:
        {
          impl->x.reinit(b.size());
          impl->b.reinit(b.size());
          std::copy(b.begin(), b.end(), impl->b.begin());
          impl->direct->solve(impl->x, impl->b);
          x.reinit(b.size(), true);
          std::copy(impl->x.begin(), impl->x.end(), x.begin());
          iterations = 1;
          break;
        }
      case Method::cg_amg:
      case Method::gmres_amg:
        {
          SolverControl control(settings.max_iterations,
                                settings.tolerance * std::max(b.l2_norm(), 1e-300));
          x.reinit(b.size());
          try
            {
              if (settings.method == Method::cg_amg)
                {
                  TrilinosWrappers::SolverCG cg(control);
                  cg.solve(*impl->matrix, x, b, impl->amg);
                }
              else
                {
                  TrilinosWrappers::SolverGMRES gmres(control);
                  gmres.solve(*impl->matrix, x, b, impl->amg);
                }
            }
          catch (const std::exception &exc)
            {
              (void)exc;
              throw SolverFailure("linear solver " + method_name(settings.method) +
                                  " did not reach the relative tolerance " +
                                  std::to_string(settings.tolerance) + " in " +
                                  std::to_string(settings.max_iterations) +
                                  " iterations");
            }
          iterations = control.last_step();
          break;
        }
      case Method::umfpack:
        x = b;
        impl->umfpack.solve(x);
        iterations = 1;
        break;
      }
  }
} // namespace softgrain
