#ifndef meltdem_core_progress_reporter_h
#define meltdem_core_progress_reporter_h

#include <chrono>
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
    ProgressReporter(std::ostream &out,
                     const double  start_time,
                     const double  end_time,
                     const double  interval_seconds);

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
    const double                          interval;
    std::chrono::steady_clock::time_point wall_start;
    std::chrono::steady_clock::time_point last_print;
  };
} // namespace MeltDEM

#endif
