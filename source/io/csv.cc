#include <meltdem/core/atomic_file.h>
#include <meltdem/core/exceptions.h>
#include <meltdem/core/parameter_file.h>
#include <meltdem/io/csv.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace MeltDEM::IO
{
  int
  CSVTable::column(const std::string &name) const
  {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  }



  CSVTable
  read_csv(const std::string &filename)
  {
    std::ifstream in(filename);
    check_input(static_cast<bool>(in),
                "CSV file '" + filename + "'",
                "cannot be opened for reading",
                "the path of an existing, readable file");
    CSVTable table;
    table.filename = filename;

    std::string  line;
    unsigned int line_number = 0;
    bool         have_header = false;
    while (std::getline(in, line))
      {
        ++line_number;
        if (!line.empty() && line.back() == '\r')
          line.pop_back();
        const auto first = line.find_first_not_of(" \t");
        if (first != std::string::npos && line[first] == '#')
          continue;
        const std::string where =
          "CSV file '" + filename + "', line " + std::to_string(line_number);
        check_input(first != std::string::npos,
                    where,
                    "the line is empty",
                    "a header row, then one row of comma separated numbers "
                    "per line; no blank lines");
        std::vector<std::string> entries = split_list(line);
        if (!have_header)
          {
            for (auto &name : entries)
              {
                std::transform(name.begin(),
                               name.end(),
                               name.begin(),
                               [](unsigned char c) { return std::tolower(c); });
                check_input(!name.empty(),
                            where,
                            "the header has an empty column name",
                            "comma separated column names");
                check_input(table.column(name) < 0,
                            where,
                            "column '" + name + "' appears twice in the header",
                            "each column name once");
                table.columns.push_back(name);
              }
            have_header = true;
            continue;
          }
        check_input(entries.size() == table.columns.size(),
                    where,
                    "the row has " + std::to_string(entries.size()) +
                      " values but the header has " +
                      std::to_string(table.columns.size()) + " columns",
                    "one value per header column");
        std::vector<double> row;
        for (std::size_t c = 0; c < entries.size(); ++c)
          {
            const double value = to_number(entries[c]);
            check_input(std::isfinite(value),
                        where + ", column '" + table.columns[c] + "'",
                        "'" + entries[c] + "' is not a finite number",
                        "a number such as 1.5e-4");
            row.push_back(value);
          }
        table.rows.push_back(std::move(row));
        table.line_numbers.push_back(line_number);
      }
    check_input(have_header,
                "CSV file '" + filename + "'",
                "the file is empty (no header row)",
                "a header row of column names followed by data rows");
    return table;
  }



  CSVWriter::CSVWriter(const std::string              &filename,
                       const std::vector<std::string> &columns)
  {
    open(filename, columns);
  }



  void
  CSVWriter::open(const std::string              &filename,
                  const std::vector<std::string> &columns)
  {
    name      = filename;
    n_columns = columns.size();
    out.open(filename);
    if (!out)
      throw std::runtime_error("cannot open '" + filename + "' for writing");
    out << std::setprecision(10);
    for (std::size_t c = 0; c < columns.size(); ++c)
      out << (c ? "," : "") << columns[c];
    out << '\n' << std::flush;
  }



  void
  CSVWriter::resume(const std::string              &filename,
                    const std::vector<std::string> &columns,
                    const double                    time)
  {
    std::ifstream in(filename);
    if (!in)
      {
        open(filename, columns);
        return;
      }
    // the restart time as a row prints it: the row written at that time
    // stays, whatever the digits it lost
    std::ostringstream printed;
    printed << std::setprecision(10) << time;
    const double             last = std::atof(printed.str().c_str());
    std::vector<std::string> kept;
    std::string              line;
    if (std::getline(in, line))
      kept.push_back(line);
    while (std::getline(in, line))
      {
        const double t = std::atof(line.c_str());
        if (t <= last)
          kept.push_back(line);
      }
    in.close();
    write_file_atomically(filename, [&](std::ostream &out) {
      for (const auto &l : kept)
        out << l << '\n';
    });
    name      = filename;
    n_columns = columns.size();
    out.open(filename, std::ios::app);
    if (!out)
      throw std::runtime_error("cannot open '" + filename + "' for appending");
    out << std::setprecision(10);
  }



  bool
  CSVWriter::is_open() const
  {
    return out.is_open();
  }



  void
  CSVWriter::add_row(const std::vector<double> &values)
  {
    if (values.size() != n_columns)
      throw std::logic_error(
        "CSVWriter: row of " + std::to_string(values.size()) + " values for " +
        std::to_string(n_columns) + " columns in '" + name + "'");
    for (std::size_t c = 0; c < values.size(); ++c)
      out << (c ? "," : "") << values[c];
    out << '\n' << std::flush;
  }



  const std::string &
  CSVWriter::filename() const
  {
    return name;
  }
} // namespace MeltDEM::IO
