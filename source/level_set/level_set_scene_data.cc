#include <meltdem/level_set/level_set_scene_data.h>

namespace MeltDEM::LevelSet
{
  void
  LevelSetSceneData::add_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Level set scene");
    {
      prm.enter_subsection("Geometry");
      prm.add_parameter("lower corner", lower, "Lower corner of the box [m].");
      prm.add_parameter("upper corner", upper, "Upper corner of the box [m].");
      prm.add_parameter("subdivisions",
                        subdivisions,
                        "Coarse cells per direction.");
      prm.add_parameter("refinements",
                        refinements,
                        "Global refinements of the coarse mesh.",
                        Patterns::Integer(0, 12));
      prm.add_parameter(
        "interface refinements",
        interface_refinements,
        "Extra refinement levels where the interface profile "
        "is (nodal phi in (1e-4, 1 - 1e-4)); the interface width "
        "follows the finest cells.",
        Patterns::Integer(0, 8));
      prm.add_parameter("refinement interval",
                        refinement_interval,
                        "With interface refinements: adapt the mesh every "
                        "this many steps (refine ahead, coarsen behind, phi "
                        "interpolated).",
                        Patterns::Integer(1));
      prm.leave_subsection();

      prm.enter_subsection("Shape");
      prm.add_parameter(
        "shape",
        shape,
        "Initial phase 1: disk (a sphere in 3D) or slotted disk "
        "(Zalesak; 2D, the slot opens downwards).",
        Patterns::Selection("disk|slotted disk"));
      prm.add_parameter("centre", centre, "Centre [m].");
      prm.add_parameter("radius", radius, "Radius [m].");
      prm.add_parameter("slot width", slot_width, "Slotted disk: width [m].");
      prm.add_parameter("slot depth",
                        slot_depth,
                        "Slotted disk: depth from the bottom of the disk [m].");
      prm.leave_subsection();

      prm.enter_subsection("Velocity");
      prm.add_parameter(
        "velocity",
        velocity,
        "single vortex (2D: stream function sin^2(pi x) sin^2(pi y) "
        "cos(pi t/T)/pi on the unit square, reversed at T/2), rotation "
        "(rigid, about the z axis through the rotation centre) or uniform.",
        Patterns::Selection("single vortex|rotation|uniform"));
      prm.add_parameter("period", period, "Single vortex: period T [s].");
      prm.add_parameter("rotation centre",
                        rotation_centre,
                        "Rotation: a point of the axis [m].");
      prm.add_parameter("angular velocity",
                        angular_velocity,
                        "Rotation: omega [1/s] (counter-clockwise).");
      prm.add_parameter("uniform velocity",
                        uniform_velocity,
                        "Uniform: the velocity [m/s].");
      prm.leave_subsection();

      prm.enter_subsection("Time");
      prm.add_parameter("end time", end_time, "[s]");
      prm.add_parameter("time step",
                        time_step,
                        "Given step [s]; 0: from the Courant number.");
      prm.add_parameter("Courant number",
                        courant_number,
                        "C of dt = C h_min / (p max |u|) (SSP-RK3 with "
                        "continuous elements: stable up to about 0.3).");
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.add_parameter("directory", directory, "Directory of all output.");
      prm.add_parameter("vtu interval",
                        vtu_interval,
                        "VTU frame every this many steps (0: the last only).");
      prm.add_parameter("progress interval",
                        progress_interval,
                        "Seconds between progress lines.");
      prm.add_parameter("timer summary", timer_summary, "Print the timers.");
      prm.leave_subsection();
    }
    prm.leave_subsection();
    prm.enter_subsection("Level set");
    level_set.add_parameters(prm);
    prm.leave_subsection();
  }
} // namespace MeltDEM::LevelSet
