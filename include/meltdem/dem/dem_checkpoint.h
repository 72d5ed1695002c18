#ifndef meltdem_dem_dem_checkpoint_h
#define meltdem_dem_dem_checkpoint_h

#include <meltdem/dem/dem_solver.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <string>
#include <vector>

namespace MeltDEM::DEM
{
  /// Parameters of subsection "Checkpoint".
  struct CheckpointData
  {
    double interval = 0; ///< simulated time between checkpoints [s]; 0: none
    std::string  directory = ""; ///< "": <Output/directory>/checkpoints
    bool         restart   = false;
    unsigned int keep      = 2;

    void
    add_parameters(ParameterHandler &prm);
  };

  /// What a checkpoint holds beside the particles.
  struct CheckpointHeader
  {
    double        time    = 0;
    unsigned long step    = 0;
    unsigned long builds  = 0; ///< list builds before the checkpoint's own
    unsigned long lost    = 0;
    unsigned int  n_ranks = 1;
    unsigned int  dim     = 3;
    std::array<std::vector<double>, 3> cuts;
    // scene state
    unsigned long long next_id    = 0;
    unsigned int       waves_done = 0;
    std::string        random_state; ///< the insertion generator, as text
    /// the time step of the run that wrote it [s]; 0: not stored (written
    /// before MeltDEM stored it, or outside a scene)
    double time_step = 0;
  };

  /**
   * Write a checkpoint of @p solver into @p directory (collective): the
   * lists are rebuilt first, then every rank writes its particles with
   * their contact records into checkpoint_<step>.tmp/, rank 0 adds the
   * header, renames the directory to checkpoint_<step> and only then points
   * the file 'latest' at it (atomically), so that a crash at any moment
   * leaves the previous checkpoint intact. Older checkpoints beyond @p keep
   * are removed.
   */
  template <int dim>
  void
  write_checkpoint(const std::string &directory,
                   DEMSolver<dim>    &solver,
                   CheckpointHeader   header,
                   const unsigned int keep);

  /**
   * Load the checkpoint 'latest' of @p directory into @p solver (which holds
   * no particles yet) and resume it (collective). With the checkpoint's
   * number of ranks each rank reads its own part and the run continues bit
   * for bit; with another number the particles are redistributed. Throws
   * InputError if there is no checkpoint.
   */
  template <int dim>
  CheckpointHeader
  read_checkpoint(const std::string &directory, DEMSolver<dim> &solver);
} // namespace MeltDEM::DEM

#endif
