#ifndef meltdem_core_section_timer_h
#define meltdem_core_section_timer_h

#include <chrono>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

#include <mpi.h>

namespace MeltDEM
{
  /**
   * Wall-time accounting of the sections of a run (contact detection,
   * forces, integration, output, ...). Much cheaper per call than
   * dealii::TimerOutput (one steady_clock read, no CPU-time system call), so
   * that it can time every step of a small system.
   */
  class SectionTimer
  {
  public:
    /// Times its lifetime as section @p name (a string literal).
    class Scope
    {
    public:
      Scope(SectionTimer *timer, const char *name)
        : timer(timer)
      {
        if (timer)
          {
            index = timer->section_index(name);
            start = std::chrono::steady_clock::now();
          }
      }
      ~Scope()
      {
        if (timer)
          {
            auto &s = timer->sections[index];
            s.seconds += std::chrono::duration<double>(
                           std::chrono::steady_clock::now() - start)
                           .count();
            ++s.calls;
          }
      }
      Scope(const Scope &) = delete;
      Scope &
      operator=(const Scope &) = delete;

    private:
      SectionTimer                         *timer;
      std::size_t                           index = 0;
      std::chrono::steady_clock::time_point start;
    };

    SectionTimer();

    /// Total wall time since construction [s].
    double
    elapsed() const;

    /// Seconds spent in section @p name so far (0 if never entered).
    double
    seconds(const std::string &name) const;

    /**
     * Table of the sections: calls, wall time, share of the total (of this
     * rank). On more than one rank of @p comm (collective then: every rank
     * must call it, with the same sections) also the least and the most
     * wall time any rank spent in each section.
     */
    void
    print_summary(std::ostream &out, const MPI_Comm comm = MPI_COMM_SELF) const;

  private:
    struct Section
    {
      const char   *name;
      unsigned long calls   = 0;
      double        seconds = 0;
    };

    std::size_t
    section_index(const char *name)
    {
      for (std::size_t i = 0; i < sections.size(); ++i)
        if (sections[i].name == name ||
            std::strcmp(sections[i].name, name) == 0)
          return i;
      sections.push_back({name});
      return sections.size() - 1;
    }

    std::vector<Section>                  sections;
    std::chrono::steady_clock::time_point created;
  };
} // namespace MeltDEM

#endif
