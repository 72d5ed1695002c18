#ifndef meltdem_core_exceptions_h
#define meltdem_core_exceptions_h

#include <stdexcept>
#include <string>

namespace MeltDEM
{
  /**
   * Error in what the user gave us: a parameter, an input file, an inserted
   * particle. The message names where the problem is (file, line, parameter)
   * and what is allowed. The application prints it and exits with status 2.
   */
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * The simulation cannot go on (an instability, a lost particle, a non
   * finite value). The message says what happened and what to change. The
   * application prints it and exits with status 3.
   */
  class SimulationError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * Build the message of an InputError in one uniform shape:
   * "<where>: <problem>. Allowed: <allowed>".
   */
  std::string
  input_error_message(const std::string &where,
                      const std::string &problem,
                      const std::string &allowed = "");

  /// Throw InputError(input_error_message(where, problem, allowed)) unless
  /// @p condition holds.
  inline void
  check_input(const bool         condition,
              const std::string &where,
              const std::string &problem,
              const std::string &allowed = "")
  {
    if (!condition)
      throw InputError(input_error_message(where, problem, allowed));
  }

  /// Format a double the way messages and logs show it (6 significant digits).
  std::string
  to_string(const double value);
} // namespace MeltDEM

#endif
