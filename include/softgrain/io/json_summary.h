#pragma once

#include <string>
#include <utility>
#include <vector>

namespace softgrain
{
  /// The flat JSON object of a run's results (summary.json), keys in insertion order.
  class JsonSummary
  {
  public:
    void
    set(const std::string &key, double value);
    void
    set(const std::string &key, long value);
    void
    set(const std::string &key, int value)
    {
      set(key, static_cast<long>(value));
    }
    void
    set(const std::string &key, unsigned int value)
    {
      set(key, static_cast<long>(value));
    }
    void
    set(const std::string &key, bool value);
    void
    set(const std::string &key, const std::string &value);
    void
    set(const std::string &key, const char *value)
    {
      set(key, std::string(value));
    }
    void
    set(const std::string &key, const std::vector<double> &values);

    std::string
    to_string() const;

  private:
    void
    set_raw(const std::string &key, const std::string &json);

    std::vector<std::pair<std::string, std::string>> entries;
  };

  /// Escapes a string for JSON.
  std::string
  json_quote(const std::string &text);
} // namespace softgrain
