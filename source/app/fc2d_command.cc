// softgrain --solve-fc2d: a Siconos fc2d problem through the contact solvers, with
// no deal.II, MPI or scene (the front end of the executable runs it by itself).
#include <softgrain/app/fc2d_command.h>
#include <softgrain/base/command_options.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/shortened_text.h>
#include <softgrain/base/wall_clock.h>
#include <softgrain/contact/frictional_active_set_solver.h>
#include <softgrain/contact/nlgs_solver.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace softgrain
{
  namespace
  {
    /// softgrain --solve-fc2d FILE [options]: one line of results, optionally r and u.
    int
    solve_fc2d(const int          argc,
               const char *const *argv,
               std::ostream      &out,
               std::ostream      &err)
    {
      if (argc < 3)
        throw InputError("--solve-fc2d needs a problem file");
      const std::string      file = argv[2];
      NlgsSolver::Parameters parameters;
      parameters.max_iterations = 100000;
      std::string output;
      bool        active_set = false;
      for (int a = 3; a < argc; a += 2)
        {
          const std::string option = argv[a];
          if (a + 1 >= argc)
            throw InputError("option " + option + " needs a value");
          if (option == "--tolerance")
            parameters.tolerance = number_option(option, argv[a + 1], 1e-16, 1);
          else if (option == "--max-iterations")
            parameters.max_iterations = static_cast<unsigned int>(
                number_option(option, argv[a + 1], 1, 1e8, true));
          else if (option == "--relaxation")
            parameters.relaxation = number_option(option, argv[a + 1], 0.05, 1.95);
          else if (option == "--output")
            output = argv[a + 1];
          else if (option == "--method")
            {
              const std::string method = argv[a + 1];
              if (method != "nlgs" && method != "active-set")
                throw InputError("--method must be nlgs or active-set, not '" +
                                 shortened(method) + "'");
              active_set = method == "active-set";
            }
          else
            throw InputError("unknown option " + shortened(option) + " for --solve-fc2d");
        }
      // before the solve, and before anything is written
      std::error_code not_there;
      if (!output.empty() && std::filesystem::is_directory(output, not_there))
        throw InputError("--output '" + shortened(output) +
                         "' is a directory, not a file");
      const FrictionContactProblem problem = read_fc2d(file);
      Eigen::VectorXd              r, u;
      NlgsSolver::Result           result;
      if (active_set)
        {
          // (the NLGS's Result: iterations are the linear systems solved)
          const WallClock clock;
          const auto      sets = FrictionalActiveSetSolver::solve(
              problem, r, u, parameters.tolerance, parameters.max_iterations);
          result.seconds    = clock.seconds();
          result.iterations = sets.iterations;
          result.error      = sets.error;
          result.converged  = sets.converged;
        }
      else
        result = NlgsSolver(parameters).solve(problem, r, u);
      double sum_rn = 0;
      for (unsigned int i = 0; i < problem.n_contacts; ++i)
        sum_rn += r(2 * i);
      out << "contacts=" << problem.n_contacts << " iterations=" << result.iterations
          << std::setprecision(6) << " error=" << result.error
          << " seconds=" << result.seconds << std::setprecision(16)
          << " sum_rn=" << sum_rn << std::endl;
      if (!output.empty())
        {
          std::ostringstream csv;
          csv << "contact,r_n,r_t,u_n,u_t\n" << std::setprecision(17);
          for (unsigned int i = 0; i < problem.n_contacts; ++i)
            csv << i << ',' << r(2 * i) << ',' << r(2 * i + 1) << ',' << u(2 * i) << ','
                << u(2 * i + 1) << '\n';
          // through a temporary file, so an earlier output is never left half written
          const std::string temporary = output + ".tmp";
          {
            std::ofstream file_out(temporary);
            file_out << csv.str();
            file_out.close();
            if (!file_out)
              {
                std::error_code ignored;
                std::filesystem::remove(temporary, ignored);
                throw InputError("cannot write --output file '" + shortened(output) +
                                 "'");
              }
          }
          std::error_code error;
          std::filesystem::rename(temporary, output, error);
          if (error)
            {
              std::filesystem::remove(temporary, error);
              throw InputError("cannot write --output file '" + shortened(output) + "'");
            }
        }
      if (!result.converged)
        {
          err << "softgrain: failed: " << (active_set ? "the active set method" : "NLGS")
              << " did not reach the tolerance " << parameters.tolerance << " in "
              << result.iterations << (active_set ? " systems" : " sweeps") << std::endl;
          return 1;
        }
      return 0;
    }
  } // namespace

  int
  fc2d_command(const int          argc,
               const char *const *argv,
               std::ostream      &out,
               std::ostream      &err)
  {
    try
      {
        return solve_fc2d(argc, argv, out, err);
      }
    catch (const std::exception &exc)
      {
        return exit_status_after(exc, exc.what(), err);
      }
  }
} // namespace softgrain
