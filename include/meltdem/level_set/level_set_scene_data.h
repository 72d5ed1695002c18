#ifndef meltdem_level_set_level_set_scene_data_h
#define meltdem_level_set_level_set_scene_data_h

#include <meltdem/core/checkpoint.h>
#include <meltdem/level_set/level_set_data.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace MeltDEM::LevelSet
{
  /**
   * An advection scene of the level set alone, with a prescribed velocity
   * (subsection "Level set scene"): a box mesh, an initial shape (a disk or
   * sphere, or Zalesak's slotted disk), a velocity field (LeVeque's single
   * vortex reversed at T/2, a rigid rotation, or a uniform velocity), run to
   * the end time. Outputs statistics.csv (time, step, dt, volume of each
   * phase, the relative change of phase 1's, min and max of phi), result.csv
   * (mesh, run time, volume change and L1 shape error against the initial
   * shape, which the reversed vortex after one period and the rotation after
   * whole turns return to), VTU frames with a PVD series, a progress line and a
   * timer summary.
   */
  struct LevelSetSceneData
  {
    std::string  lower        = "0, 0, 0";
    std::string  upper        = "1, 1, 1";
    std::string  subdivisions = "1, 1, 1";
    unsigned int refinements  = 5;
    /// Extra levels where the interface profile is (0: a uniform mesh).
    unsigned int interface_refinements = 0;
    /// Adapt the mesh to the interface every this many steps.
    unsigned int refinement_interval = 5;

    std::string shape      = "disk";
    std::string centre     = "0.5, 0.75, 0.5";
    double      radius     = 0.15;
    double      slot_width = 0.05;
    double      slot_depth = 0.25;

    std::string velocity         = "single vortex";
    double      period           = 8; ///< single vortex: T [s]
    std::string rotation_centre  = "0.5, 0.5, 0.5";
    double      angular_velocity = 1; ///< rotation about z [1/s]
    std::string uniform_velocity = "1, 0, 0";

    double end_time       = 8;
    double time_step      = 0; ///< 0: from the Courant number
    double courant_number = 0.2;

    LevelSetData level_set;
    /// The top-level subsection "Checkpoint" (shared by every scene kind).
    CheckpointData checkpoint;

    std::string  directory         = "output";
    unsigned int vtu_interval      = 0; ///< every this many steps; 0: end only
    double       progress_interval = 5;
    bool         timer_summary     = true;

    void
    add_parameters(ParameterHandler &prm);
  };

} // namespace MeltDEM::LevelSet

#endif
