#ifndef meltdem_dem_dem_output_h
#define meltdem_dem_dem_output_h

#include <meltdem/core/section_timer.h>
#include <meltdem/dem/dem_solver.h>
#include <meltdem/io/csv.h>
#include <meltdem/io/particle_vtu_writer.h>

#include <string>
#include <vector>

namespace MeltDEM::DEM
{
  struct DEMOutputData;

  /// Output times on the grid start + k interval.
  struct OutputClock
  {
    double interval = 0, next = 0;

    OutputClock(const double start = 0, const double interval = 0);

    /// Whether an output is due at @p time (then the next one is scheduled).
    bool
    due(const double time, const double dt);
  };

  /**
   * The outputs of a DEM run, each written by rank 0 from collective
   * reductions: statistics.csv (energies, contacts, largest overlap, dt),
   * wall_forces.csv, history.csv of selected particles, and particle frames
   * (VTU pieces per rank with a PVTU and a PVD series).
   */
  template <int dim>
  class DEMOutput
  {
  public:
    DEMOutput(const DEMOutputData           &data,
              const std::vector<ParticleId> &history_ids,
              const MPI_Comm                 comm);

    /**
     * Create the directory and open the files (rank 0) for a run from
     * @p start_time; for a run restarted at @p restart_time (> start) the
     * files are continued, and what was written after that time is dropped.
     */
    void
    open(const DEMSolver<dim> &solver,
         const double          start_time,
         const double          restart_time);


    /// Write whatever is due at the solver's time; everything if @p final.
    /// Collective.
    void
    write(const DEMSolver<dim> &solver,
          const double          dt,
          const bool            final,
          SectionTimer         *timer);

  private:
    const DEMOutputData       &data;
    std::vector<ParticleId>    history_ids;
    MPI_Comm                   comm;
    bool                       root;
    IO::CSVWriter              statistics, history, wall_csv;
    IO::ParticleVTUWriter<dim> vtu;
    OutputClock                statistics_clock, history_clock, vtu_clock;
  };
} // namespace MeltDEM::DEM

#endif
