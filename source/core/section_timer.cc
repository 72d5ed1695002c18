#include <meltdem/core/section_timer.h>

#include <cstdio>

namespace MeltDEM
{
  SectionTimer::SectionTimer()
    : created(std::chrono::steady_clock::now())
  {
  }



  double
  SectionTimer::elapsed() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         created)
      .count();
  }



  double
  SectionTimer::seconds(const std::string &name) const
  {
    for (const auto &s : sections)
      if (name == s.name)
        return s.seconds;
    return 0;
  }



  void
  SectionTimer::print_summary(std::ostream &out) const
  {
    const double total = elapsed();
    char         line[160];
    out
      << "\n+----------------------------------+-----------+------------+--------+\n";
    std::snprintf(line,
                  sizeof(line),
                  "| %-32s | %9s | %10s | %6s |\n",
                  "section",
                  "calls",
                  "wall time",
                  "share");
    out << line;
    out
      << "+----------------------------------+-----------+------------+--------+\n";
    double accounted = 0;
    for (const auto &s : sections)
      {
        std::snprintf(line,
                      sizeof(line),
                      "| %-32s | %9lu | %8.3g s | %5.1f%% |\n",
                      s.name,
                      s.calls,
                      s.seconds,
                      total > 0 ? 100. * s.seconds / total : 0.);
        out << line;
        accounted += s.seconds;
      }
    std::snprintf(line,
                  sizeof(line),
                  "| %-32s | %9s | %8.3g s | %5.1f%% |\n",
                  "other (setup, logging)",
                  "",
                  total - accounted,
                  total > 0 ? 100. * (total - accounted) / total : 0.);
    out << line;
    std::snprintf(line,
                  sizeof(line),
                  "| %-32s | %9s | %8.3g s | %6s |\n",
                  "total wall time",
                  "",
                  total,
                  "");
    out << line;
    out
      << "+----------------------------------+-----------+------------+--------+\n";
  }
} // namespace MeltDEM
