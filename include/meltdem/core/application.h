#ifndef meltdem_core_application_h
#define meltdem_core_application_h

#include <deal.II/base/parameter_handler.h>

#include <ostream>
#include <string>

namespace MeltDEM::Core
{
  using namespace dealii;

  /// Subsection "Problem": what kind of scene the parameter file describes.
  struct ProblemData
  {
    unsigned int dimension = 3;
    std::string  scene     = "dem"; ///< dem (flow and coupled scenes follow)

    void
    add_parameters(ParameterHandler &prm);
  };

  /**
   * The `meltdem` command line: `meltdem FILE.prm` runs the scene of the
   * file; `meltdem --print-parameters [FILE.prm]` prints every parameter
   * (for the list sizes of FILE, if given) with its default, pattern and
   * documentation. Returns the exit status: 0 success, 1 usage or internal
   * error, 2 input error, 3 simulation stopped.
   */
  int
  run_application(int argc, char **argv, std::ostream &out, std::ostream &err);
} // namespace MeltDEM::Core

#endif
