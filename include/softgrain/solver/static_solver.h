#pragma once

#include <softgrain/body/deformable_body.h>
#include <softgrain/solver/linear_solver.h>

#include <deal.II/fe/component_mask.h>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace softgrain
{
  /// Prescribed displacement on a boundary id, at full load (scaled by the load factor).
  template <int dim> struct DirichletCondition
  {
    types::boundary_id   boundary_id;
    const Function<dim> *values;
    ComponentMask        mask;
  };

  /// Quasi-static equilibrium of one body: load stepping from load factor 0 to 1 with
  /// a Newton solve per step (prm subsections "Newton" and "Load stepping").
  /// Newton: residual and update norms normalised by those of the step's first
  /// iteration (step-44), backtracking line search on the residual norm that also
  /// rejects inadmissible states (J <= 0). Load stepping: a step whose Newton fails is
  /// undone and retried with half the increment, and every cut is reported.
  template <int dim> class StaticSolver
  {
  public:
    struct Parameters
    {
      unsigned int max_newton_iterations = 30;
      double       residual_tolerance    = 1e-10;
      double       update_tolerance      = 1e-8;
      unsigned int max_line_search       = 8;
      bool         line_search           = true;
      unsigned int initial_steps         = 1;
      double       min_increment         = 1e-6;
      double       growth_factor         = 1.5;
      unsigned int max_cuts              = 60;

      LinearSolver::Parameters linear_solver;

      static void
      declare(ParameterHandler &prm);
      void
      parse(ParameterHandler &prm);
    };

    struct StepReport
    {
      unsigned int step                 = 0;
      double       load_factor          = 0;
      unsigned int newton_iterations    = 0;
      unsigned int line_search_halvings = 0;
      unsigned int linear_iterations    = 0;
      double       residual             = 0; ///< final normalised residual
      double       min_J                = 1;
      double       max_J                = 1;
      unsigned int cuts_so_far          = 0;
    };

    struct Result
    {
      std::vector<StepReport>  steps;
      std::vector<std::string> cut_messages;
      unsigned int             newton_iterations = 0;
      double                   assembly_seconds  = 0;
      double                   solve_seconds     = 0;
    };

    StaticSolver(const Parameters &parameters, std::ostream *log);

    /// Brings @p body from its current displacement to equilibrium at full load.
    /// @p on_step is called after every converged step. Throws SolverFailure if the
    /// increment falls below the minimum or the cut limit is reached.
    Result
    solve(DeformableBody<dim>                           &body,
          const std::vector<DirichletCondition<dim>>    &dirichlet,
          const DeadLoad<dim>                           &load,
          const std::function<void(const StepReport &)> &on_step = {});

  private:
    struct NewtonOutcome
    {
      bool           converged            = false;
      unsigned int   iterations           = 0;
      unsigned int   line_search_halvings = 0;
      unsigned int   linear_iterations    = 0;
      double         residual             = 0;
      AssemblyStatus status;
      std::string    failure;
    };

    NewtonOutcome
    newton(DeformableBody<dim>                             &body,
           const std::map<types::global_dof_index, double> &dirichlet_values,
           const DeadLoad<dim>                             &load,
           double                                           load_factor,
           LinearSolver                                    &linear_solver,
           Result                                          &result) const;

    Parameters    settings;
    std::ostream *log;
  };
} // namespace softgrain
