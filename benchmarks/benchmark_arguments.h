#ifndef meltdem_benchmarks_benchmark_arguments_h
#define meltdem_benchmarks_benchmark_arguments_h

// Command-line arguments of the benchmark programs: positional values only,
// each checked; --help prints the usage, anything not understood prints it
// to stderr and exits with status 1 (before any work starts).

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace MeltDEM::Benchmarks
{
  class Arguments
  {
  public:
    /// @p usage: the lines after "usage: <program> ".
    Arguments(int                argc,
              char             **argv,
              std::string        program,
              std::string        usage,
              const unsigned int max_positional)
      : program(std::move(program))
      , usage(std::move(usage))
    {
      for (int k = 1; k < argc; ++k)
        {
          const std::string a = argv[k];
          if (a == "--help" || a == "-h")
            {
              std::printf("usage: %s %s\n",
                          this->program.c_str(),
                          this->usage.c_str());
              std::exit(0);
            }
          if (!a.empty() && a[0] == '-' &&
              !(a.size() > 1 && std::isdigit(a[1])))
            fail("unknown option '" + a + "'");
          values.push_back(a);
        }
      if (values.size() > max_positional)
        fail("too many arguments (" + std::to_string(values.size()) +
             ", at most " + std::to_string(max_positional) + ")");
    }

    /// Positional argument @p k as a whole number in [lo, hi], or @p fallback.
    long
    integer(const unsigned int k,
            const long         fallback,
            const long         lo,
            const long         hi,
            const std::string &what) const
    {
      if (k >= values.size())
        return fallback;
      char      *end   = nullptr;
      const long value = std::strtol(values[k].c_str(), &end, 10);
      if (end == values[k].c_str() || *end != '\0' || value < lo || value > hi)
        fail(what + " '" + values[k] + "' is not a whole number in [" +
             std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return value;
    }

    /// Positional argument @p k as a number >= 0, or @p fallback (text,
    /// parsed the same way).
    double
    nonnegative(const unsigned int k,
                const std::string &fallback,
                const std::string &what) const
    {
      const std::string t     = text(k, fallback);
      char             *end   = nullptr;
      const double      value = std::strtod(t.c_str(), &end);
      if (end == t.c_str() || *end != '\0' || !(value >= 0))
        fail(what + " '" + t + "' is not a number >= 0");
      return value;
    }

    /// Positional argument @p k as text, or @p fallback.
    std::string
    text(const unsigned int k, const std::string &fallback) const
    {
      return k < values.size() ? values[k] : fallback;
    }

    [[noreturn]] void
    fail(const std::string &message) const
    {
      std::fprintf(stderr,
                   "%s: %s\nusage: %s %s\n",
                   program.c_str(),
                   message.c_str(),
                   program.c_str(),
                   usage.c_str());
      std::exit(1);
    }

  private:
    std::string              program, usage;
    std::vector<std::string> values;
  };
} // namespace MeltDEM::Benchmarks

#endif
