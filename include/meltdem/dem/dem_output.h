#ifndef meltdem_dem_dem_output_h
#define meltdem_dem_dem_output_h

#include <meltdem/core/section_timer.h>
#include <meltdem/core/time_control.h>
#include <meltdem/dem/dem_solver.h>
#include <meltdem/io/csv.h>
#include <meltdem/io/particle_vtu_writer.h>

#include <limits>
#include <string>
#include <vector>

namespace MeltDEM::DEM
{
  struct DEMOutputData;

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
     * files are continued, and what was written after that time is dropped;
     * the clocks skip what was due at it, compared with the tolerance of
     * the run's step @p dt as in the run that wrote the checkpoint.
     */
    void
    open(const DEMSolver<dim> &solver,
         const double          start_time,
         const double          restart_time,
         const double          dt);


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
    /// the times of the last rows and frame written
    double statistics_last = -std::numeric_limits<double>::infinity(),
           history_last    = -std::numeric_limits<double>::infinity(),
           vtu_last        = -std::numeric_limits<double>::infinity();
  };
} // namespace MeltDEM::DEM

#endif
