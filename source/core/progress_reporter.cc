#include <meltdem/core/progress_reporter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace MeltDEM
{
  namespace
  {
    std::string
    format_duration(const double seconds)
    {
      char buffer[64];
      if (!std::isfinite(seconds) || seconds < 0)
        return "?";
      if (seconds < 100)
        std::snprintf(buffer, sizeof(buffer), "%.1f s", seconds);
      else if (seconds < 6000)
        std::snprintf(buffer, sizeof(buffer), "%.1f min", seconds / 60.);
      else
        std::snprintf(buffer, sizeof(buffer), "%.2f h", seconds / 3600.);
      return buffer;
    }
  } // namespace



  ProgressReporter::ProgressReporter(std::ostream &out,
                                     const double  start_time,
                                     const double  end_time,
                                     const double  interval_seconds,
                                     const double  simulation_start)
    : out(out)
    , start_time(start_time)
    , end_time(end_time)
    , simulation_start(std::isnan(simulation_start) ? start_time :
                                                      simulation_start)
    , interval(interval_seconds)
    , wall_start(std::chrono::steady_clock::now())
    , last_print(wall_start)
  {
  }



  double
  ProgressReporter::elapsed_seconds() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         wall_start)
      .count();
  }



  void
  ProgressReporter::update(const unsigned long step, const double time)
  {
    if (interval <= 0)
      return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_print).count() >= interval)
      {
        last_print = now;
        print(step, time);
      }
  }



  void
  ProgressReporter::finish(const unsigned long step, const double time)
  {
    print(step, time);
  }



  void
  ProgressReporter::print(const unsigned long step, const double time)
  {
    const double span     = end_time - start_time;
    const double fraction = span > 0 ? (time - start_time) / span : 1.;
    const double elapsed  = elapsed_seconds();
    const double left =
      fraction > 0 ? elapsed * std::max(1. - fraction, 0.) / fraction : -1.;
    const double total = end_time - simulation_start;
    const double done  = total > 0 ? (time - simulation_start) / total : 1.;
    char         buffer[256];
    std::snprintf(buffer,
                  sizeof(buffer),
                  "step %9lu | t = %.4e s | %5.1f%% | elapsed %s | left %s",
                  step,
                  time,
                  100. * done,
                  format_duration(elapsed).c_str(),
                  format_duration(left).c_str());
    out << buffer << std::endl;
  }
} // namespace MeltDEM
