#ifndef meltdem_core_progress_reporter_h
#define meltdem_core_progress_reporter_h

#include <chrono>
#include <limits>
#include <ostream>

namespace MeltDEM
{
  /**
   * Prints the progress of a time loop: step, simulated time, percent done,
   * elapsed wall time and an estimate of the time left (from the average
   * rate so far). A line is printed at most every @p interval seconds of
   * wall time, and once at the end.
   */
  class ProgressReporter
  {
  public:
    /// The run covers simulated times [start_time, end_time]; percent done
    /// counts from @p simulation_start (a restarted run: the original start,
    /// default start_time), the time left from the rate since start_time.
    ProgressReporter(
      std::ostream &out,
      const double  start_time,
      const double  end_time,
      const double  interval_seconds,
      const double simulation_start = std::numeric_limits<double>::quiet_NaN());

    /// Report if the interval has passed since the last line.
    void
    update(const unsigned long step, const double time);

    /// Print the final line.
    void
    finish(const unsigned long step, const double time);

    /// Wall time since construction in seconds.
    double
    elapsed_seconds() const;

  private:
    void
    print(const unsigned long step, const double time);

    std::ostream                         &out;
    const double                          start_time;
    const double                          end_time;
    const double                          simulation_start;
    const double                          interval;
    std::chrono::steady_clock::time_point wall_start;
    std::chrono::steady_clock::time_point last_print;
  };
} // namespace MeltDEM

#endif
