#pragma once

#include <softgrain/io/csv_table.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace softgrain
{
  /// A CSV table of named columns over a list of rows of type Row, each column given
  /// once with the function that reads it from a row (and the row's index).
  template <typename Row> class RowTable
  {
  public:
    using Reader = std::function<double(const Row &, std::size_t)>;

    RowTable &
    column(const std::string &name, Reader reader)
    {
      columns.emplace_back(name, std::move(reader));
      return *this;
    }

    std::string
    to_csv(const std::vector<Row> &rows) const
    {
      std::vector<std::string> names;
      for (const auto &c : columns)
        names.push_back(c.first);
      CsvTable table(names);
      for (std::size_t i = 0; i < rows.size(); ++i)
        {
          table.new_row();
          for (const auto &[name, reader] : columns)
            table.set(name, reader(rows[i], i));
        }
      return table.to_string();
    }

  private:
    std::vector<std::pair<std::string, Reader>> columns;
  };
} // namespace softgrain
