#include <meltdem/core/section_timer.h>

#include <deal.II/base/mpi.h>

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
  SectionTimer::print_summary(std::ostream &out, const MPI_Comm comm) const
  {
    const double total = elapsed();
    // per-rank spread: only if every rank has the same sections
    std::vector<double> times;
    for (const auto &s : sections)
      times.push_back(s.seconds);
    times.push_back(total);
    bool spread = dealii::Utilities::MPI::n_mpi_processes(comm) > 1;
    if (spread)
      spread =
        dealii::Utilities::MPI::min(static_cast<unsigned int>(sections.size()),
                                    comm) ==
        dealii::Utilities::MPI::max(static_cast<unsigned int>(sections.size()),
                                    comm);
    std::vector<double> least(times.size()), most(times.size());
    if (spread)
      {
        dealii::Utilities::MPI::min(times, comm, least);
        dealii::Utilities::MPI::max(times, comm, most);
      }

    const std::string rule =
      "+----------------------------------+-----------+------------+--------+" +
      std::string(spread ? "-----------------------+\n" : "\n");
    char line[200];
    // one row; share < 0: none; k: index into least/most, < 0: no spread
    const auto print = [&](const char        *name,
                           const std::string &calls,
                           const double       seconds,
                           const double       share,
                           const int          k) {
      const int n = share >= 0 ?
                      std::snprintf(line,
                                    sizeof(line),
                                    "| %-32s | %9s | %8.3g s | %5.1f%% |",
                                    name,
                                    calls.c_str(),
                                    seconds,
                                    share) :
                      std::snprintf(line,
                                    sizeof(line),
                                    "| %-32s | %9s | %8.3g s | %6s |",
                                    name,
                                    calls.c_str(),
                                    seconds,
                                    "");
      if (spread && k >= 0)
        std::snprintf(line + n,
                      sizeof(line) - n,
                      " %8.3g - %8.3g s |",
                      least[k],
                      most[k]);
      else if (spread)
        std::snprintf(line + n, sizeof(line) - n, " %21s |", "");
      out << line << "\n";
    };

    out << "\n" << rule;
    std::snprintf(line,
                  sizeof(line),
                  "| %-32s | %9s | %10s | %6s |",
                  "section",
                  "calls",
                  "wall time",
                  "share");
    out << line;
    if (spread)
      out << "  min - max over ranks |";
    out << "\n" << rule;
    double accounted = 0;
    for (unsigned int k = 0; k < sections.size(); ++k)
      {
        const auto &s = sections[k];
        print(s.name,
              std::to_string(s.calls),
              s.seconds,
              total > 0 ? 100. * s.seconds / total : 0.,
              k);
        accounted += s.seconds;
      }
    print("other (setup, logging)",
          "",
          total - accounted,
          total > 0 ? 100. * (total - accounted) / total : 0.,
          -1);
    print("total wall time", "", total, -1., int(sections.size()));
    out << rule;
  }
} // namespace MeltDEM
