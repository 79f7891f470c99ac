// softgrain --solve-contact-problems: a run's contact problems solved again, for
// studies of the contact solver on the problems a scene makes.
#include <softgrain/app/contact_problem_command.h>
#include <softgrain/base/command_options.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/shortened_text.h>
#include <softgrain/base/wall_clock.h>
#include <softgrain/contact/contact_problem_file.h>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace softgrain
{
  namespace
  {
    int
    solve_contact_problems(const int          argc,
                           const char *const *argv,
                           std::ostream      &out,
                           std::ostream      &err)
    {
      std::vector<std::string>                files;
      std::optional<ContactSolver::ActiveSet> active_set;
      std::optional<double>                   tolerance;
      for (int a = 2; a < argc; ++a)
        {
          const std::string argument = argv[a];
          if (argument.rfind("--", 0) != 0)
            {
              files.push_back(argument);
              continue;
            }
          if (a + 1 >= argc)
            throw InputError("option " + argument + " needs a value");
          const std::string value = argv[++a];
          if (argument == "--tolerance")
            tolerance = number_option(argument, value.c_str(), 1e-16, 1);
          else if (argument == "--active-set")
            {
              if (value != "plain" && value != "proximal")
                throw InputError("--active-set must be plain or proximal, not '" +
                                 shortened(value) + "'");
              active_set = value == "plain" ? ContactSolver::ActiveSet::plain
                                            : ContactSolver::ActiveSet::proximal;
            }
          else
            throw InputError("unknown option " + shortened(argument) +
                             " for --solve-contact-problems");
        }
      if (files.empty())
        throw InputError("--solve-contact-problems needs one or more problem files "
                         "(written by --write-contact-problems)");
      // every file there before the first solve
      for (const auto &file : files)
        {
          std::error_code ec;
          if (!std::filesystem::is_regular_file(file, ec))
            throw InputError("contact problem file '" + shortened(file) +
                             "': no such file");
        }

      out << "file,level,solve,contacts,loaded,sets,primal_sets,factorisations,error,"
             "seconds,run_sets,run_primal_sets,run_factorisations,run_error,"
             "difference,velocity_difference,nlgs_sweeps,run_nlgs_sweeps\n";
      unsigned int sets = 0, primal = 0, factorisations = 0, failed = 0;
      double       seconds = 0, largest_difference = 0, largest_velocity_difference = 0;
      for (const auto &file : files)
        {
          RecordedContactProblem recorded = read_contact_problem(file);
          if (active_set)
            recorded.solver.active_set = *active_set;
          if (tolerance)
            recorded.solver.tolerance = recorded.solver.nlgs.tolerance = *tolerance;
          Eigen::VectorXd     r = recorded.warm_start;
          const ContactSolver solver(recorded.solver);
          const WallClock     clock;
          const auto          result = solver.solve(recorded.problem, r);
          const double        s      = clock.seconds();
          unsigned int        loaded = 0;
          for (unsigned int i = 0; i < recorded.problem.n_contacts; ++i)
            loaded += r(2 * i) > 0;
          const double scale = std::max(recorded.answer.lpNorm<Eigen::Infinity>(),
                                        std::numeric_limits<double>::min());
          const double difference =
              (r - recorded.answer).lpNorm<Eigen::Infinity>() / scale;
          // where rows are redundant the impulses are not unique, the velocities are
          const Eigen::VectorXd u     = recorded.problem.velocity(r),
                                u_run = recorded.problem.velocity(recorded.answer);
          const double velocity_difference =
              (u - u_run).lpNorm<Eigen::Infinity>() /
              std::max(recorded.problem.q.lpNorm<Eigen::Infinity>(),
                       std::numeric_limits<double>::min());
          const ContactSolver::Result &run = recorded.result;
          out << std::filesystem::path(file).filename().string() << ',' << recorded.level
              << ',' << recorded.solve << ',' << recorded.problem.n_contacts << ','
              << loaded << ',' << result.active_set_iterations << ','
              << result.primal_iterations << ',' << result.active_set_factorisations
              << ',' << std::setprecision(6) << result.error << ',' << s << ','
              << run.active_set_iterations << ',' << run.primal_iterations << ','
              << run.active_set_factorisations << ',' << run.error << ',' << difference
              << ',' << velocity_difference << ',' << result.nlgs_sweeps << ','
              << run.nlgs_sweeps << '\n';
          sets += result.active_set_iterations;
          primal += result.primal_iterations;
          factorisations += result.active_set_factorisations;
          seconds += s;
          largest_difference = std::max(largest_difference, difference);
          largest_velocity_difference =
              std::max(largest_velocity_difference, velocity_difference);
          failed += !result.converged;
        }
      out.flush();
      err << files.size() << " contact problems: " << sets << " sets, " << primal
          << " primal sets, " << factorisations << " factorisations, "
          << std::setprecision(4) << seconds
          << " s; largest difference from the run's answers " << largest_difference
          << " (impulses), " << largest_velocity_difference << " (velocities)";
      if (failed > 0)
        err << "; " << failed << " did not converge";
      err << std::endl;
      return failed > 0 ? 1 : 0;
    }
  } // namespace

  int
  contact_problem_command(const int          argc,
                          const char *const *argv,
                          std::ostream      &out,
                          std::ostream      &err)
  {
    try
      {
        return solve_contact_problems(argc, argv, out, err);
      }
    catch (const std::exception &exc)
      {
        return exit_status_after(exc, exc.what(), err);
      }
  }
} // namespace softgrain
