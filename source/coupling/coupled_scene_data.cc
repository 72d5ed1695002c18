#include <meltdem/coupling/coupled_scene_data.h>

namespace MeltDEM::Coupling
{
  void
  LiquidData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Two phase");
    prm.add_parameter("enabled",
                      enabled,
                      "A liquid below the fluid of 'Flow' (then the gas), "
                      "separated by the level set of the subsection 'Level "
                      "set', which the flow advects; the particles move "
                      "through both phases and across the interface.");
    prm.add_parameter("liquid level",
                      level,
                      "Height [m] of the initially flat interface along the "
                      "last coordinate; the liquid lies below it.");
    prm.add_parameter("liquid density",
                      density,
                      "Density of the liquid [kg/m^3].",
                      Patterns::Double(0));
    prm.add_parameter("liquid viscosity",
                      viscosity,
                      "Dynamic viscosity of the liquid [Pa s].",
                      Patterns::Double(0));
    prm.add_parameter("surface tension",
                      surface_tension,
                      "Surface tension of the interface [N/m] (continuum "
                      "surface force, balanced with the pressure); 0: none.",
                      Patterns::Double(0));
    prm.leave_subsection();
  }



  void
  CoupledSceneData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Coupled scene");
    liquid.add_parameters(prm);
    prm.add_parameter("subdivisions",
                      subdivisions,
                      "Coarse cells of the flow mesh per direction of the "
                      "DEM's Domain box (dim numbers >= 1).");
    prm.add_parameter("refinements",
                      refinements,
                      "Global refinements of the coarse flow mesh.",
                      Patterns::Integer(0, 8));
    prm.add_parameter("flow time step",
                      flow_time_step,
                      "Flow time step [s]; the DEM advances over each in "
                      "equal sub-steps no longer than its own time step.",
                      Patterns::Double(0));
    prm.add_parameter("inner fluid inertia",
                      inner_fluid_inertia,
                      "Add the rate of change of the fluid momentum inside "
                      "each particle to its hydrodynamic load (Kempe and "
                      "Froehlich 2012): without it the particle carries the "
                      "inner fluid's inertia and the explicit exchange "
                      "becomes unstable as the density ratio approaches 1.");
    prm.add_parameter(
      "virtual mass coefficient",
      virtual_mass,
      "c_v of the virtual mass c_v rho_f V added to each particle's inertia, "
      "with the lagged acceleration on the load side, so that the explicit "
      "exchange stays stable at low particle/fluid density ratios; steady "
      "states do not depend on it. Stable while the lagged added mass stays "
      "below the particle's mass plus twice the virtual one. Negative: four "
      "times the potential-flow added mass (2 for spheres, 4 for disks: near "
      "walls and other particles the added mass grows), plus 1 without inner "
      "fluid inertia. 0: none "
      "(stable only for density ratios well above 1).");
    prm.add_parameter("vtu interval",
                      vtu_interval,
                      "Flow frames (velocity, pressure, mask) every this many "
                      "flow steps into Output/directory; 0: none.");
    prm.add_parameter(
      "cells per diameter",
      cells_per_diameter,
      "Refinement that follows the particles: the cells within the "
      "refinement zone of a particle's surface are refined until the "
      "smallest particle's diameter spans at least this many cells, and "
      "coarsened again behind them (the mesh adapts whenever a particle "
      "has moved half the zone's width). 0: the uniform mesh of "
      "'subdivisions' and 'refinements' everywhere.",
      Patterns::Double(0));
    prm.add_parameter(
      "refinement zone",
      refinement_zone,
      "Half width of the refined band around each particle's surface, in "
      "radii of the smallest particle (inside and outside; at least one "
      "cell). The mask and the boundary layer must lie in it.",
      Patterns::Double(0));
    prm.add_parameter(
      "lubrication range",
      lubrication_range,
      "Lubrication between particles and between a particle and a DEM wall "
      "below the mesh's resolution: the force -(c(h) - c(h_c)) v_n for gaps "
      "h below h_c, this many cells of the finest flow cell, c = 6 pi mu "
      "R_e^2 / h for spheres, 3 sqrt(2) pi mu L (R_e/h)^(3/2) for disks of "
      "thickness L (doc/coupling.md). Negative: 1 cell in 3D, none in 2D; "
      "0: none.",
      Patterns::Double());
    prm.add_parameter("lubrication roughness",
                      lubrication_roughness,
                      "The smallest gap the lubrication force uses, in radii "
                      "(surface roughness; in contact the force stays at its "
                      "value there).",
                      Patterns::Double(0));
    prm.add_parameter(
      "repulsion range",
      repulsion_range,
      "A short-range repulsion between particles and between a particle and "
      "a DEM wall (Glowinski et al. 1999) that keeps a gap the mesh cannot "
      "resolve open: F_0 ((zeta - h)/zeta)^2 for gaps h below zeta, this "
      "many cells of the finest flow cell (doc/coupling.md). 0: none.",
      Patterns::Double(0));
    prm.add_parameter("repulsion strength",
                      repulsion_strength,
                      "F_0 of the repulsion in buoyant weights |m - rho_f V| "
                      "|g| of the heavier particle of the pair (the force at "
                      "contact, where the DEM's contact takes over).",
                      Patterns::Double(0));
    prm.add_parameter(
      "gap relief",
      gap_relief,
      "Keep this many cells of the finest flow cell open between the "
      "particles' masks and between a mask and a wall of the flow: below "
      "that gap the mesh cannot resolve the fluid squeezed out, and the "
      "penalised field would lock it (the particle hovers at a fraction of "
      "a cell). Each mask is cut where it comes closer than that to a "
      "partner's surface, with a smooth ramp over the mask width; the "
      "lubrication model supplies the force of the narrower gap "
      "(doc/coupling.md). 0: none.",
      Patterns::Double(0));
    prm.add_parameter(
      "shear rate",
      shear_rate,
      "G [1/s]: the box faces outside the periodic directions move as "
      "u = (G (y - y_c), 0, 0), y_c the centre of the Domain box, and the "
      "fluid starts in that Couette flow (an exact solution without "
      "particles). 0: walls and fluid at rest.");
    prm.add_parameter(
      "walls in the flow",
      walls_in_flow,
      "The DEM's walls (Walls) are solids for the flow too: the flow "
      "penalises the fluid inside them towards their prescribed motion, as "
      "it does inside the particles (a blade drives the fluid ahead of it). "
      "Walls on or outside the Domain box's faces change nothing. false: "
      "contacts only, the fluid passes through them.");
    prm.leave_subsection();
  }
} // namespace MeltDEM::Coupling
