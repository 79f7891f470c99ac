// The command line of softgrain: what main() runs, callable in-process by the tests.
#include <softgrain/app/command_line.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/interruption.h>
#include <softgrain/base/parameter_file.h>
#include <softgrain/contact/frictional_active_set_solver.h>
#include <softgrain/contact/nlgs_solver.h>
#include <softgrain/io/checkpoint_file.h>
#include <softgrain/scene/scene.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <chrono>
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
    /// Every parameter as a runnable prm file: documentation, allowed values and the
    /// default as the value (from ParameterHandler's JSON description).
    void
    print_parameter_tree(const boost::property_tree::ptree &tree,
                         const std::string                 &indent,
                         std::ostream                      &out)
    {
      for (const auto &[name, node] : tree)
        {
          if (node.count("value") > 0)
            {
              out << indent << "# " << node.get<std::string>("documentation") << "\n"
                  << indent
                  << "# allowed: " << node.get<std::string>("pattern_description") << "\n"
                  << indent << "set " << name << " = "
                  << node.get<std::string>("default_value") << "\n\n";
            }
          else
            {
              out << indent << "subsection " << name << "\n";
              print_parameter_tree(node, indent + "  ", out);
              out << indent << "end\n\n";
            }
        }
    }

    void
    print_usage(std::ostream &err)
    {
      err << "usage: softgrain FILE.prm       run the scene the file describes\n"
             "       softgrain --check FILE.prm   read the file and build its scene "
             "without running it\n"
             "       softgrain --resume DIR   go on with the contact scene run whose "
             "output folder is DIR, from its newest checkpoint\n"
             "       softgrain --print-parameters   every parameter with default, "
             "range and documentation\n"
             "       softgrain --solve-fc2d FILE.dat [--tolerance T] "
             "[--max-iterations N] [--relaxation W] [--method nlgs|active-set] "
             "[--output FILE.csv]\n"
             "                 solve a Siconos fc2d problem with the NLGS (default) or "
             "the frictional active set method (semismooth Newton)\n";
    }

    /// the value of option @p name: a number in [low, high], an integer if asked
    double
    number_option(const std::string &name,
                  const char        *text,
                  const double       low,
                  const double       high,
                  const bool         integer = false)
    {
      try
        {
          std::size_t  used  = 0;
          const double value = std::stod(text, &used);
          if (used == std::strlen(text) && value >= low && value <= high &&
              (!integer || value == std::floor(value)))
            return value;
        }
      catch (const std::exception &)
        {
        }
      std::ostringstream s;
      s << "option " << name << ": '" << shortened(text) << "' is not "
        << (integer ? "an integer" : "a number") << " in [" << low << ", " << high << "]";
      throw InputError(s.str());
    }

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
          const auto start = std::chrono::steady_clock::now();
          const auto sets =
              FrictionalActiveSetSolver::solve(problem,
                                               r,
                                               u,
                                               parameters.tolerance,
                                               parameters.max_iterations);
          result.seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                  .count();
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

  bool
  command_builds_scene(const int argc, const char *const *argv)
  {
    if (argc < 2)
      return false;
    const char *first = argv[1];
    return first[0] != '-' || std::strcmp(first, "--check") == 0 ||
           std::strcmp(first, "--resume") == 0;
  }

  int
  command_line(const int          argc,
               const char *const *argv,
               std::ostream      &out,
               std::ostream      &err)
  {
    try
      {
        if (argc == 2 && std::strcmp(argv[1], "--print-parameters") == 0)
          {
            dealii::ParameterHandler prm;
            scenes::declare_parameters(prm);
            std::stringstream json;
            prm.print_parameters(json, dealii::ParameterHandler::JSON);
            boost::property_tree::ptree tree;
            boost::property_tree::read_json(json, tree);
            print_parameter_tree(tree, "", out);
            return 0;
          }
        if (argc >= 2 && std::strcmp(argv[1], "--solve-fc2d") == 0)
          return solve_fc2d(argc, argv, out, err);
        if (argc >= 2 && std::strcmp(argv[1], "--resume") == 0)
          {
            if (argc != 3)
              throw InputError("--resume needs the output folder of the run");
            const std::filesystem::path folder(argv[2]);
            std::error_code             ec;
            if (!std::filesystem::is_directory(folder, ec))
              throw InputError("--resume '" + shortened(argv[2]) + "': no such folder");
            if (!std::filesystem::exists(folder / "parameters.prm", ec) ||
                !CheckpointFile::exists_in(folder.string()))
              throw InputError("--resume '" + shortened(argv[2]) +
                               "': not the folder of a run with a checkpoint (it needs "
                               "parameters.prm and checkpoint.bin)");
            dealii::ParameterHandler prm;
            const ParameterFile      files =
                scenes::read_parameter_file(prm, (folder / "parameters.prm").string());
            // the folder as it is called now
            prm.set("Output directory", folder.string());
            std::unique_ptr<Scene> scene;
            try
              {
                scene = scenes::create(prm);
              }
            catch (const InputError &error)
              {
                throw InputError(files.located(error.what()));
              }
            interruption::install();
            scene->resume();
            return 0;
          }
        const bool check = argc == 3 && std::strcmp(argv[1], "--check") == 0;
        if (!check && (argc != 2 || argv[1][0] == '-'))
          {
            print_usage(err);
            return 2;
          }
        const std::string        file = argv[check ? 2 : 1];
        dealii::ParameterHandler prm;
        auto                     scene = scenes::create_from_file(prm, file);
        if (check)
          {
            out << file << ": valid (Scene = " << prm.get("Scene") << ")" << std::endl;
            return 0;
          }
        interruption::install();
        scene->run();
      }
    catch (const Interrupted &stop)
      {
        if (!stop.resume_folder.empty())
          err << "softgrain: stopped by " << stop.what()
              << "; checkpoint written, go on with: " << argv[0] << " --resume "
              << stop.resume_folder << std::endl;
        else
          err << "softgrain: stopped by " << stop.what()
              << "; the files written so far are kept. This run has no checkpoint: "
                 "run the file again to start over"
              << std::endl;
        return 128 + stop.signal;
      }
    catch (const InputError &error)
      {
        err << "softgrain: input error: " << error.what() << std::endl;
        return 2;
      }
    catch (const SolverFailure &failure)
      {
        err << "softgrain: failed: " << failure.what() << std::endl;
        return 1;
      }
    catch (const std::exception &exc)
      {
        err << "softgrain: error: " << exception_message(exc) << std::endl;
        return 1;
      }
    return 0;
  }
} // namespace softgrain
