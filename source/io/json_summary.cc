#include <softgrain/base/exceptions.h>
#include <softgrain/io/json_summary.h>

#include <cmath>
#include <sstream>

namespace softgrain
{
  namespace
  {
    std::string
    number(const double value, const std::string &key)
    {
      if (!std::isfinite(value))
        throw SolverFailure("non-finite value for summary key '" + key + "'");
      std::ostringstream s;
      s.precision(15);
      s << value;
      return s.str();
    }
  } // namespace

  std::string
  json_quote(const std::string &text)
  {
    std::string out = "\"";
    for (const char c : text)
      switch (c)
        {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\n':
          out += "\\n";
          break;
        default:
          out += c;
        }
    return out + "\"";
  }

  void
  JsonSummary::set_raw(const std::string &key, const std::string &json)
  {
    for (auto &entry : entries)
      if (entry.first == key)
        {
          entry.second = json;
          return;
        }
    entries.emplace_back(key, json);
  }

  void
  JsonSummary::set(const std::string &key, const double value)
  {
    set_raw(key, number(value, key));
  }

  void
  JsonSummary::set(const std::string &key, const long value)
  {
    set_raw(key, std::to_string(value));
  }

  void
  JsonSummary::set(const std::string &key, const bool value)
  {
    set_raw(key, value ? "true" : "false");
  }

  void
  JsonSummary::set(const std::string &key, const std::string &value)
  {
    set_raw(key, json_quote(value));
  }

  void
  JsonSummary::set(const std::string &key, const std::vector<double> &values)
  {
    std::string json = "[";
    for (std::size_t i = 0; i < values.size(); ++i)
      json += (i ? ", " : "") + number(values[i], key);
    set_raw(key, json + "]");
  }

  std::string
  JsonSummary::to_string() const
  {
    std::ostringstream out;
    out << "{\n";
    for (std::size_t i = 0; i < entries.size(); ++i)
      out << "  " << json_quote(entries[i].first) << ": " << entries[i].second
          << (i + 1 < entries.size() ? ",\n" : "\n");
    out << "}\n";
    return out.str();
  }
} // namespace softgrain
