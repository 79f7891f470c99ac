#include <softgrain/base/exceptions.h>

#include <deal.II/base/exceptions.h>

#include <sstream>

namespace softgrain
{
  std::string
  exception_message(const std::exception &exc)
  {
    if (const auto *deal_exc = dynamic_cast<const dealii::ExceptionBase *>(&exc))
      {
        std::ostringstream out;
        deal_exc->print_info(out);
        std::string text = out.str();
        // collapse deal.II's indentation and line breaks into one line
        std::string line;
        bool        space = false;
        for (const char c : text)
          {
            if (c == '\n' || c == '\t' || c == ' ')
              space = !line.empty();
            else
              {
                if (space)
                  line += ' ';
                line += c;
                space = false;
              }
          }
        if (!line.empty())
          return line;
      }
    return exc.what();
  }
} // namespace softgrain
