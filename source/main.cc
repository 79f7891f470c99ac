// softgrain: soft granular assemblies with deal.II and non-smooth contact dynamics.
#include <softgrain/base/exceptions.h>
#include <softgrain/scene/scene.h>

#include <deal.II/base/mpi.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cstring>
#include <iostream>
#include <sstream>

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
                << indent << "# allowed: " << node.get<std::string>("pattern_description")
                << "\n"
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
  print_usage()
  {
    std::cerr << "usage: softgrain FILE.prm       run the scene the file describes\n"
                 "       softgrain --print-parameters   every parameter with default, "
                 "range and documentation\n";
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  try
    {
      if (argc == 2 && std::strcmp(argv[1], "--print-parameters") == 0)
        {
          dealii::ParameterHandler prm;
          softgrain::scenes::declare_parameters(prm);
          std::stringstream json;
          prm.print_parameters(json, dealii::ParameterHandler::JSON);
          boost::property_tree::ptree tree;
          boost::property_tree::read_json(json, tree);
          print_parameter_tree(tree, "", std::cout);
          return 0;
        }
      if (argc != 2 || argv[1][0] == '-')
        {
          print_usage();
          return 2;
        }
      dealii::ParameterHandler prm;
      auto                     scene = softgrain::scenes::create_from_file(prm, argv[1]);
      scene->run();
    }
  catch (const softgrain::InputError &error)
    {
      std::cerr << "softgrain: input error: " << error.what() << std::endl;
      return 2;
    }
  catch (const softgrain::SolverFailure &failure)
    {
      std::cerr << "softgrain: failed: " << failure.what() << std::endl;
      return 1;
    }
  catch (const std::exception &exc)
    {
      std::cerr << "softgrain: error: " << softgrain::exception_message(exc) << std::endl;
      return 1;
    }
  return 0;
}
