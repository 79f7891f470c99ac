#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_file.h>
#include <softgrain/base/parameter_helpers.h>

#include <deal.II/base/utilities.h>

namespace softgrain
{
  namespace
  {
    /// the entries of a comma-separated list; an empty entry ("1,,2", "1,") is an
    /// error, not a shorter list
    std::vector<std::string>
    split_list(const std::string &text, const std::string &name)
    {
      if (dealii::Utilities::trim(text).empty())
        throw InputError("parameter '" + name + "': the list is empty");
      std::vector<std::string> items;
      std::size_t              begin = 0;
      while (true)
        {
          const std::size_t comma = text.find(',', begin);
          const std::string item  = dealii::Utilities::trim(
              text.substr(begin, comma == std::string::npos ? comma : comma - begin));
          if (item.empty())
            throw InputError("parameter '" + name + "': entry " +
                             std::to_string(items.size() + 1) + " of '" +
                             shortened(text) + "' is empty");
          items.push_back(item);
          if (comma == std::string::npos)
            return items;
          begin = comma + 1;
        }
    }
  } // namespace

  std::vector<unsigned int>
  parse_unsigned_list(const std::string &text,
                      const std::string &name,
                      const unsigned int min,
                      const unsigned int max)
  {
    std::vector<unsigned int> values;
    for (const std::string &item : split_list(text, name))
      {
        std::size_t end = 0;
        long        v   = -1;
        try
          {
            v = std::stol(item, &end);
          }
        catch (...)
          {
            end = 0;
          }
        if (end != item.size() || v < static_cast<long>(min) ||
            v > static_cast<long>(max))
          throw InputError("parameter '" + name + "': entry '" + shortened(item) +
                           "' is not an integer in [" + std::to_string(min) + ", " +
                           std::to_string(max) + "]");
        values.push_back(static_cast<unsigned int>(v));
      }
    if (values.empty())
      throw InputError("parameter '" + name + "': the list is empty");
    return values;
  }

  std::vector<double>
  parse_double_list(const std::string &text,
                    const std::string &name,
                    const double       min,
                    const double       max)
  {
    std::vector<double> values;
    for (const std::string &item : split_list(text, name))
      {
        std::size_t end = 0;
        double      v   = 0;
        try
          {
            v = std::stod(item, &end);
          }
        catch (...)
          {
            end = 0;
          }
        if (end != item.size() || !(v >= min && v <= max))
          throw InputError("parameter '" + name + "': entry '" + shortened(item) +
                           "' is not a number in [" + std::to_string(min) + ", " +
                           std::to_string(max) + "]");
        values.push_back(v);
      }
    if (values.empty())
      throw InputError("parameter '" + name + "': the list is empty");
    return values;
  }
} // namespace softgrain

#include <map>

namespace softgrain
{
  namespace
  {
    /// old "Subsection/Name" -> new "Subsection/Name"
    const std::map<std::string, std::string> &
    moved_parameters()
    {
      static const std::map<std::string, std::string> moved = {
          {"Time integration/Time step", "Time step control/Time step"},
          {"Time integration/Minimum time step", "Time step control/Minimum time step"},
          {"Time integration/Density", "Material/Density"}};
      return moved;
    }
  } // namespace

  std::string
  moved_parameter_message(const std::string &where, const std::string &full_path)
  {
    const auto moved = moved_parameters().find(full_path);
    if (moved == moved_parameters().end())
      return "";
    return where + ": parameter '" + full_path + "' has moved to '" + moved->second + "'";
  }
} // namespace softgrain
