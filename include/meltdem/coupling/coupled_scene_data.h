#ifndef meltdem_coupling_coupled_scene_data_h
#define meltdem_coupling_coupled_scene_data_h

#include <meltdem/dem/dem_scene_data.h>
#include <meltdem/flow/navier_stokes_data.h>
#include <meltdem/level_set/level_set_data.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace MeltDEM::Coupling
{
  using namespace dealii;

  /**
   * "Coupled scene/Two phase": a liquid under the gas of the "Flow"
   * subsection, the two separated by a conservative level set ("Level
   * set") that the flow advects; density, viscosity, gravity and surface
   * tension come from it (TwoPhase::TwoPhaseMaterial). The interface starts
   * flat at @ref level along the last coordinate, the liquid below it.
   */
  struct LiquidData
  {
    bool   enabled         = false;
    double level           = 0;    ///< height of the flat interface [m]
    double density         = 1000; ///< rho_1 [kg/m^3]
    double viscosity       = 1e-3; ///< mu_1 [Pa s]
    double surface_tension = 0;    ///< sigma [N/m]

    void
    add_parameters(ParameterHandler &prm);
  };

  /**
   * A coupled scene: the DEM scene of the file (Time, Domain, Materials,
   * Contact, Walls, Insertion, Output, ...), the flow solver's "Flow"
   * subsection, and "Coupled scene" for the mesh and the exchange. The
   * flow domain is the DEM's Domain box (one definition): its faces are
   * no-slip walls (at rest, or sheared with shear_rate) except in the DEM's
   * periodic directions, which are periodic for the flow too; gravity is the
   * DEM's Body force/gravity, acting on the fluid as rho_f g (with a liquid,
   * LiquidData, as rho g of the level set's density, the Level set
   * subsection read too).
   */
  struct CoupledSceneData
  {
    DEM::DEMSceneData      dem;       ///< from the DEM sections
    Flow::NavierStokesData flow;      ///< from "Flow" (the gas with a liquid)
    LiquidData             liquid;    ///< "Coupled scene/Two phase"
    LevelSet::LevelSetData level_set; ///< from "Level set" (with a liquid)

    /// coarse cells of the Domain box per direction
    std::string  subdivisions   = "4, 4, 4";
    unsigned int refinements    = 0; ///< global refinements of the coarse mesh
    double       flow_time_step = 1e-3; ///< [s]
    /// Add the rate of change of the fluid momentum inside each particle to
    /// its load (Kempe and Froehlich 2012; doc/coupling.md).
    bool inner_fluid_inertia = true;
    /// c_v of the virtual mass c_v rho_f V that stabilises the explicit
    /// exchange (HeldLoads); negative: four times the potential-flow added
    /// mass of a sphere (2) or a cylinder (4), plus 1 without inner fluid
    /// inertia.
    double       virtual_mass = -1;
    unsigned int vtu_interval = 0; ///< flow frames every n steps
    /// Cells per diameter of the smallest particle in the refined band
    /// around each particle's surface (levels added to the uniform mesh);
    /// 0: the uniform mesh everywhere.
    double cells_per_diameter = 0;
    /// Half width of that band in radii of the smallest particle (at least
    /// one cell).
    double refinement_zone = 1;
    /// Lubrication (LubricationLoads): the range h_c in cells of the
    /// finest flow cell (negative: 1 in 3D, none in 2D; 0: none) and the
    /// roughness h_min in radii.
    double lubrication_range     = -1;
    double lubrication_roughness = 1e-3;
    /// Short-range repulsion (RepulsionLoads): the range zeta in cells of
    /// the finest flow cell (0: none) and the strength K in buoyant
    /// weights at contact.
    double repulsion_range = 0;
    /// Gap relief (Flow::ObstacleSet): the masks keep a fluid gap of this
    /// many cells of the finest flow cell open to each other and to the
    /// walls; 0: none.
    double gap_relief         = 0;
    double repulsion_strength = 10;
    /// G [1/s]: the box faces outside the periodic directions move as
    /// u = (G (y - y_c), 0, 0), y_c the box's centre, and the fluid starts
    /// in that Couette flow; 0: walls and fluid at rest.
    double shear_rate = 0;
    /// The DEM's walls are solids of the flow too (WallSolids): penalised
    /// like the particles, moving with their prescribed motion; false:
    /// contacts only, the fluid passes through them.
    bool walls_in_flow = true;

    /// Declare "Coupled scene" (the other sections are declared by their
    /// modules).
    void
    add_parameters(ParameterHandler &prm);
  };
} // namespace MeltDEM::Coupling

#endif
