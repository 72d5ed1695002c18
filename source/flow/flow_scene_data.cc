#include <meltdem/flow/flow_scene_data.h>

namespace MeltDEM::Flow
{
  void
  FlowSceneData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Flow scene");
    {
      prm.enter_subsection("Geometry");
      prm.add_parameter(
        "geometry",
        geometry,
        "channel with cylinder (Schaefer-Turek, body-fitted; 2D), channel "
        "(the same without the hole; 2D), box, or ball (a spherical "
        "container; inflow uniform: its wall moves at (U, 0, 0)).",
        Patterns::Selection("channel with cylinder|channel|box|ball"));
      prm.add_parameter("ball radius",
                        ball_radius,
                        "Ball: radius [m] of the spherical container (centre "
                        "at the origin).");
      prm.add_parameter("refinements",
                        refinements,
                        "Global refinements of the coarse mesh.",
                        Patterns::Integer(0, 12));
      prm.add_parameter("lower corner", lower, "Box: lower corner [m].");
      prm.add_parameter("upper corner", upper, "Box: upper corner [m].");
      prm.add_parameter("subdivisions",
                        subdivisions,
                        "Box: coarse cells per direction.");
      prm.add_parameter(
        "inflow",
        inflow,
        "parabolic (channels: 4 U y (H - y)/H^2 at x = 0), uniform (box: u = "
        "(U, 0, 0) on every face but the do-nothing outflow x = upper), shear "
        "(box: u = (G (y - y_centre), 0, 0) on every face), jet (box: "
        "u = (U exp(-((y - y_lower - y_j)/w)^2), 0, 0) at x = lower, no slip "
        "on the substrate y = lower (and the z faces), do-nothing on x = "
        "upper and y = upper) or none.",
        Patterns::Selection("parabolic|uniform|shear|jet|none"));
      prm.add_parameter("jet height",
                        jet_height,
                        "Jet: height y_j [m] of the jet axis above the lower "
                        "face.");
      prm.add_parameter("jet width",
                        jet_width,
                        "Jet: half width w [m] of the profile "
                        "U exp(-((y - y_j)/w)^2).");
      prm.add_parameter("velocity",
                        velocity,
                        "U [m/s] of the inflow (maximum of the parabola).");
      prm.add_parameter("shear rate", shear_rate, "G [1/s] of the shear.");
      prm.add_parameter(
        "free slip boundaries",
        free_slip,
        "Boundary ids 'i, j, ...' that get free slip (u . n = 0, no "
        "tangential traction) instead of the geometry's condition; plane "
        "boundaries only (channels and box).");
      prm.add_parameter(
        "periodic directions",
        periodic,
        "Box: directions 'x, y, z' (any of them) whose two faces are "
        "periodic, replacing their conditions.");
      prm.add_parameter("gravity",
                        gravity,
                        "Gravitational acceleration g [m/s^2] (body force "
                        "rho g).");
      prm.add_parameter("pressure points",
                        pressure_points,
                        "Two points 'x, y(, z); x, y(, z)' whose pressure "
                        "difference p(a) - p(b) goes to forces.csv.");
      prm.add_parameter("reference length",
                        reference_length,
                        "L [m] of the force coefficients c = 2F/(rho U^2 L) "
                        "(per unit depth in 2D; 0: none).");
      prm.add_parameter("reference velocity",
                        reference_velocity,
                        "U [m/s] of the force coefficients.");
      prm.leave_subsection();

      prm.enter_subsection("Interface");
      prm.add_parameter("drop radius",
                        drop_radius,
                        "Radius [m] of a static drop (a conservative level "
                        "set on the same mesh, not advected) whose surface "
                        "tension acts as the continuum surface force "
                        "sigma kappa grad phi; 0: none.");
      prm.add_parameter("drop centre", drop_centre, "Centre of the drop [m].");
      prm.add_parameter("surface tension",
                        surface_tension,
                        "sigma [N/m] of the drop's interface.");
      prm.add_parameter("interface width",
                        interface_width,
                        "Interface thickness eps in node spacings h_min/2 "
                        "(>= 1).");
      prm.leave_subsection();

      prm.enter_subsection("Obstacles");
      prm.add_parameter("centres",
                        centres,
                        "Centres of fixed or moving spheres (disks in 2D), "
                        "'x, y, z; x, y, z; ...' [m].");
      prm.add_parameter("radii", radii, "Radii, 'r0, r1, ...' [m].");
      prm.add_parameter("velocities",
                        velocities,
                        "Velocities 'vx, vy, vz; ...' [m/s] (empty: at rest).");
      prm.add_parameter(
        "refinements",
        obstacle_refinements,
        "Extra refinements of the cells within one cell "
        "size (diameter) of an obstacle's surface (at its initial "
        "position; see 'refinement interval').",
        Patterns::Integer(0, 8));
      prm.add_parameter(
        "refinement interval",
        refinement_interval,
        "Moving obstacles: adapt the mesh to their current positions every "
        "this many steps (refine ahead, coarsen behind, flow state "
        "interpolated); 0: the initial refinement stays.");
      prm.add_parameter("angular velocities",
                        angular_velocities,
                        "Angular velocities '...; ...' [1/s] (empty: none).");
      prm.add_parameter("move",
                        move_obstacles,
                        "Transient: the centres move with the velocities "
                        "(prescribed motion); false: fixed centres whose "
                        "surfaces move.");
      prm.leave_subsection();

      prm.enter_subsection("Time");
      prm.add_parameter(
        "mode",
        mode,
        "transient (BDF2 Navier-Stokes to the end time), steady "
        "navier-stokes (damped Newton iteration, see Flow/newton "
        "relaxation) or steady stokes.",
        Patterns::Selection("transient|steady navier-stokes|steady stokes"));
      prm.add_parameter("end time", end_time, "[s]");
      prm.add_parameter("time step",
                        time_step,
                        "[s]; 0: from the Courant number.");
      prm.add_parameter("Courant number",
                        courant_number,
                        "C = dt k max|u| / h of the automatic time step.");
      prm.add_parameter("Newton steps",
                        newton_steps,
                        "Steady Navier-Stokes: at most this many steps.");
      prm.add_parameter("steady tolerance",
                        steady_tolerance,
                        "Steady Navier-Stokes: converged when the nonlinear "
                        "residual fell by this factor from the Stokes "
                        "state's.",
                        Patterns::Double(0, 1));
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.add_parameter("directory", directory, "Directory of all output.");
      prm.add_parameter("vtu interval",
                        vtu_interval,
                        "VTU frames (velocity, pressure, obstacle mask) every "
                        "this many steps; 0: only the last state.");
      prm.add_parameter("progress interval",
                        progress_interval,
                        "Wall-clock seconds between progress lines.");
      prm.add_parameter("timer summary", timer_summary, "Print the timers.");
      prm.leave_subsection();
    }
    prm.leave_subsection();
    prm.enter_subsection("Flow");
    flow.add_parameters(prm);
    prm.leave_subsection();
  }
} // namespace MeltDEM::Flow
