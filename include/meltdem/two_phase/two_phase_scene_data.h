#ifndef meltdem_two_phase_two_phase_scene_data_h
#define meltdem_two_phase_two_phase_scene_data_h

#include <meltdem/core/checkpoint.h>
#include <meltdem/flow/navier_stokes_data.h>
#include <meltdem/level_set/level_set_data.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace MeltDEM::TwoPhase
{
  /**
   * Two-phase flow in a box (subsection "Two phase scene"; the solvers'
   * parameters in "Flow" and "Level set"): incompressible Navier-Stokes
   * with density and viscosity from a conservative level set, surface
   * tension (continuum surface force) and gravity. Phase 1 (phi = 1) is a
   * bubble or drop (disk, sphere) or a layer below a height, perhaps with a
   * cosine wave on its surface (a liquid pool with gas above). Each step
   * advects the level set with the flow velocity (extrapolated to the end
   * of the step), reinitialises it, recomputes the curvature, then advances
   * the flow (BDF2) with the new material and forces. The time step is the
   * smaller of the Courant step and the capillary limit, or given (then it
   * must not exceed the capillary limit).
   *
   * Outputs statistics.csv (time, step, dt, phase-1 volume and its relative
   * change, its sharp volume, the volume of phase 2, centroid, mean velocity,
   * circularity (2D) or sphericity (3D), kinetic energy, divergence, linear
   * iterations, a pressure difference between two points if asked, and
   * for a layer the amplitude of its surface's cosine mode, 2 int phi
   * cos(k (x - x_lo)) dx / (L A), A the cross-section normal to x and the
   * vertical, 1 in 2D),
   * result.csv (extremes of circularity and rise velocity with
   * their times, the final centroid), VTU frames (velocity, pressure, phi) with
   * a PVD series, progress lines and a timer summary.
   */
  struct TwoPhaseSceneData
  {
    std::string  lower        = "0, 0, 0";
    std::string  upper        = "1, 2, 1";
    std::string  subdivisions = "1, 2, 1";
    unsigned int refinements  = 4;
    /// Box faces (deal.II's colorized ids: 0/1 x, 2/3 y, 4/5 z).
    std::string  no_slip               = "2, 3";
    std::string  free_slip             = "0, 1";
    unsigned int interface_refinements = 0;
    unsigned int refinement_interval   = 5;

    std::string shape        = "bubble";
    std::string centre       = "0.5, 0.5, 0.5";
    double      radius       = 0.25;
    double      layer_height = 0.5;
    double      amplitude    = 0; ///< of the cosine wave on the layer [m]

    double      density_1       = 100;
    double      viscosity_1     = 1;
    double      density_2       = 1000;
    double      viscosity_2     = 10;
    double      surface_tension = 24.5;
    std::string gravity         = "0, -0.98, 0";
    /// Surface tension as the gradient of a pressure-space field (see
    /// TwoPhaseMaterial); false: of the level set's own space.
    bool balanced_force = false;

    double end_time       = 3;
    double time_step      = 0; ///< 0: Courant and capillary limits
    double courant_number = 0.5;

    Flow::NavierStokesData flow;
    LevelSet::LevelSetData level_set;
    /// The top-level subsection "Checkpoint" (shared by every scene kind).
    CheckpointData checkpoint;

    std::string  directory         = "output";
    unsigned int vtu_interval      = 0;
    double       progress_interval = 5;
    /// Two points x_a; x_b: p(x_a) - p(x_b) in statistics.csv (a drop's
    /// pressure jump); empty: none.
    std::string pressure_points = "";
    bool        timer_summary   = true;

    /// The "Two phase scene" subsection (the solvers' are declared by the
    /// flow and level-set scenes).
    void
    add_parameters(ParameterHandler &prm);
  };

  /**
   * Capillary time-step limit (Brackbill, Kothe and Zemach 1992, eq. 61):
   *   dt_sigma = sqrt((rho_1 + rho_2) dx^3 / (4 pi sigma))   [s]
   * for the node spacing dx [m] (h / p); infinite without surface tension.
   */
  double
  capillary_time_step(const double rho_1,
                      const double rho_2,
                      const double sigma,
                      const double dx);

} // namespace MeltDEM::TwoPhase

#endif
