#ifndef meltdem_io_csv_h
#define meltdem_io_csv_h

#include <fstream>
#include <string>
#include <vector>

namespace MeltDEM::IO
{
  /**
   * A numeric CSV table: one header row of column names, then rows of
   * numbers. Lines starting with '#' are comments.
   */
  struct CSVTable
  {
    std::string                      filename;
    std::vector<std::string>         columns; ///< lower case, trimmed
    std::vector<std::vector<double>> rows;
    std::vector<unsigned int>        line_numbers; ///< file line of each row

    /// Index of column @p name, or -1 if absent.
    int
    column(const std::string &name) const;
  };

  /**
   * Read a numeric CSV file. Throws InputError naming the file and line for
   * a missing file, a missing header, an empty row, a row with the wrong
   * number of values or a value that is not a finite number.
   */
  CSVTable
  read_csv(const std::string &filename);

  /**
   * Writes a CSV file row by row: the header first, then each row flushed
   * when it is added, so that a run stopped early leaves complete rows.
   */
  class CSVWriter
  {
  public:
    CSVWriter() = default;
    CSVWriter(const std::string              &filename,
              const std::vector<std::string> &columns);

    void
    open(const std::string &filename, const std::vector<std::string> &columns);

    /**
     * Continue a file of a run that restarts at @p time: the rows of
     * @p filename with a first column above @p time (written after the
     * checkpoint) are dropped, the file is rewritten atomically and opened
     * for appending. Without such a file this is open().
     */
    void
    resume(const std::string              &filename,
           const std::vector<std::string> &columns,
           const double                    time);


    bool
    is_open() const;

    void
    add_row(const std::vector<double> &values);

    const std::string &
    filename() const;

  private:
    std::string   name;
    std::size_t   n_columns = 0;
    std::ofstream out;
  };
} // namespace MeltDEM::IO

#endif
