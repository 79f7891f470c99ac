#include <softgrain/base/exceptions.h>
#include <softgrain/io/csv_table.h>

#include <cmath>
#include <sstream>

namespace softgrain
{
  CsvTable::CsvTable(std::vector<std::string> column_names)
      : names(std::move(column_names))
  {
  }

  void
  CsvTable::new_row()
  {
    rows.emplace_back(names.size());
  }

  std::size_t
  CsvTable::column_index(const std::string &column) const
  {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == column)
        return i;
    throw std::logic_error("CsvTable: no column '" + column + "'");
  }

  void
  CsvTable::set(const std::string &column, const double value)
  {
    if (!std::isfinite(value))
      throw SolverFailure("non-finite value for column '" + column + "'");
    std::ostringstream s;
    s.precision(12);
    s << value;
    set(column, s.str());
  }

  void
  CsvTable::set(const std::string &column, const std::string &text)
  {
    if (rows.empty())
      throw std::logic_error("CsvTable::set before new_row");
    rows.back()[column_index(column)] = text;
  }

  std::string
  CsvTable::to_string() const
  {
    std::ostringstream out;
    for (std::size_t i = 0; i < names.size(); ++i)
      out << (i ? "," : "") << names[i];
    out << '\n';
    for (const auto &row : rows)
      {
        for (std::size_t i = 0; i < row.size(); ++i)
          out << (i ? "," : "") << row[i];
        out << '\n';
      }
    return out.str();
  }
} // namespace softgrain
