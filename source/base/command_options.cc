#include <softgrain/base/command_options.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/shortened_text.h>

#include <cmath>
#include <cstring>
#include <sstream>

namespace softgrain
{
  double
  number_option(const std::string &name,
                const char        *text,
                const double       low,
                const double       high,
                const bool         integer)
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
} // namespace softgrain
