#include <softgrain/base/exceptions.h>
#include <softgrain/base/interruption.h>
#include <softgrain/solver/static_solver.h>

#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace softgrain
{
  template <int dim>
  void
  StaticSolver<dim>::Parameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Newton");
    prm.declare_entry("Max iterations",
                      "30",
                      Patterns::Integer(1, 1000),
                      "Newton iterations per load step before the step is cut [-].");
    prm.declare_entry("Residual tolerance",
                      "1e-10",
                      Patterns::Double(1e-16, 1e-2),
                      "Residual norm relative to the step's first residual [-].");
    prm.declare_entry("Update tolerance",
                      "1e-8",
                      Patterns::Double(1e-16, 1e-2),
                      "Update norm relative to the step's first update [-].");
    prm.declare_entry("Line search",
                      "true",
                      Patterns::Bool(),
                      "Backtrack when both the potential energy and the residual norm "
                      "grow; false: plain Newton (backtracking only out of J <= 0).");
    prm.declare_entry("Max line search halvings",
                      "8",
                      Patterns::Integer(0, 30),
                      "Backtracking halvings of the Newton update before the step is "
                      "cut [-].");
    prm.leave_subsection();
    prm.enter_subsection("Load stepping");
    prm.declare_entry("Initial steps",
                      "1",
                      Patterns::Integer(1, 100000),
                      "Load steps from load factor 0 to 1 if no step is cut [-].");
    prm.declare_entry("Minimum increment",
                      "1e-6",
                      Patterns::Double(1e-14, 1),
                      "Smallest load-factor increment before the run fails [-].");
    prm.declare_entry("Growth factor",
                      "1.5",
                      Patterns::Double(1, 10),
                      "Increment growth after a converged step, capped at the initial "
                      "increment [-].");
    prm.declare_entry("Max cuts",
                      "60",
                      Patterns::Integer(0, 10000),
                      "Total step cuts before the run fails [-].");
    prm.leave_subsection();
    LinearSolver::Parameters::declare(prm);
  }

  template <int dim>
  void
  StaticSolver<dim>::Parameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Newton");
    max_newton_iterations = prm.get_integer("Max iterations");
    residual_tolerance    = prm.get_double("Residual tolerance");
    update_tolerance      = prm.get_double("Update tolerance");
    max_line_search       = prm.get_integer("Max line search halvings");
    line_search           = prm.get_bool("Line search");
    prm.leave_subsection();
    prm.enter_subsection("Load stepping");
    initial_steps = prm.get_integer("Initial steps");
    min_increment = prm.get_double("Minimum increment");
    growth_factor = prm.get_double("Growth factor");
    max_cuts      = prm.get_integer("Max cuts");
    prm.leave_subsection();
    linear_solver.parse(prm);
  }

  template <int dim>
  StaticSolver<dim>::StaticSolver(const Parameters &parameters, std::ostream *log_stream)
      : settings(parameters)
      , log(log_stream)
  {
  }

  namespace
  {
    /// Hanging nodes plus Dirichlet DoFs whose inhomogeneity is the increment that
    /// brings them from @p state to load_factor * target.
    void
    make_update_constraints(const AffineConstraints<double> &hanging_nodes,
                            const std::map<types::global_dof_index, double> &target,
                            const double                                     load_factor,
                            const Vector<double>                            &state,
                            AffineConstraints<double>                       &constraints)
    {
      constraints.clear();
      for (const auto &[dof, value] : target)
        if (!hanging_nodes.is_constrained(dof))
          {
            constraints.add_line(dof);
            const double increment = load_factor * value - state(dof);
            if (increment != 0.0)
              constraints.set_inhomogeneity(dof, increment);
          }
      constraints.merge(hanging_nodes, AffineConstraints<double>::left_object_wins);
      constraints.close();
    }

    double
    free_norm(const Vector<double> &v, const AffineConstraints<double> &constraints)
    {
      double sum = 0;
      for (unsigned int i = 0; i < v.size(); ++i)
        if (!constraints.is_constrained(i))
          sum += v(i) * v(i);
      return std::sqrt(sum);
    }
  } // namespace

  template <int dim>
  typename StaticSolver<dim>::NewtonOutcome
  StaticSolver<dim>::newton(DeformableBody<dim>                             &body,
                            const std::map<types::global_dof_index, double> &dirichlet,
                            const DeadLoad<dim>                             &load,
                            const double                                     load_factor,
                            LinearSolver &linear_solver,
                            Result       &result) const
  {
    NewtonOutcome                   outcome;
    Vector<double>                 &u     = body.displacement();
    Vector<double>                 &cells = body.cell_fields();
    Vector<double>                  cells_base, d_cells;
    TrilinosWrappers::SparseMatrix &K = body.tangent_matrix();
    Vector<double>                  rhs(u.size()), du(u.size()), trial(u.size());
    AffineConstraints<double>       constraints;
    Timer                           assembly_timer, solve_timer;
    assembly_timer.stop();
    solve_timer.stop();

    auto assemble_at = [&](const Vector<double> &state) {
      make_update_constraints(
          body.hanging_node_constraints(), dirichlet, load_factor, state, constraints);
      assembly_timer.start();
      const AssemblyStatus s =
          body.assemble(state, load, load_factor, constraints, &K, &rhs, nullptr);
      assembly_timer.stop();
      return s;
    };
    auto finish = [&]() {
      result.assembly_seconds += assembly_timer.wall_time();
      result.solve_seconds += solve_timer.wall_time();
      return outcome;
    };

    outcome.status = assemble_at(u);
    if (!outcome.status.admissible)
      {
        outcome.failure = "initial state not admissible (J <= 0)";
        return finish();
      }
    // merit: displacement residual and (three-field) the cell residuals together
    auto merit = [&](const AssemblyStatus &s) {
      const double r = free_norm(rhs, constraints);
      return std::sqrt(r * r + s.cell_residual_sqr);
    };
    double       residual       = merit(outcome.status);
    const double residual_ref   = std::max(residual, 1e-300);
    double       update_ref     = 0;
    double       accepted_scale = outcome.status.force_scale;

    for (unsigned int it = 1; it <= settings.max_newton_iterations; ++it)
      {
        // The first iteration of a step is the predictor for the new load: like an
        // iteration that applies Dirichlet increments it is accepted when admissible,
        // since the residual of a nearly incompressible body grows with kappa |grad u|^2
        // along the linearised step although Newton then converges.
        const bool dirichlet_pending = constraints.has_inhomogeneities() || it == 1;
        if (!constraints.has_inhomogeneities() && residual == 0.0)
          {
            outcome.converged = true;
            break;
          }
        solve_timer.start();
        try
          {
            linear_solver.factorize(K);
            linear_solver.solve(du, rhs);
          }
        catch (const SolverFailure &failure)
          {
            solve_timer.stop();
            outcome.failure = failure.what();
            return finish();
          }
        solve_timer.stop();
        outcome.linear_iterations += linear_solver.last_iterations();
        constraints.distribute(du);
        d_cells    = body.cell_field_increment(du);
        cells_base = cells;

        double       alpha    = 1.0;
        bool         accepted = false;
        const double energy   = outcome.status.energy;
        const double slope    = du * rhs; // -dPi/dalpha at alpha = 0
        for (unsigned int h = 0; h <= settings.max_line_search; ++h)
          {
            trial = u;
            trial.add(alpha, du);
            cells = cells_base;
            cells.add(alpha, d_cells);
            outcome.status = assemble_at(trial);
            if (outcome.status.admissible)
              {
                // backtrack only if both the potential energy (Armijo) and the residual
                // norm get worse: near equilibrium the energy change is below round-off
                const double r = merit(outcome.status);
                const bool   energy_decrease =
                    outcome.status.energy_is_merit && slope > 0 &&
                    outcome.status.energy <= energy - 1e-4 * alpha * slope;
                if (dirichlet_pending || !settings.line_search || energy_decrease ||
                    r <= (1.0 - 1e-4 * alpha) * residual ||
                    r <= settings.residual_tolerance * residual_ref)
                  {
                    residual = r;
                    accepted = true;
                    break;
                  }
              }
            alpha *= 0.5;
            ++outcome.line_search_halvings;
          }
        if (!accepted && !constraints.has_inhomogeneities() &&
            residual < 1e-15 * accepted_scale)
          {
            // no decrease possible: the residual is at its round-off floor
            outcome.converged = true;
            break;
          }
        if (!accepted)
          {
            outcome.failure = outcome.status.admissible
                                  ? "line search found no decrease of the residual"
                                  : "line search could not avoid J <= 0";
            // leave the state as it was; the caller restores the step
            cells = cells_base;
            return finish();
          }
        u.swap(trial);
        accepted_scale     = outcome.status.force_scale;
        outcome.iterations = it;

        // (the cell fields converge with u: their increments are G^T du + residuals
        // that the merit already measures)
        const double update = alpha * du.l2_norm();
        if (it == 1 || update_ref == 0.0)
          update_ref = std::max(update, 1e-300);
        const double residual_error = residual / residual_ref;
        const double update_error   = update / update_ref;
        outcome.residual            = residual_error;
        if (!constraints.has_inhomogeneities() &&
            ((residual_error < settings.residual_tolerance &&
              update_error < settings.update_tolerance) ||
             residual_error < 1e-3 * settings.residual_tolerance))
          {
            outcome.converged = true;
            break;
          }
        // round-off floor: a residual made of terms of size force_scale cannot fall
        // below ~1e-15 force_scale, however tight the relative tolerance
        if (!constraints.has_inhomogeneities() &&
            update_error < settings.update_tolerance &&
            residual < 1e-15 * outcome.status.force_scale)
          {
            outcome.converged = true;
            break;
          }
      }
    if (!outcome.converged && outcome.failure.empty())
      {
        std::ostringstream s;
        s << "Newton did not converge in " << settings.max_newton_iterations
          << " iterations (normalised residual " << outcome.residual << ")";
        outcome.failure = s.str();
      }
    return finish();
  }

  template <int dim>
  typename StaticSolver<dim>::Result
  StaticSolver<dim>::solve(DeformableBody<dim>                           &body,
                           const std::vector<DirichletCondition<dim>>    &dirichlet,
                           const DeadLoad<dim>                           &load,
                           const std::function<void(const StepReport &)> &on_step)
  {
    // full-load Dirichlet values per DoF
    std::map<types::global_dof_index, double> dirichlet_values;
    for (const auto &condition : dirichlet)
      {
        std::map<types::global_dof_index, double> values;
        VectorTools::interpolate_boundary_values(body.mapping(),
                                                 body.dof_handler(),
                                                 condition.boundary_id,
                                                 *condition.values,
                                                 values,
                                                 condition.mask);
        for (const auto &entry : values)
          dirichlet_values.insert(entry); // the first condition naming a DoF wins
      }

    LinearSolver linear_solver(settings.linear_solver);
    if (settings.linear_solver.method == LinearSolver::Method::cg_amg ||
        settings.linear_solver.method == LinearSolver::Method::gmres_amg)
      {
        std::vector<std::vector<bool>> modes;
        DoFTools::extract_constant_modes(
            body.dof_handler(), ComponentMask(dim, true), modes);
        linear_solver.set_constant_modes(modes);
      }

    Result         result;
    const double   max_increment = 1.0 / settings.initial_steps;
    double         increment     = max_increment;
    double         load_factor   = 0.0;
    unsigned int   step          = 0;
    Vector<double> backup, previous_state, backup_cells, previous_cells;
    double         previous_increment = 0;

    while (load_factor < 1.0 - 1e-14)
      {
        if (interruption::requested())
          interruption::stop_if_requested("load step " + std::to_string(step + 1) +
                                          " of the static solve (load factor " +
                                          std::to_string(load_factor) + ")");
        const double target = std::min(1.0, load_factor + increment);
        backup              = body.displacement();
        backup_cells        = body.cell_fields();
        // predictor: linear extrapolation of the last converged increment
        if (previous_increment > 0)
          {
            Vector<double> predicted = body.displacement();
            predicted.add((target - load_factor) / previous_increment, backup);
            predicted.add(-(target - load_factor) / previous_increment, previous_state);
            if (body.jacobian_range(predicted).admissible)
              {
                body.displacement() = predicted;
                body.cell_fields().add((target - load_factor) / previous_increment,
                                       backup_cells);
                body.cell_fields().add(-(target - load_factor) / previous_increment,
                                       previous_cells);
              }
          }
        const NewtonOutcome outcome =
            newton(body, dirichlet_values, load, target, linear_solver, result);
        result.newton_iterations += outcome.iterations;
        if (!outcome.converged)
          {
            body.displacement() = backup;
            body.cell_fields()  = backup_cells;
            std::ostringstream s;
            s << "cut: load step " << load_factor << " -> " << target << " failed ("
              << outcome.failure << "); retrying with increment " << increment / 2;
            result.cut_messages.push_back(s.str());
            if (log)
              *log << "  " << s.str() << std::endl;
            increment /= 2;
            if (increment < settings.min_increment ||
                result.cut_messages.size() > settings.max_cuts)
              throw SolverFailure("load stepping failed at load factor " +
                                  std::to_string(load_factor) + " after " +
                                  std::to_string(result.cut_messages.size()) +
                                  " cuts: " + outcome.failure);
            continue;
          }
        previous_state     = backup;
        previous_cells     = backup_cells;
        previous_increment = target - load_factor;
        load_factor        = target;
        StepReport report;
        report.step                 = ++step;
        report.load_factor          = load_factor;
        report.newton_iterations    = outcome.iterations;
        report.line_search_halvings = outcome.line_search_halvings;
        report.linear_iterations    = outcome.linear_iterations;
        report.residual             = outcome.residual;
        report.min_J                = outcome.status.min_J;
        report.max_J                = outcome.status.max_J;
        report.cuts_so_far          = result.cut_messages.size();
        result.steps.push_back(report);
        if (log)
          *log << "  step " << std::setw(3) << step << "  load " << std::setw(10)
               << load_factor << "  newton " << std::setw(2) << outcome.iterations
               << "  residual " << std::setw(10) << outcome.residual << "  J in ["
               << report.min_J << ", " << report.max_J << "]" << std::endl;
        if (on_step)
          on_step(report);
        increment = std::min(max_increment, increment * settings.growth_factor);
      }
    return result;
  }

  template class StaticSolver<2>;
} // namespace softgrain
