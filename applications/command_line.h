#ifndef meltdem_applications_command_line_h
#define meltdem_applications_command_line_h

#include <ostream>
#include <string>

namespace MeltDEM::Application
{
  /**
   * The `meltdem` command line: `meltdem FILE.prm` runs the scene of the
   * file; `meltdem --print-parameters [FILE.prm]` prints every parameter
   * (for the list sizes of FILE, if given) with its default, pattern and
   * documentation. Returns the exit status: 0 success, 1 usage or internal
   * error, 2 input error, 3 simulation stopped.
   */
  int
  run_application(int argc, char **argv, std::ostream &out, std::ostream &err);
} // namespace MeltDEM::Application

#endif
