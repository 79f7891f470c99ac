// The command line of softgrain: what main() runs, callable in-process by the tests.
#include <softgrain/app/command_line.h>
#include <softgrain/app/contact_problem_command.h>
#include <softgrain/app/fc2d_command.h>
#include <softgrain/base/command_options.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/interruption.h>
#include <softgrain/base/parameter_file.h>
#include <softgrain/io/checkpoint_file.h>
#include <softgrain/scene/scene.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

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
             "the frictional active set method (semismooth Newton)\n"
             "       a run or --resume with --write-contact-problems N [--from-level L]"
             "\n"
             "                 also write every N-th contact solve from level L on "
             "into the output folder's contact_problems/\n"
             "       softgrain --solve-contact-problems FILE... [--active-set "
             "plain|proximal] [--tolerance T]\n"
             "                 solve those problems again and compare with the run "
             "(CSV)\n";
    }

    /// Whether a command whose first argument is @p first runs, checks or resumes a
    /// scene (and so takes --write-contact-problems).
    bool
    is_a_run(const char *first)
    {
      return first[0] != '-' || std::strcmp(first, "--check") == 0 ||
             std::strcmp(first, "--resume") == 0 ||
             std::strcmp(first, "--write-contact-problems") == 0 ||
             std::strcmp(first, "--from-level") == 0;
    }

    /// The arguments without --write-contact-problems N and --from-level L, which go
    /// into @p recording (InputError if they are malformed).
    std::vector<const char *>
    without_recording_options(const int                         argc,
                              const char *const                *argv,
                              ContactProblemRecorder::Settings &recording)
    {
      std::vector<const char *> rest{argv[0]};
      bool                      from_level = false;
      for (int a = 1; a < argc; ++a)
        {
          const bool every = std::strcmp(argv[a], "--write-contact-problems") == 0;
          if (!every && std::strcmp(argv[a], "--from-level") != 0)
            {
              rest.push_back(argv[a]);
              continue;
            }
          if (a + 1 >= argc)
            throw InputError(std::string("option ") + argv[a] + " needs a value");
          const unsigned int value = static_cast<unsigned int>(
              number_option(argv[a], argv[a + 1], 1, 1e9, true));
          (every ? recording.every : recording.from_level) = value;
          from_level                                       = from_level || !every;
          ++a;
        }
      if (from_level && recording.every == 0)
        throw InputError("--from-level is for --write-contact-problems N");
      return rest;
    }

  } // namespace

  bool
  command_builds_scene(const int argc, const char *const *argv)
  {
    return argc >= 2 && is_a_run(argv[1]);
  }

  int
  command_line(const int          argc_given,
               const char *const *argv_given,
               std::ostream      &out,
               std::ostream      &err)
  {
    const char *const *argv = argv_given;
    int                argc = argc_given;
    try
      {
        if (argc >= 2 && std::strcmp(argv[1], "--solve-contact-problems") == 0)
          return contact_problem_command(argc, argv, out, err);
        // the runs' own options; the other commands take none of them
        ContactProblemRecorder::Settings recording;
        std::vector<const char *>        rest;
        if (command_builds_scene(argc, argv))
          {
            rest = without_recording_options(argc, argv, recording);
            argc = static_cast<int>(rest.size());
            argv = rest.data();
          }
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
          return fc2d_command(argc, argv, out, err);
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
            if (recording.every > 0)
              scene->record_contact_problems(recording);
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
        if (recording.every > 0)
          scene->record_contact_problems(recording);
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
              << "; checkpoint written, go on with: " << argv_given[0] << " --resume "
              << stop.resume_folder << std::endl;
        else
          err << "softgrain: stopped by " << stop.what()
              << "; the files written so far are kept. This run has no checkpoint: "
                 "run the file again to start over"
              << std::endl;
        return 128 + stop.signal;
      }
    catch (const std::exception &exc)
      {
        return exit_status_after(exc, exception_message(exc), err);
      }
    return 0;
  }
} // namespace softgrain
