#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_helpers.h>

#include <deal.II/base/utilities.h>

namespace softgrain
{
  namespace
  {
    std::vector<std::string>
    split_list(const std::string &text)
    {
      std::vector<std::string> items;
      for (const std::string &item : dealii::Utilities::split_string_list(text, ','))
        if (!item.empty())
          items.push_back(item);
      return items;
    }
  } // namespace

  std::vector<unsigned int>
  parse_unsigned_list(const std::string &text,
                      const std::string &name,
                      const unsigned int min,
                      const unsigned int max)
  {
    std::vector<unsigned int> values;
    for (const std::string &item : split_list(text))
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
          throw InputError("parameter '" + name + "': entry '" + item +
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
    for (const std::string &item : split_list(text))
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
          throw InputError("parameter '" + name + "': entry '" + item +
                           "' is not a number in [" + std::to_string(min) + ", " +
                           std::to_string(max) + "]");
        values.push_back(v);
      }
    if (values.empty())
      throw InputError("parameter '" + name + "': the list is empty");
    return values;
  }
} // namespace softgrain
