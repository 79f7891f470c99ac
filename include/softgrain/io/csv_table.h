#pragma once

#include <string>
#include <vector>

namespace softgrain
{
  /// A table with named columns written as CSV (header row first). Cells are numbers or
  /// empty (not applicable); NaN is never written: it is an error to add one.
  class CsvTable
  {
  public:
    explicit CsvTable(std::vector<std::string> column_names);

    /// One empty cell per column; fill with set() and close with the next new_row().
    void
    new_row();

    void
    set(const std::string &column, double value);

    void
    set(const std::string &column, const std::string &text);

    std::string
    to_string() const;

    std::size_t
    n_rows() const
    {
      return rows.size();
    }

    const std::vector<std::string> &
    columns() const
    {
      return names;
    }

  private:
    std::size_t
    column_index(const std::string &column) const;

    std::vector<std::string>              names;
    std::vector<std::vector<std::string>> rows;
  };
} // namespace softgrain
