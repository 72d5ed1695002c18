#ifndef meltdem_flow_flow_scene_data_h
#define meltdem_flow_flow_scene_data_h

#include <meltdem/core/checkpoint.h>
#include <meltdem/flow/navier_stokes_data.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace MeltDEM::Flow
{
  /**
   * Geometry, boundary conditions and obstacles of a flow-only scene
   * (subsection "Flow scene").
   *
   * Geometries (boundary ids in brackets):
   * - "channel with cylinder": the Schaefer-Turek channel 2.2 x 0.41 m with
   *   a body-fitted cylinder of diameter 0.1 m at (0.2, 0.2) (deal.II's
   *   channel_with_cylinder; inflow [0], outflow [1], cylinder [2], walls
   *   [3]); 2D only.
   * - "channel": the same channel without the hole (a cylinder enters as an
   *   obstacle), 2D only.
   * - "box": an axis-parallel box with the given subdivisions [faces
   *   colorized 0 ... 2 dim - 1].
   * - "ball": a spherical container of the given radius at the origin [0].
   * Inflow: "parabolic" 4 U y (H - y) / H^2 (channels; U the maximum), or
   * for the box "uniform" (velocity U in x on every face but the outflow
   * face x = upper, which is do-nothing) or "shear" (u = (G (y - y_c), 0, 0)
   * on every face, G the shear rate), "none" (walls at rest).
   * "free slip boundaries" and "periodic directions" (box) replace the
   * geometry's condition on the faces they name.
   */
  struct FlowSceneData
  {
    std::string  geometry     = "channel with cylinder";
    unsigned int refinements  = 1;
    std::string  lower        = "0, 0, 0";
    std::string  upper        = "1, 1, 1";
    std::string  subdivisions = "1, 1, 1";
    std::string  inflow       = "parabolic";
    double       velocity     = 0.3;
    double       shear_rate   = 1;
    double       ball_radius  = 1;
    double       jet_height   = 0.5; ///< jet axis above the lower face [m]
    double       jet_width    = 0.1; ///< half width of the jet profile [m]
    /// Obstacles: centres and optional velocities separated by ';'.
    std::string  centres              = "";
    std::string  radii                = "";
    std::string  velocities           = "";
    std::string  angular_velocities   = "";
    bool         move_obstacles       = false; ///< centres follow the velocity
    unsigned int obstacle_refinements = 0;     ///< extra levels near obstacles
    /// Moving obstacles: adapt the mesh every this many steps (0: never).
    unsigned int refinement_interval = 0;
    /// Reference length and velocity of the force coefficients
    /// c = 2 F / (rho U^2 L) (0: no coefficient columns).
    double      reference_length   = 0;
    double      reference_velocity = 0;
    std::string free_slip          = ""; ///< boundary ids with free slip
    std::string periodic           = ""; ///< box: periodic directions x, y, z
    std::string gravity            = "0, 0, 0"; ///< g [m/s^2]
    /// Points whose pressure difference is written (empty: none).
    std::string pressure_points = "";

    std::string  mode             = "transient";
    double       end_time         = 1;
    double       time_step        = 0;
    double       courant_number   = 0.5;
    unsigned int newton_steps     = 200;
    double       steady_tolerance = 1e-8;

    /// A static drop of phase 1 (a level set, not advected) whose surface
    /// tension enters as the continuum surface force; radius 0: none.
    std::string drop_centre     = "0.5, 0.5, 0.5";
    double      drop_radius     = 0;
    double      surface_tension = 0; ///< sigma [N/m]
    double      interface_width = 1; ///< eps in node spacings h_min / 2

    NavierStokesData flow;
    /// The top-level subsection "Checkpoint" (shared with the DEM scenes).
    CheckpointData checkpoint;

    std::string  directory         = "output";
    unsigned int vtu_interval      = 0; ///< VTU every this many steps; 0: none
    double       progress_interval = 5;
    bool         timer_summary     = true;

    void
    add_parameters(ParameterHandler &prm);
  };

} // namespace MeltDEM::Flow

#endif
